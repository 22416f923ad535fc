"""The circle through end-effector points (plane and centre), for radial errors: used by the
tuning's comparison runs and by basesense's experiment analysis alike. No ROS here."""
from __future__ import annotations

import numpy as np


def circle_fit(points: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Centre, unit normal and in-plane basis (2 x 3) of the circle through ``points`` (N x 3, on a
    circle or an arc of one): the plane by SVD about the mean, then the centre by the algebraic
    least-squares fit x² + y² = 2ax + 2by + c in that plane, exact for points on any arc. (The mean of
    the points is the centre only for a whole, evenly sampled circle: on the first third of the Titan
    circle it lies 12.4 mm from the 15 mm circle's centre, which a radial error would count.)"""
    pts = np.asarray(points, dtype=float)
    mean = pts.mean(axis=0)
    vt = np.linalg.svd(pts - mean, full_matrices=False)[2]
    basis, normal = vt[:2], vt[2]
    xy = (pts - mean) @ basis.T
    lhs = np.c_[2.0 * xy, np.ones(len(xy))]
    (a, b, _), *_ = np.linalg.lstsq(lhs, np.sum(xy**2, axis=1), rcond=None)
    return mean + a * basis[0] + b * basis[1], normal, basis
