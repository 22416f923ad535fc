"""The external wrench as the residual of the base sensor against the arm's own predicted wrench.

The base sensor reads the wrench the arm exerts on it (eq 2.5): its weight and inertial loads, plus
every external force on the arm moved to the sensor centre. For the measured motion (q, q̇, q̈) the
arm model predicts the first part, W_own = ``ArmModel.base_wrench(q, q̇, q̈)`` (eqs 2.5-2.8, the
``dynamic`` estimator's model: identified parameters applied with ``IdentifiedParameters.apply``);
the velocities and accelerations are the ``dynamic`` mode's, the state-variable filter of the encoder
positions (:mod:`ft_estimator.differentiation`). By Newton-Euler for the whole arm, a force F at a
point p (sensor frame) on any link adds exactly (F, p x F) to the base wrench whatever the motion, so

    r = W_measured - W_own(q, q̇, q̈) = sum_k (F_k, p_k x F_k) + noise + model error.

The expected noise band of r, per axis, is sigma_i = sqrt(s_i² + (e_i + rho |W_dyn,i|)²): s the sensor's
noise (its datasheet or the simulator's ``sensor.noise_sigma``), e the static model error (the
identified parameters' gravity error) and rho, both fitted from a free-motion run by
:func:`contact_sensing.calibrate.fit_band`, and rho the
relative error of the predicted inertial part W_dyn = W_own - W_own(q, 0, 0) (inertial parameters and
the lag of the filtered derivatives). Because the derivatives lag by about 2 zeta / wn (the svf's
delay), |W_dyn,i| in the band is its envelope: the largest |W_dyn,i| over the last ``hold`` seconds
(default twice that delay), so that the band does not collapse while the true inertial wrench is
still large but the lagging prediction crosses zero.

The filtered derivatives lag (about 2 zeta / wn), so in r the true inertial wrench meets a late
prediction: at an abrupt start (a velocity step; the acceleration jumps within a period) the lag term
W_dyn(q̈) - W_dyn(q̈_filtered) is the whole inertial wrench and alarms (PUMA, every joint to 20 deg/s at
once: the statistic 400 x its threshold). The **lag-matched residual** removes that term: the measured
wrench goes through the same low pass H(s) = wn² / (s² + 2 zeta wn s + wn²) (the svf, the same
discretisation) whose derivatives the prediction uses, and the prediction is made at the filtered
state (H q, s H q, s² H q):

    r_H = H[W_measured] - W_own(H q, s H q, s² H q) = H[sum_k (F_k, p_k x F_k)] + noise + model error,

exact for the parts of W_own linear in (q̇, q̈) at a slowly changing configuration, the rest (the
products of velocities, the configuration's change within the filter's memory) is model error of
second order. The contact is seen through H (a step reaches 1 - (1 + wn t) e^(-wn t) of its size),
and H also low-passes the sensor's noise. Detection tests r_H (``Residual.test``); isolation and
identification keep the unfiltered r (the force's full size at once).
"""
from __future__ import annotations

from collections import deque
from dataclasses import dataclass

import numpy as np

from ft_estimator.differentiation import Differentiator, FilterConfig


@dataclass(frozen=True)
class Band:
    """The residual's expected 1-sigma band (see the module docstring): ``sensor`` s (6,), ``model``
    e (6,) in N and N·m, ``relative`` rho (dimensionless)."""

    sensor: np.ndarray
    model: np.ndarray
    relative: float = 0.0

    def sigma(self, dynamic: np.ndarray) -> np.ndarray:
        """sigma (6,) or (N, 6) for the predicted inertial wrench ``dynamic`` of the same shape."""
        return np.sqrt(self.sensor ** 2 + (self.model + self.relative * np.abs(dynamic)) ** 2)


@dataclass(frozen=True)
class Residual:
    """One sample's residual: ``wrench`` r (6,) = measured - ``predicted`` (6,), ``dynamic`` the
    envelope of the inertial part of the prediction (the band's input), ``sigma`` the band (6,), velocity/acceleration the filtered
    joint derivatives used."""

    t: float
    wrench: np.ndarray
    predicted: np.ndarray
    dynamic: np.ndarray
    sigma: np.ndarray
    velocity: np.ndarray
    acceleration: np.ndarray
    matched: np.ndarray | None = None  # the lag-matched residual H (W_measured - W_own) (``matched`` mode)

    @property
    def test(self) -> np.ndarray:
        """The residual the detection tests: the lag-matched one when there is one, else ``wrench``."""
        return self.wrench if self.matched is None else self.matched


