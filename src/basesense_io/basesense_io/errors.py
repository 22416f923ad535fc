"""The one error of bad input (or an output that cannot be written): file, place, what was expected."""
from __future__ import annotations

from pathlib import Path


class InputError(ValueError):
    """An input that cannot be used.

    Attributes:
        file: the file (or folder) concerned.
        place: where in it (``line 3, column 'force.x'``, ``key 'sensor.offset'``, ``topic /joint_states``),
            or "" for the file as a whole.
        expected: what is wrong and what was expected, in words.

    ``str()`` is the one-line message ``<file>: <place>: <expected>``. A subclass of ValueError so
    that code catching ValueError for bad values keeps working.
    """

    def __init__(self, file: str | Path, place: str, expected: str):
        self.file = str(file)
        self.place = " ".join(place.split())
        self.expected = " ".join(expected.split())  # one line, whatever a library's message holds
        super().__init__(str(self))

    def __str__(self) -> str:
        return ": ".join(part for part in (self.file, self.place, self.expected) if part)
