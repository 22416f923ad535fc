"""Outputs: never one of the inputs, and never half a file under the final name.

Every command that writes a file uses :func:`check_outputs` (before reading anything) and
:func:`atomic_output` (to write): the file is written to a temporary file in the same folder,
flushed to disk, then renamed over the final name (``os.replace``, atomic on POSIX), so a command
interrupted (Ctrl-C, SIGKILL, a full disk, an error halfway) leaves the previous file, or none,
never a partial one. A missing output folder is created, as ``basesense record`` creates the folders
of its bag and ``identify`` those of its outputs.
"""
from __future__ import annotations

import os
import tempfile
from contextlib import contextmanager
from pathlib import Path

from basesense_io.errors import InputError


def _umask() -> int:
    """The process umask, read without setting it (os.umask would change it for every thread meanwhile)."""
    try:
        for line in Path("/proc/self/status").read_text().splitlines():
            if line.startswith("Umask:"):
                return int(line.split()[1], 8)
    except (OSError, ValueError, IndexError):
        pass
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def _identity(path: Path):
    try:
        st = path.stat()
    except OSError:
        return None
    return st.st_dev, st.st_ino


def same_file(a: str | Path, b: str | Path) -> bool:
    """True if ``a`` and ``b`` name the same file: the same path, a symbolic link to it or a hard link."""
    a, b = Path(a), Path(b)
    ia, ib = _identity(a), _identity(b)
    if ia is not None and ia == ib:
        return True
    return os.path.realpath(a) == os.path.realpath(b)


def check_outputs(outputs, inputs) -> None:
    """InputError if an output (``{label: path}``, e.g. ``{"--output": "t.csv"}``; None paths skipped)
    is one of the ``inputs`` (the same file under any name), lies inside an input folder (a bag), or
    two outputs are the same file."""
    ins = [Path(p) for p in inputs if p not in (None, "", "-")]
    outs = [(label, Path(p)) for label, p in dict(outputs).items() if p not in (None, "", "-")]
    for label, out in outs:
        for inp in ins:
            if same_file(out, inp):
                raise InputError(out, label, f"is the input {inp}: refusing to overwrite an input; "
                                             "choose another output")
            if inp.is_dir() and os.path.realpath(out).startswith(os.path.realpath(inp) + os.sep):
                raise InputError(out, label, f"lies inside the input folder {inp}; choose an output outside it")
    for i, (label, out) in enumerate(outs):
        for other_label, other in outs[i + 1:]:
            if same_file(out, other):
                raise InputError(out, label, f"is also {other_label}: each output needs its own file")


@contextmanager
def atomic_output(path: str | Path, mode: str = "w", **open_args):
    """Open a temporary file beside ``path`` for writing (``mode`` "w" or "wb"); on a normal exit it
    is flushed, synced and renamed to ``path``; on an exception it is removed and ``path`` untouched.
    The temporary name keeps the suffix (``.x.png.tmp1234.png``: libraries choosing a format by the
    name still do). A folder that cannot be created or written is an InputError."""
    path = Path(path)
    if path.is_dir():
        raise InputError(path, "", "is a folder, expected a file to write")
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=f".tmp{path.suffix}")
    except OSError as err:
        raise InputError(path, "", f"cannot write here ({err.strerror})") from None
    os.fchmod(fd, 0o666 & ~_umask())  # as open() would create it (mkstemp makes it 0600)
    try:
        with os.fdopen(fd, mode, **open_args) as f:
            yield f
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException as err:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        if isinstance(err, OSError) and not isinstance(err, InputError):
            raise InputError(path, "", f"cannot write ({err.strerror or err})") from None
        raise


def write_text(path: str | Path, text: str) -> None:
    """``text`` to ``path`` through :func:`atomic_output`."""
    with atomic_output(path, "w") as f:
        f.write(text)


def save_figure(fig, path: str | Path, **savefig_args) -> None:
    """A matplotlib figure to ``path`` through :func:`atomic_output` (the format from the suffix)."""
    with atomic_output(path, "wb") as f:
        fig.savefig(f, format=Path(path).suffix.lstrip(".") or "png", **savefig_args)