class ResidualModel:
    """r = W_measured - W_own(q, q̇, q̈) per sample, q̇, q̈ from the ``dynamic`` mode's filter.

    ``model`` an :class:`ArmModel` with the parameters to trust already applied; ``calibration`` an
    optional :class:`ft_estimator.calibration.Calibration` turning the raw reading into the wrench.
    ``deadband`` (rad/s², per joint or one value): the filtered acceleration is soft-thresholded by it,
    sign(a) max(|a| - deadband, 0), so that the ripple a coarse encoder's steps leave in the filtered
    acceleration (about resolution x wn², :func:`quantization_deadband`) is not predicted as an
    inertial load; the bias it leaves on real accelerations is part of the band's relative term.
    ``tare``: the mean residual of the first ``tare`` samples (taken at rest) is removed from every
    later one (a sensor offset and the gravity-model error at the start pose); 0: no tare.
    ``matched`` (a :class:`FilterConfig`, True = ``filter_config``, None = off): each sample also gets the
    lag-matched residual (module docstring, ``Residual.matched``), which the detection tests; the band's
    inertial term then comes from its prediction. The deadband does not apply to it.
    """

    def __init__(self, model, band: Band, filter_config: FilterConfig = FilterConfig(), calibration=None,
                 tare: int = 0, hold: float | None = None, deadband=0.0, matched: FilterConfig | bool | None = None):
        self.model = model
        self.band = band
        self.hold = 2.0 * 2.0 * filter_config.damping / (2 * np.pi * filter_config.cutoff) if hold is None else hold
        self.calibration = calibration
        self.filter = Differentiator(filter_config, model.nq)
        # the matched residual's H: its own svf on q (H q, s H q, s² H q) and the same H on the wrench
        self.matched = filter_config if matched is True else (matched or None)
        if self.matched is not None:
            self.matched_filter = Differentiator(self.matched, model.nq)
            self.wrench_filter = Differentiator(self.matched, 6)
        self.tare_samples = int(tare)
        self.deadband = np.broadcast_to(np.asarray(deadband, dtype=float), (model.nq,)).copy()
        self.reset()

    def reset(self) -> None:
        """Forget the filter state and the tare."""
        self.filter.reset()
        if self.matched is not None:
            self.matched_filter.reset()
            self.wrench_filter.reset()
        self._tare_sum = np.zeros(6)
        self._tare_n = 0
        self.offset = np.zeros(6)
        self._tare_matched = np.zeros(6)
        self.offset_matched = np.zeros(6)
        self._envelope: deque = deque()

    def envelope(self, t: float, dynamic: np.ndarray) -> np.ndarray:
        """The largest |W_dyn| (6,) per axis over the last ``hold`` s, ``dynamic`` at t included."""
        env = self._envelope
        env.append((t, np.abs(dynamic)))
        while env[0][0] < t - self.hold:
            env.popleft()
        if len(env) == 1:
            return env[0][1]
        return np.max(np.array([d for _, d in env]), axis=0)

    def update(self, t: float, q, measured) -> Residual:
        """The residual of the sample (t s, q rad (n,), measured wrench (6,) N, N·m)."""
        q = np.asarray(q, dtype=float)
        w = np.asarray(measured, dtype=float)
        if self.calibration is not None:
            w = self.calibration.apply(w)
        v, a = self.filter.update(t, q)
        if self.deadband.any():  # soft threshold: the filter's quantization ripple is no acceleration
            a = np.sign(a) * np.maximum(np.abs(a) - self.deadband, 0.0)
        predicted = self.model.base_wrench(q, v, a)
        dynamic = predicted - self.model.base_wrench(q, np.zeros_like(q), np.zeros_like(q))
        r = w - predicted
        matched = None
        if self.matched is not None:  # both sides through H(s): the measured wrench, the prediction at (H q, s H q, s² H q)
            vm, am = self.matched_filter.update(t, q)
            self.wrench_filter.update(t, w)
            qf = self.matched_filter.position
            matched_prediction = self.model.base_wrench(qf, vm, am)
            matched = self.wrench_filter.position - matched_prediction
            dynamic = matched_prediction - self.model.base_wrench(qf, np.zeros_like(q), np.zeros_like(q))
        if self._tare_n < self.tare_samples:
            self._tare_sum += r
            self._tare_n += 1
            self.offset = self._tare_sum / self._tare_n
            if matched is not None:
                self._tare_matched += matched
                self.offset_matched = self._tare_matched / self._tare_n
        r = r - self.offset
        if matched is not None:
            matched = matched - self.offset_matched
        envelope = self.envelope(t, dynamic)
        return Residual(t, r, predicted, envelope, self.band.sigma(envelope), v.copy(), a.copy(), matched)

    @property
    def tared(self) -> bool:
        """True once the tare (if any) is complete."""
        return self._tare_n >= self.tare_samples


def quantization_deadband(resolution, filter_config: FilterConfig, factor: float = 1.0) -> np.ndarray:
    """``factor`` x resolution x wn² (rad/s²): the size of the acceleration ripple the svf makes of an
    encoder's quantization steps (``resolution`` rad, per joint)."""
    wn = 2.0 * np.pi * filter_config.cutoff
    return factor * np.asarray(resolution, dtype=float) * wn * wn
