"""The ``basesense`` command (``python -m basesense.cli``).

Subcommands live in their own modules. Each module listed in :data:`COMMAND_MODULES` exposes
``add_parser(subparsers)``, which adds its subparser and sets ``func=<callable(args) -> int>``
with ``parser.set_defaults(func=...)``. To add a command, write ``basesense/<name>.py`` with an
``add_parser`` and append ``"<name>"`` to :data:`COMMAND_MODULES`. Keep heavy imports inside the
command's function so ``basesense --help`` stays fast.

Errors a person can act on are raised as :class:`basesense.ros_env.CommandError`; they are
printed as ``basesense <command>: error: <message>`` and the exit status is 1.

Help is plain text: every parser gets :class:`HelpFormatter` (module docstrings as descriptions,
their reStructuredText markup removed, each option's default appended), whatever the module set.
"""

from __future__ import annotations

import argparse
import importlib
import re
import sys

from .ros_env import CommandError

#: Modules of the basesense package that provide subcommands, in help order.
COMMAND_MODULES = ["run", "launch", "param", "topic", "service", "record", "bag", "estimate", "identify", "calibrate",
                   "experiment", "report", "fault"]


_ROLE = re.compile(r":(?:mod|class|func|meth|data|attr|exc|obj|py:\w+):`~?\.?([^`<]+?)(?: <[^>]+>)?`")


def plain(text: str) -> str:
    """reStructuredText markup removed: ``:mod:`x``` and ````x```` become x, a ``::`` ending a
    line (a literal block follows) becomes ``:``."""
    text = _ROLE.sub(r"\1", text)
    text = text.replace("``", "")
    return re.sub(r"(?m)(\S)\s*::$", r"\1:", text).replace("\n::\n", "\n")


def _shows_default(action: argparse.Action) -> bool:
    """Whether the default of ``action`` is worth printing: a value an option takes when absent
    (not None, not a flag's False/True, not an empty list, not a required positional)."""
    default = action.default
    if default is None or default is argparse.SUPPRESS or isinstance(default, bool):
        return False
    if isinstance(default, (list, tuple)) and not default:
        return False
    if not action.option_strings and action.nargs not in ("?", "*"):
        return False
    return action.nargs != 0


class HelpFormatter(argparse.RawDescriptionHelpFormatter):
    """Descriptions kept as written (paragraphs, examples) but in plain text; every option's
    default shown (as argparse.ArgumentDefaultsHelpFormatter, unless the help already says it)."""

    def _fill_text(self, text, width, indent):
        return super()._fill_text(plain(text), width, indent)

    def _get_help_string(self, action):
        text = action.help or ""
        if _shows_default(action) and "default" not in text.lower():
            text += " (default: %(default)s)"
        return text

    def _expand_help(self, action):
        return plain(super()._expand_help(action))


def subparsers_of(parser: argparse.ArgumentParser) -> list[tuple[list[str], argparse.ArgumentParser]]:
    """Every (sub)command parser below ``parser`` with its words, e.g. (["param", "set"], parser)."""
    found, seen = [], set()

    def walk(p, words):
        for action in p._actions:
            if isinstance(action, argparse._SubParsersAction):
                for name, sub in action.choices.items():
                    if id(sub) not in seen:
                        seen.add(id(sub))
                        found.append((words + [name], sub))
                        walk(sub, words + [name])

    walk(parser, [])
    return found


def build_parser() -> argparse.ArgumentParser:
    """The ``basesense`` argument parser with every command."""
    parser = argparse.ArgumentParser(
        prog="basesense",
        description="basesense: run, launch, inspect and record the ROS 2 node graph "
                    "(ros2 run/launch/param/topic/bag equivalents).")
    subparsers = parser.add_subparsers(dest="command", metavar="<command>")
    for name in COMMAND_MODULES:
        importlib.import_module(f"{__package__}.{name}").add_parser(subparsers)
    parser.formatter_class = HelpFormatter
    for _, sub in subparsers_of(parser):
        sub.formatter_class = HelpFormatter
    return parser


def main(argv: list[str] | None = None) -> int:
    """The ``basesense`` command line: run the command of ``argv``; the exit status (2 for bad input, one line
    on stderr)."""
    parser = build_parser()
    args = parser.parse_args(argv)
    if getattr(args, "func", None) is None:
        parser.print_help(sys.stderr)
        return 2
    from basesense_io import InputError

    try:
        return int(args.func(args) or 0)
    except (CommandError, InputError) as exc:
        print(f"basesense {args.command}: error: {exc}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        return 130
    except BrokenPipeError:  # e.g. `basesense topic echo ... | head`
        sys.stderr.close()
        return 0


if __name__ == "__main__":
    sys.exit(main())
