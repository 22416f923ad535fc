"""Contact detection: a whitened, low-passed residual against a chi-square threshold.

Per sample the residual r (6,) is divided by its band sigma (6,) (:mod:`contact_sensing.residual`):
z = r / sigma is N(0, I) under "no contact" if the band is right. It is low-passed,
y_k = (1 - alpha) y_{k-1} + alpha z_k (alpha = 1: no filter), which keeps a step's full size after a
few samples while the noise variance drops to alpha / (2 - alpha). The statistic

    D_k = (2 - alpha) / alpha * |y_k|²

is then chi-square with 6 degrees of freedom for white residual noise, and D_k > chi2_6^-1(1 - p_fa)
has the per-sample false-alarm probability p_fa (``false_alarm_rate``, default 1e-9: one false alarm
in about 250 years at 125 Hz for white noise). Model error is not white: the band's model term is
there to cover it (fitted from a free-motion run), so the documented rate is nominal, and the tests
check the free-motion runs for zero alarms. Detection latches until D stays below the release
threshold (``release`` x the threshold) for ``release_samples`` samples.

The 6-dof chi-square quantile is computed here in closed form (the survival function of chi2 with an
even number of degrees of freedom, 6: exp(-x/2) (1 + x/2 + x²/8)), solved by bisection.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


def chi2_6_survival(x: float) -> float:
    """P(X > x) for X ~ chi-square with 6 degrees of freedom."""
    h = 0.5 * x
    return float(np.exp(-h) * (1.0 + h + 0.5 * h * h))


def chi2_6_threshold(p: float) -> float:
    """x with P(X > x) = p for chi-square with 6 degrees of freedom (0 < p < 1)."""
    if not 0.0 < p < 1.0:
        raise ValueError(f"false-alarm rate must be in (0, 1), got {p}")
    lo, hi = 0.0, 10.0
    while chi2_6_survival(hi) > p:
        hi *= 2.0
    for _ in range(100):
        mid = 0.5 * (lo + hi)
        if chi2_6_survival(mid) > p:
            lo = mid
        else:
            hi = mid
    return hi


@dataclass(frozen=True)
class DetectorConfig:
    """Settings of :class:`Detector` (module docstring); all can change between samples."""

    false_alarm_rate: float = 1e-9  # per sample, nominal (white Gaussian residual within its band)
    alpha: float = 0.5  # low pass of the whitened residual, 1 = none
    release: float = 0.5  # release when D < release * threshold ...
    release_samples: int = 10  # ... for this many samples in a row

    def validate(self) -> None:
        """ValueError with the reason if a setting is out of range."""
        chi2_6_threshold(self.false_alarm_rate)
        if not 0.0 < self.alpha <= 1.0:
            raise ValueError(f"alpha must be in (0, 1], got {self.alpha}")
        if not 0.0 < self.release <= 1.0:
            raise ValueError(f"release must be in (0, 1], got {self.release}")
        if self.release_samples < 1:
            raise ValueError(f"release_samples must be >= 1, got {self.release_samples}")


@dataclass(frozen=True)
class Detection:
    """One sample's test: statistic D, threshold, ``detected`` (latched), ``onset`` True on the
    sample where a detection starts, and the whitened residual z (6,)."""

    statistic: float
    threshold: float
    detected: bool
    onset: bool
    whitened: np.ndarray


class Detector:
    """The residual test of the module docstring, per sample: ``update(r, sigma) -> Detection``."""

    def __init__(self, config: DetectorConfig = DetectorConfig()):
        self.configure(config)
        self.reset()

    def configure(self, config: DetectorConfig) -> None:
        """New settings, effective from the next sample (live tuning); the state is kept."""
        config.validate()
        self.config = config
        self.threshold = chi2_6_threshold(config.false_alarm_rate)

    def reset(self) -> None:
        """Forget the filter and the latch."""
        self._y = np.zeros(6)
        self.detected = False
        self._quiet = 0

    def update(self, residual, sigma) -> Detection:
        """Test one residual (6,) with its band (6,)."""
        z = np.asarray(residual, dtype=float) / np.asarray(sigma, dtype=float)
        a = self.config.alpha
        self._y = (1.0 - a) * self._y + a * z
        stat = float((2.0 - a) / a * (self._y @ self._y))
        onset = False
        if not self.detected:
            if stat > self.threshold:
                self.detected, onset, self._quiet = True, True, 0
        else:
            self._quiet = self._quiet + 1 if stat < self.config.release * self.threshold else 0
            if self._quiet >= self.config.release_samples:
                self.detected = False
        return Detection(stat, self.threshold, self.detected, onset, z)
