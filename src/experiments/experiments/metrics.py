"""Error measures of the thesis' experiments, computed from recorded time series.

All inputs are numpy arrays sampled once per control period; angles in rad, lengths in m. Results
are ``{"value": ..., "unit": ...}`` dicts ready for results.json.
"""
from __future__ import annotations

import numpy as np

from experiments.circle_fit import circle_fit  # noqa: F401  (the analysis' circle, shared with tuning)


def metric(value: float | None, unit: str) -> dict:
    """A results.json metric: ``{"value": float or None, "unit": unit}``."""
    return {"value": None if value is None else float(value), "unit": unit}


def tracking(desired: np.ndarray, actual: np.ndarray, skip: int = 0) -> dict:
    """RMS and maximum of desired - actual, in degrees (thesis Tables 2.1-2.4), after ``skip`` samples."""
    error = np.degrees(np.asarray(desired)[skip:] - np.asarray(actual)[skip:])
    return {
        "rms_error": metric(np.sqrt(np.mean(error**2)), "deg"),
        "max_error": metric(np.max(np.abs(error)), "deg"),
    }


def radial(points: np.ndarray, centre: np.ndarray, radius: float, normal: np.ndarray, skip: int = 0) -> dict:
    """Radial error of end-effector points about a circle (centre, radius, plane normal), in mm.

    The radial error is the distance of each point, projected on the circle's plane, from the circle.
    """
    n = np.asarray(normal, dtype=float) / np.linalg.norm(normal)
    rel = np.asarray(points)[skip:] - centre
    in_plane = rel - np.outer(rel @ n, n)
    err = (np.linalg.norm(in_plane, axis=1) - radius) * 1e3
    return {
        "radial_rms_error": metric(np.sqrt(np.mean(err**2)), "mm"),
        "radial_max_error": metric(np.max(np.abs(err)), "mm"),
    }


def path_error(desired_points: np.ndarray, points: np.ndarray, skip: int = 0) -> dict:
    """Distance between desired and actual end-effector points at each sample, in mm."""
    err = np.linalg.norm(np.asarray(points)[skip:] - np.asarray(desired_points)[skip:], axis=1) * 1e3
    return {
        "path_rms_error": metric(np.sqrt(np.mean(err**2)), "mm"),
        "path_max_error": metric(np.max(np.abs(err)), "mm"),
    }


def torque_tracking(desired: np.ndarray, actual: np.ndarray, skip: int = 0) -> dict:
    """RMS and maximum torque tracking error (N·m), and the RMS relative to the desired peak."""
    d, a = np.asarray(desired)[skip:], np.asarray(actual)[skip:]
    err = d - a
    peak = np.max(np.abs(d))
    return {
        "rms_torque_error": metric(np.sqrt(np.mean(err**2)), "N·m"),
        "max_torque_error": metric(np.max(np.abs(err)), "N·m"),
        "rms_torque_error_relative": metric(np.sqrt(np.mean(err**2)) / peak if peak > 0 else None, "ratio"),
    }


def ratio(numerator: dict, denominator: dict) -> dict:
    """numerator / denominator of two metrics of the same unit (None if undefined)."""
    if numerator["unit"] != denominator["unit"]:
        raise ValueError(f"cannot compare {numerator['unit']} with {denominator['unit']}")
    a, b = numerator["value"], denominator["value"]
    return metric(a / b if a is not None and b else None, "ratio")


def improvement(baseline: dict, better: dict) -> dict:
    """Relative improvement 1 - better/baseline, in percent (thesis: 'a 77 % improvement in RMS')."""
    r = ratio(better, baseline)["value"]
    return metric(None if r is None else (1.0 - r) * 100.0, "%")
