"""The instability criterion of a tuning trial (procedure step 3 in :mod:`experiments.tuning`):
divergence, saturation and structural oscillation, on measured signals only."""
from __future__ import annotations

import math

import numpy as np

from experiments.twin import Record


# structural-oscillation rule (experiments.tuning, step 3 (d)); the same for every controller and experiment
OSC_COUNTS = 3.0  # hysteresis of a reversal, encoder counts


OSC_FACTOR = 3.0  # oscillation frequency / motion frequency


OSC_MIN_REVERSALS = 6  # at least 3 full cycles in the window


DIVERGENCE_FACTOR = 5.0  # x the motion's amplitude


SATURATION_FRACTION = 0.01  # of the samples at the effort limit


# ------------------------------------------------------------------ instability criterion
def reversals(x: np.ndarray, h: float) -> int:
    """Direction reversals of ``x`` with hysteresis ``h``: a reversal is counted when x comes back by
    >= h from its last extreme (the first move of >= h sets the direction and is not counted)."""
    n, d, ext = 0, 0, float(x[0]) if len(x) else 0.0
    for v in np.asarray(x, dtype=float):
        if d == 0:
            if v - ext >= h:
                d, ext = 1, v
            elif ext - v >= h:
                d, ext = -1, v
        elif d == 1:
            if v > ext:
                ext = v
            elif ext - v >= h:
                n, d, ext = n + 1, -1, v
        else:
            if v < ext:
                ext = v
            elif v - ext >= h:
                n, d, ext = n + 1, 1, v
    return n


def _output(setup, rec: Record, j: int) -> np.ndarray:
    """The controlled output of joint j as measured: encoder position, or the base-sensor torque."""
    return rec.tau_est[:, j] if setup.experiment.measure == "torque" else rec.q[:, j]


def oscillation(setup, rec: Record, duration: float) -> dict[int, tuple[int, float, float]]:
    """Per joint under test: (reversals, f_osc Hz, window s) of its output over the second half of the
    test motion, t >= W = duration / 2 (f_osc = reversals / (2 W))."""
    window = duration / 2.0
    sel = rec.t >= window - 1e-9
    out = {}
    for j in setup.joints:
        x = _output(setup, rec, j)[sel]
        n = reversals(x, setup.hysteresis(j)) if x.size and np.all(np.isfinite(x)) else 0
        out[j] = (n, n / (2.0 * window), window)
    return out


def oscillation_threshold(setup, duration: float) -> float:
    """Reversals in the window from which the output oscillates: max(6, 3 x the motion's own)."""
    return max(OSC_MIN_REVERSALS, OSC_FACTOR * 2.0 * setup.frequency * duration / 2.0)


def _tracking_error(setup, rec: Record, j: int) -> np.ndarray:
    """The error the controller sees: encoder θ_d − θ (rad), or τ_des − τ_est (N·m)."""
    if setup.experiment.measure == "torque":
        return rec.tau_des[:, j] - rec.tau_est[:, j]
    return rec.qd[:, j] - rec.q[:, j]


def judge(setup, rec: Record, duration: float | None = None) -> tuple[str, str]:
    """Verdict and reason of a trial by the instability criterion (module docstring, step 3)."""
    duration = duration or setup.experiment.test_duration
    unit = "N·m" if setup.experiment.measure == "torque" else "deg"
    conv = (lambda x: x) if unit == "N·m" else math.degrees
    names = setup.model.joint_names
    for j in setup.joints:
        u = rec.command[:, j]
        if not np.all(np.isfinite(u)):
            return "unstable", f"{names[j]}: non-finite command"
        e = np.abs(_tracking_error(setup, rec, j))
        bound = DIVERGENCE_FACTOR * setup.amplitude[j]
        if not np.all(np.isfinite(e)) or e.max() > bound:
            return "unstable", (f"{names[j]}: error {conv(float(np.nanmax(e))):.4g} {unit} > bound "
                                f"{conv(bound):.4g} {unit}")
        limit = setup.effort_limit[j]
        frac = float(np.mean(np.abs(u) >= limit * (1 - 1e-9)))
        if frac >= SATURATION_FRACTION:
            return "unstable", f"{names[j]}: command at the effort limit {limit:g} N·m on {100 * frac:.1f} % of samples"
    threshold = oscillation_threshold(setup, duration)
    for j, (n, f, window) in oscillation(setup, rec, duration).items():
        if n >= threshold - 1e-9:
            what = "base-sensor torque" if setup.experiment.measure == "torque" else "encoder position"
            return "unstable", (f"{names[j]}: structural oscillation, {n} reversals of the {what} in the last "
                                f"{window:.4g} s (>= {threshold:.3g}: {f:.3g} Hz vs the motion's "
                                f"{setup.frequency:.3g} Hz)")
    return "stable", ""
