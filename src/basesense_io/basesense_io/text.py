"""Files as text: UTF-8, a leading byte-order mark dropped, binary files refused with the place."""
from __future__ import annotations

from pathlib import Path

from basesense_io.errors import InputError

BOM = b"\xef\xbb\xbf"


def read_bytes(path: str | Path, what: str = "file") -> bytes:
    """The bytes of the regular file ``path``; InputError if it is missing, a folder or unreadable."""
    path = Path(path)
    if not path.exists():
        raise InputError(path, "", f"no such {what}")
    if path.is_dir():
        raise InputError(path, "", f"is a folder, expected a {what}")
    try:
        return path.read_bytes()
    except OSError as err:
        raise InputError(path, "", f"cannot read the {what} ({err.strerror})") from None


def _place(data: bytes, offset: int) -> str:
    line = data.count(b"\n", 0, offset) + 1
    column = offset - (data.rfind(b"\n", 0, offset) + 1) + 1
    return f"line {line}, column {column}"


def decode(data: bytes, path: str | Path, what: str = "file") -> str:
    """``data`` as UTF-8 text (a leading BOM dropped). A NUL byte or bytes that are not UTF-8 are an
    InputError naming the line and column of the first bad byte."""
    if data.startswith(BOM):
        data = data[len(BOM):]
    nul = data.find(b"\x00")
    if nul >= 0:
        raise InputError(path, _place(data, nul), f"a NUL byte: a binary file, expected a {what} as UTF-8 text")
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as err:
        raise InputError(path, _place(data, err.start),
                         f"byte 0x{data[err.start]:02x} is not UTF-8: expected a {what} as UTF-8 text "
                         "(a binary file?)") from None


def read_text(path: str | Path, what: str = "file") -> str:
    """The text of ``path`` (:func:`read_bytes` then :func:`decode`)."""
    return decode(read_bytes(path, what), path, what)
