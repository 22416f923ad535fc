"""Outlier-robust weights for the least squares of thesis eqs 4.15 / 4.34 (Huber's M-estimator by
iteratively reweighted least squares): a row whose normalised residual z exceeds ``k`` gets weight
k / |z|, so one bad stop or a burst of bad samples pulls on the fit like a residual of k standard
deviations, not like its own size. Rows within ``k`` keep full weight (the plain least squares when
there are no outliers)."""
from __future__ import annotations

import numpy as np

#: Huber's constant: 95 % efficiency on Gaussian noise
HUBER_K = 1.345
ROBUST = ("huber",)


def huber_weights(z: np.ndarray, k: float = HUBER_K) -> np.ndarray:
    """Weights min(1, k / |z|) of residuals normalised by their noise."""
    a = np.abs(np.asarray(z, float))
    return np.where(a <= k, 1.0, k / np.maximum(a, 1e-300))
