"""Model of a six-axis F/T sensor (the AMTI base sensor of the thesis), seeded.

measured = C · lowpass(w_true) + offset + drift(t) + noise, where
- lowpass is first order with cut-off ``bandwidth`` Hz (0 = ideal),
- C is the 6x6 coupling (calibration) matrix (identity = perfectly calibrated),
- offset is constant, drift grows linearly at ``drift_rate`` per second,
- noise is white Gaussian with standard deviation ``noise_sigma`` per axis,
all in (N, N, N, N·m, N·m, N·m). The noise generator is seeded, so a run is reproducible.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass
class SensorModel:
    """The base F/T sensor's measurement model (module docstring), seeded."""
    noise_sigma: np.ndarray = field(default_factory=lambda: np.zeros(6))
    offset: np.ndarray = field(default_factory=lambda: np.zeros(6))
    drift_rate: np.ndarray = field(default_factory=lambda: np.zeros(6))
    bandwidth: float = 0.0  # Hz, 0 = no filter
    coupling: np.ndarray = field(default_factory=lambda: np.eye(6))
    seed: int = 0

    def __post_init__(self):
        for name in ("noise_sigma", "offset", "drift_rate"):
            value = np.asarray(getattr(self, name), dtype=float)
            if value.shape != (6,):
                raise ValueError(f"sensor {name} must have 6 values (Fx..Mz), got {value.tolist()}")
            setattr(self, name, value)
        self.coupling = np.asarray(self.coupling, dtype=float).reshape(6, 6)
        if self.bandwidth < 0:
            raise ValueError(f"sensor bandwidth must be >= 0 Hz, got {self.bandwidth}")
        self.reset()

    def reset(self) -> None:
        """Restart the noise generator from the seed, the filter and the drift from zero."""
        self._rng = np.random.default_rng(self.seed)
        self._filtered: np.ndarray | None = None
        self._time = 0.0
        self._alpha_for: tuple[float, float] | None = None

    def filter(self, wrench: np.ndarray | None, dt: float) -> None:
        """Feed one physics step of the true wrench through the sensor's bandwidth.

        With no bandwidth limit only the last step of a sample period matters; None skips a step.
        """
        self._time += dt
        if wrench is None:
            return
        if self._filtered is None or self.bandwidth == 0.0:
            self._filtered = np.array(wrench, dtype=float)
            return
        if self._alpha_for != (self.bandwidth, dt):  # the exact one-step gain of the first-order lag
            self._alpha = 1.0 - np.exp(-2.0 * np.pi * self.bandwidth * dt)
            self._alpha_for = (self.bandwidth, dt)
        self._filtered += self._alpha * (wrench - self._filtered)

    def read(self) -> np.ndarray:
        """One sample: what the sensor reports now."""
        noise = self._rng.standard_normal(6) * self.noise_sigma
        return self.coupling @ self._filtered + self.offset + self.drift_rate * self._time + noise
