"""The ``basesense`` command (``python -m basesense.cli``).

Subcommands live in their own modules. Each module listed in :data:`COMMAND_MODULES` exposes
``add_parser(subparsers)``, which adds its subparser and sets ``func=<callable(args) -> int>``
with ``parser.set_defaults(func=...)``. To add a command, write ``basesense/<name>.py`` with an
``add_parser`` and append ``"<name>"`` to :data:`COMMAND_MODULES`. Keep heavy imports inside the
command's function so ``basesense --help`` stays fast.

Errors a person can act on are raised as :class:`basesense.ros_env.CommandError`; they are
printed as ``basesense <command>: error: <message>`` and the exit status is 1.
"""

from __future__ import annotations

import argparse
import importlib
import sys

from .ros_env import CommandError

#: Modules of the basesense package that provide subcommands, in help order.
COMMAND_MODULES = ["run", "launch", "param", "topic", "record", "bag", "estimate", "identify", "calibrate",
                   "experiment", "report", "fault"]


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="basesense",
        description="basesense: run, launch, inspect and record the ROS 2 node graph "
                    "(ros2 run/launch/param/topic/bag equivalents).")
    subparsers = parser.add_subparsers(dest="command", metavar="<command>")
    for name in COMMAND_MODULES:
        importlib.import_module(f"{__package__}.{name}").add_parser(subparsers)
    return parser


def main(argv: list[str] | None = None) -> int:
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
