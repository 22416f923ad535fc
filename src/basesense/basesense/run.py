"""``basesense run <pkg> <exe> [args...]``: the ``ros2 run`` equivalent.

The executable is ``<prefix>/lib/<pkg>/<exe>`` with ``<prefix>`` from the ament index
(``ament_index_python.get_package_prefix``), exactly where ``ros2 run`` looks; the process is
replaced by it (``execv``) with the remaining arguments, ``--ros-args ...`` included.
"""

from __future__ import annotations

import argparse
import os
import shlex
from pathlib import Path

from .ros_env import CommandError


def known_packages() -> list[str]:
    """Names of the packages in the ament index."""
    from ament_index_python.packages import get_packages_with_prefixes

    return sorted(get_packages_with_prefixes())


def package_prefix(package: str) -> Path:
    """The install prefix of ``package``; :class:`CommandError` listing the known packages."""
    from ament_index_python.packages import PackageNotFoundError, get_package_prefix

    try:
        return Path(get_package_prefix(package))
    except (PackageNotFoundError, ValueError):
        packages = known_packages()
        raise CommandError(
            f"package {package!r} not found in the ament index (AMENT_PREFIX_PATH); packages: "
            f"{', '.join(packages) if packages else '(none: is the workspace sourced?)'}") from None


def package_executables(package: str) -> list[str]:
    """Executable files in ``<prefix>/lib/<package>/``."""
    libdir = package_prefix(package) / "lib" / package
    if not libdir.is_dir():
        return []
    return sorted(p.name for p in libdir.iterdir() if p.is_file() and os.access(p, os.X_OK))


def find_executable(package: str, executable: str) -> Path:
    """``<prefix>/lib/<package>/<executable>``; :class:`CommandError` listing what exists."""
    path = package_prefix(package) / "lib" / package / executable
    if path.is_file() and os.access(path, os.X_OK):
        return path
    executables = package_executables(package)
    raise CommandError(
        f"no executable {executable!r} in package {package!r}; executables: "
        f"{', '.join(executables) if executables else '(none)'}")


def run(package: str, executable: str, args: list[str], prefix: str | None = None) -> int:
    """Replace this process with the package's executable (returns only on error)."""
    path = find_executable(package, executable)
    argv = shlex.split(prefix or "") + [str(path), *args]
    try:
        os.execvp(argv[0], argv)
    except OSError as exc:
        raise CommandError(f"cannot execute {' '.join(argv)}: {exc}") from None
    return 1  # not reached


def _main(args: argparse.Namespace) -> int:
    return run(args.package, args.executable, args.args, prefix=args.prefix)


def add_parser(subparsers) -> None:
    """The ``run`` command on ``subparsers``."""
    parser = subparsers.add_parser(
        "run", help="run an executable of a package (like ros2 run)",
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--prefix", help="command to prefix it with, e.g. 'gdb -ex run --args'")
    parser.add_argument("package", help="ament package, e.g. arm_sim")
    parser.add_argument("executable", help="executable in <prefix>/lib/<package>/, e.g. arm_sim")
    parser.add_argument("args", nargs=argparse.REMAINDER,
                        help="arguments for the executable, --ros-args ... included")
    parser.set_defaults(func=_main)
