"""``basesense ... --help``: plain text (no reStructuredText markup), every argument explained and
every default shown, for every subcommand."""
from __future__ import annotations

import argparse
import subprocess
import sys

import pytest

from basesense.cli import build_parser, plain, subparsers_of

PARSER = build_parser()
COMMANDS = [(" ".join(words), sub) for words, sub in subparsers_of(PARSER)]


def _arguments(parser: argparse.ArgumentParser):
    return [a for a in parser._actions
            if not isinstance(a, (argparse._HelpAction, argparse._SubParsersAction))]


def test_every_subcommand_is_covered():
    names = {name for name, _ in COMMANDS}
    assert {"run", "launch", "param load", "service call", "service list", "experiment", "report",
            "bag info", "estimate", "identify mass", "fault run"} <= names


@pytest.mark.parametrize("name,parser", COMMANDS, ids=[n for n, _ in COMMANDS])
def test_help_is_plain_text_with_each_argument_explained(name, parser):
    text = parser.format_help()
    assert "``" not in text and ":mod:`" not in text and ":class:`" not in text, text
    for action in _arguments(parser):
        what = "/".join(action.option_strings) or action.dest
        assert (action.help or "").strip(), f"basesense {name}: {what} has no help"


@pytest.mark.parametrize("name,parser", COMMANDS, ids=[n for n, _ in COMMANDS])
def test_help_shows_every_default(name, parser):
    formatter = parser._get_formatter()
    for action in _arguments(parser):
        default = action.default
        if default is None or isinstance(default, bool) or default == [] or default is argparse.SUPPRESS:
            continue
        if not action.option_strings and action.nargs not in ("?", "*"):
            continue
        text = formatter._expand_help(action)
        shown = {str(default), f"{default:g}" if isinstance(default, float) else str(default), "default"}
        what = "/".join(action.option_strings) or action.dest
        assert any(s.lower() in text.lower() for s in shown), f"basesense {name} {what}: default {default!r} not in {text!r}"


def test_plain_removes_roles_literals_and_block_markers():
    assert plain("see :mod:`basesense.graph` and ``-p x:=1``::") == "see basesense.graph and -p x:=1:"
    assert plain(":class:`~a.b.C` ok") == "a.b.C ok"


def test_the_command_line_prints_plain_help_with_defaults():
    out = subprocess.run([sys.executable, "-m", "basesense.cli", "launch", "--help"], capture_output=True,
                         text=True, check=True).stdout
    assert "``" not in out and "(default 30)" in out and "params_files:" in out
