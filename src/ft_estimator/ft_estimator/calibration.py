"""Base-sensor calibration: offset subtraction and the 6x6 calibration matrix.

    wrench = C . (reading - offset)

``reading`` is the raw six-axis sample (Fx, Fy, Fz, Mx, My, Mz) in the sensor frame, ``offset`` the
reading of the unloaded sensor and C (row major in the parameter file) undoes the sensor's axis
coupling and gains (identity and zero for a perfect sensor). The result is the wrench the arm
exerts on the sensor, W_base of eq 2.5, in N and N·m about the sensor centre.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


def _finite(values, count: int, what: str) -> np.ndarray:
    try:
        arr = np.asarray(values, dtype=float).ravel()
    except (TypeError, ValueError):
        raise ValueError(f"{what} must be {count} numbers, got {values!r}") from None
    if arr.size != count:
        raise ValueError(f"{what} must have {count} values, got {arr.size}")
    bad = np.flatnonzero(~np.isfinite(arr))
    if bad.size:
        raise ValueError(f"{what} holds non-finite values at indices {bad.tolist()}")
    return arr


@dataclass(frozen=True)
class Calibration:
    """wrench = matrix . (reading - offset)."""

    offset: np.ndarray = field(default_factory=lambda: np.zeros(6))
    matrix: np.ndarray = field(default_factory=lambda: np.eye(6))

    def __post_init__(self):
        object.__setattr__(self, "offset", _finite(self.offset, 6, "sensor offset"))
        object.__setattr__(self, "matrix", _finite(self.matrix, 36, "sensor calibration_matrix").reshape(6, 6))

    @property
    def is_identity(self) -> bool:
        """True for the perfect sensor (zero offset, identity matrix): the reading is the wrench."""
        return not self.offset.any() and np.array_equal(self.matrix, np.eye(6))

    def apply(self, reading: np.ndarray) -> np.ndarray:
        """The calibrated wrench (6,) from a raw reading (6,)."""
        return self.matrix @ (np.asarray(reading, dtype=float) - self.offset)

    def apply_columns(self, raw: np.ndarray) -> np.ndarray:
        """The calibrated wrenches (6, N) of raw readings (6, N), one sample a column (a new array).

        Equal to :meth:`apply` per column to rounding (explicit sums: no BLAS threads for a 6x6).
        """
        if self.is_identity:
            return raw.copy()
        d = raw - self.offset[:, None]
        C = self.matrix
        out = C[:, 0, None] * d[0]
        for m in range(1, 6):
            out += C[:, m, None] * d[m]
        return out
