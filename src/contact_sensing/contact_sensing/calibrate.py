"""The residual band fitted from a free-motion run (no contact), for a given detector.

The band's model terms (e per axis, rho; :class:`contact_sensing.residual.Band`) are what the model
cannot predict; they are measured on a calibration run (an excitation motion without contact,
recorded with the sensor and the parameters the estimator will use), never on the runs they are
then judged on:

1. shape: per axis, e is the smallest value for which the ``quantile`` of |r_i| / sigma_i over the
   slowest tenth of the run (the smallest predicted inertial wrench) is at most 3.29 (the
   two-sided Gaussian 0.999 point); then rho, the smallest value for which the same holds over the
   whole run on every axis (the motion's share of the model error);
2. scale: for each factor of e in E_SCALES, rho is multiplied by the smallest factor >= 1 (at most
   MAX_SCALE) for which the detection statistic of the whole run
   (:class:`contact_sensing.detection.Detector`, run sample by sample) stays at or below ``margin``
   x the threshold (the residual's model error is correlated across axes and in time, which the
   per-axis shape does not capture); of these bands the one with the smallest mean sigma over the
   run is returned.
"""
from __future__ import annotations

import numpy as np

from contact_sensing.detection import Detector, DetectorConfig
from contact_sensing.residual import Band

MAX_SCALE = 64.0
#: the factors of e tried; for each, rho's smallest factor is searched (step 2 of the module docstring)
E_SCALES = (1.0, 1.25, 1.5, 2.0, 2.5, 3.0, 4.0, 6.0, 8.0)

def _quantile_scale(r, s, d, rho, quantile) -> float:
    """The smallest e with quantile(r / sqrt(s² + (e + rho d)²)) <= 3.29."""
    lo, hi = 0.0, float(r.max() / 3.29 + 1e-12) if r.size else 0.0
    for _ in range(40):  # the quantile decreases with e
        mid = 0.5 * (lo + hi)
        if np.quantile(r / np.sqrt(s ** 2 + (mid + rho * d) ** 2), quantile) > 3.29:
            lo = mid
        else:
            hi = mid
    return hi


def _relative(r, s, e, d, quantile) -> float:
    """The smallest rho with quantile(r / sqrt(s² + (e + rho d)²)) <= 3.29."""
    lo, hi = 0.0, 1.0
    ratio = lambda rho: np.quantile(r / np.sqrt(s ** 2 + (e + rho * d) ** 2), quantile)  # noqa: E731
    while ratio(hi) > 3.29 and hi < 1e6:
        lo, hi = hi, hi * 2.0
    for _ in range(40):
        mid = 0.5 * (lo + hi)
        if ratio(mid) > 3.29:
            lo = mid
        else:
            hi = mid
    return hi


def max_statistic(residuals, sigma, config: DetectorConfig) -> float:
    """The largest detection statistic over a run of residuals (N, 6) with their bands (N, 6)."""
    det = Detector(DetectorConfig(config.false_alarm_rate, config.alpha, config.release, config.release_samples))
    return max(det.update(r, sg).statistic for r, sg in zip(residuals, sigma))


def fit_band(residuals, dynamic, sensor, config: DetectorConfig = DetectorConfig(), quantile: float = 0.999,
             margin: float = 0.5) -> Band:
    """The band of a free-motion run: residuals (N, 6), predicted inertial wrenches (N, 6), the sensor's
    noise sigma (6,) (module docstring)."""
    residuals, dynamic = np.asarray(residuals, float), np.asarray(dynamic, float)
    s = np.asarray(sensor, dtype=float)
    mag = np.abs(dynamic)
    quiet = mag <= np.quantile(mag, 0.1, axis=0)  # the slowest tenth of the run, per axis
    e = np.array([_quantile_scale(np.abs(residuals[quiet[:, i], i]), s[i], np.zeros(int(quiet[:, i].sum())),
                                  0.0, quantile) for i in range(6)])
    rho = max(_relative(np.abs(residuals[:, i]), s[i], e[i], mag[:, i], quantile) for i in range(6))
    threshold = Detector(config).threshold

    def too_high(ke: float, kr: float) -> bool:
        return max_statistic(residuals, Band(s, e * ke, rho * kr).sigma(dynamic), config) > margin * threshold

    def smallest(test) -> float:
        """The smallest factor k >= 1 (to 1e-3 relative) with not test(k), up to MAX_SCALE (or inf)."""
        lo, hi = 1.0, 1.0
        while test(hi):
            lo, hi = hi, hi * 2.0
            if hi > MAX_SCALE:
                return np.inf
        if hi > 1.0:
            for _ in range(12):
                mid = 0.5 * (lo + hi)
                lo, hi = (mid, hi) if test(mid) else (lo, mid)
        return hi

    best = None
    for ke in E_SCALES:
        kr = smallest(lambda k: too_high(ke, k))
        if not np.isfinite(kr):
            continue
        band = Band(s, e * ke, rho * kr)
        mean = float(np.mean(band.sigma(dynamic)))
        if best is None or mean < best[0]:
            best = (mean, band)
    if best is None:
        raise ValueError("the run's residual cannot be covered by a band: is there a contact in it?")
    return best[1]
