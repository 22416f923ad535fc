"""CSV tables: a header row, then one row per record; every check names the line and the column."""
from __future__ import annotations

import csv
import io
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from basesense_io.errors import InputError
from basesense_io.text import read_text


@dataclass
class Table:
    """A CSV file read as text: its header (names stripped, each once) and its non-blank rows with
    their line numbers (the physical line a row ends on, 1-based; the header is line 1 or later)."""

    path: Path
    header: list[str]
    rows: list[tuple[int, list[str]]]

    def has(self, name: str) -> bool:
        return name in self.header

    def missing(self, names) -> list[str]:
        return [n for n in names if n not in self.header]

    def require(self, names, hint: str = "") -> None:
        """InputError naming the first missing column (and how many more) of ``names``."""
        missing = self.missing(names)
        if missing:
            more = f" (and {len(missing) - 1} more: {missing[1:]})" if len(missing) > 1 else ""
            raise InputError(self.path, "header", f"missing column '{missing[0]}'{more}{hint}; "
                                                   f"the columns are {self.header}")

    def text(self, name: str) -> list[str]:
        k = self.header.index(name)
        return [cells[k].strip() for _, cells in self.rows]

    def numbers(self, names, finite: bool = True) -> np.ndarray:
        """The columns ``names`` as floats, (rows, len(names)); InputError at the first cell that is
        not a number (or, with ``finite``, not a finite one), naming its line and column."""
        cols = [self.header.index(n) for n in names]
        out = np.empty((len(self.rows), len(cols)))
        for i, (line, cells) in enumerate(self.rows):
            for j, (name, k) in enumerate(zip(names, cols)):
                cell = cells[k].strip()
                try:
                    x = float(cell)
                except ValueError:
                    raise InputError(self.path, f"line {line}, column '{name}'",
                                     f"{cell!r} is not a number") from None
                if finite and not math.isfinite(x):
                    raise InputError(self.path, f"line {line}, column '{name}'", f"{cell!r} is not a finite number")
                out[i, j] = x
        return out

    def increasing(self, name: str, values: np.ndarray) -> None:
        """InputError at the first row whose ``values`` is not after the previous row's."""
        bad = np.flatnonzero(np.diff(values) <= 0)
        if bad.size:
            k = int(bad[0]) + 1
            raise InputError(self.path, f"line {self.rows[k][0]}, column '{name}'",
                             f"{float(values[k])!r} is not after the previous row's {float(values[k - 1])!r} "
                             "(expected strictly increasing)")


def read_table(path: str | Path, what: str = "CSV file") -> Table:
    """The CSV file ``path`` (comma separated, a header row first). InputError for a file that is not
    UTF-8 text, empty, without a header, with a column name twice or empty, or a row whose number of
    values differs from the header's."""
    path = Path(path)
    text = read_text(path, what)
    reader = csv.reader(io.StringIO(text, newline=""))
    rows: list[tuple[int, list[str]]] = []
    header = None
    try:
        for cells in reader:
            if not cells or all(not c.strip() for c in cells):
                continue
            if header is None:
                header = [c.strip() for c in cells]
                header_line = reader.line_num
                continue
            if len(cells) != len(header):
                raise InputError(path, f"line {reader.line_num}",
                                 f"{len(cells)} values, expected {len(header)} (one per header column)")
            rows.append((reader.line_num, cells))
    except csv.Error as err:
        raise InputError(path, f"line {reader.line_num}", f"not CSV ({err})") from None
    if header is None:
        raise InputError(path, "", "empty file, expected a header row")
    seen: dict[str, int] = {}
    for k, name in enumerate(header):
        if not name:
            raise InputError(path, f"line {header_line}", f"header column {k + 1} has no name")
        if name in seen:
            raise InputError(path, f"line {header_line}",
                             f"column '{name}' appears twice (columns {seen[name] + 1} and {k + 1}); "
                             "expected each column once")
        seen[name] = k
    return Table(path, header, rows)
