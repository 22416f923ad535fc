"""Joint encoders: positions quantized to the encoder resolution, velocity as a real controller has
it, the backward difference of quantized positions over the sample period (thesis chapter 2.3:
0.0058 deg for the PUMA; 0.087 deg for the Titan II's resolvers)."""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass
class Encoder:
    """Quantizing encoder with backward-difference velocity, per joint."""
    resolution: np.ndarray  # rad per count, per joint (0 = not quantized)
    _last: np.ndarray | None = field(default=None, init=False)

    def __post_init__(self):
        self.resolution = np.asarray(self.resolution, dtype=float)

    def reset(self) -> None:
        """Forget the last reading (the next velocity is 0)."""
        self._last = None

    def quantize(self, q: np.ndarray) -> np.ndarray:
        """Positions rounded to whole counts (joints of resolution 0 unchanged)."""
        res = self.resolution
        return np.where(res > 0, np.round(q / np.where(res > 0, res, 1.0)) * res, q)

    def read(self, q: np.ndarray, period: float) -> tuple[np.ndarray, np.ndarray]:
        """Quantized positions and backward-difference velocities for one sample."""
        qm = self.quantize(q)
        vm = np.zeros_like(qm) if self._last is None else (qm - self._last) / period
        self._last = qm
        return qm, vm
