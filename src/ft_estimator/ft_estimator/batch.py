"""Vectorised estimation over N samples at once (offline runs, benchmarks): pure numpy, no rclpy.

The modes are the per-sample path's own (:func:`ft_estimator.modes.mode_torques` and the functions
it calls); only the evaluation of the model differs: :class:`ChainTerms` evaluates the
:class:`~ft_estimator.modes.Terms` a mode needs for N configurations at once, the sample index last,
with the vectorised kinematics and Newton-Euler loads of ``ArmModel.chain``
(:mod:`arm_description.chain`), in chunks of ``CHUNK`` samples so the temporaries stay in cache.
Calibration is :meth:`Calibration.apply_columns`, the ``svf`` filter :func:`ft_estimator.differentiation.svf_run`.

``transmitted`` (eqs 2.7-2.9) is evaluated in the fused form of eq 2.7, one projection per joint:
tau_model + A (W - W_model) = A_i . X_i with X_i = (W - W_model) + D_i, W_model the sum of all loads
(= ArmModel.base_wrench) and D_i the loads of the bodies distal to joint i (A_i . D_i is RNEA's
torque: g(q) at rest, M a + C v + g in motion; without gravity, eq 2.6, the weights are left out of
D_i). The ``savgol`` filter (a least-squares fit per sample) and a second tare (``retare_after``) are
not vectorised: :func:`supported` says False and callers keep the per-sample path.

Agreement with the per-sample :class:`TorqueEstimator` is to rounding (tests/ft_estimator/test_batch.py
checks 1e-9 relative), not bit for bit: the sums are taken in another order than Pinocchio's.
Units as everywhere: rad, rad/s, rad/s², N and N·m about the sensor centre, s.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from arm_description.chain import Chain
from arm_description.model import ArmModel
from ft_estimator.calibration import Calibration
from ft_estimator.config import EstimatorConfig
from ft_estimator.differentiation import FilterConfig, svf_run
from ft_estimator.modes import dynamic_torques, mode_torques, static_torques, tare_torques
from ft_estimator.torque_map import torque_map_from_frames

CHUNK = 8192  # samples per vectorised pass


def supported(config: EstimatorConfig) -> bool:
    """True when :func:`estimate_batch` handles ``config``: ``static``, ``tare``, and ``dynamic`` with
    the ``svf`` filter (``savgol`` stays per sample); a second tare (``retare_after``) stays per sample."""
    if config.retare_after > 0.0:
        return False
    return config.mode in ("static", "tare") or (config.mode == "dynamic" and config.filter.method == "svf")


# ------------------------------------------------------------------ input checks
def _array(values, shape: tuple, what: str) -> np.ndarray:
    """A float array of ``shape`` (None = free, e.g. the sample count), all finite; ValueError otherwise."""
    try:
        arr = np.asarray(values, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{what} must be numbers, got {type(values).__name__}") from None
    want = "(" + ", ".join("N" if s is None else str(s) for s in shape) + ")"
    if arr.ndim != len(shape) or any(s is not None and a != s for a, s in zip(arr.shape, shape)):
        raise ValueError(f"{what} has shape {arr.shape}, expected {want}")
    if not np.all(np.isfinite(arr)):
        rows = arr.reshape(len(arr), -1) if arr.ndim > 1 else arr[:, None]
        bad = np.flatnonzero(~np.all(np.isfinite(rows), axis=1))
        raise ValueError(f"{what} holds non-finite values in sample(s) {bad[:10].tolist()}"
                         + (f" and {bad.size - 10} more" if bad.size > 10 else ""))
    return arr


def _same_length(**arrays) -> int:
    lengths = {name: len(a) for name, a in arrays.items() if a is not None}
    if len(set(lengths.values())) > 1:
        raise ValueError("inputs differ in length (samples): "
                         + ", ".join(f"{name} {k}" for name, k in lengths.items()))
    N = next(iter(lengths.values()))
    if N == 0:
        raise ValueError("no samples (the inputs are empty)")
    return N


def _positions(model: ArmModel, Q) -> np.ndarray:
    return _array(Q, (None, model.nq), "joint positions")


def _wrenches(W, what: str = "wrench") -> np.ndarray:
    return _array(W, (None, 6), what)


def _soa(a: np.ndarray) -> np.ndarray:
    return np.ascontiguousarray(a.T)


def calibrate(calibration: Calibration, readings) -> np.ndarray:
    """wrench = C (reading - offset) (:mod:`ft_estimator.calibration`) for every row of ``readings`` (N, 6)."""
    return calibration.apply_columns(_soa(_wrenches(readings, "sensor readings"))).T


# ------------------------------------------------------------------ the model at N samples
class ChainTerms:
    """:class:`~ft_estimator.modes.Terms` of N samples at once: the chain (``ArmModel.chain``) at the
    configurations Qt (n, N); wrenches (6, N) or one (6, 1) for all, torques (n, N)."""

    def __init__(self, chain: Chain, Qt: np.ndarray):
        self.chain = chain
        self.Qt = Qt
        self._frames = None

    def frames(self, coms: bool):
        """The forward kinematics of Qt, computed once (again only if centres of mass are asked for later)."""
        if self._frames is None or (coms and not self._frames.coms):
            self._frames = self.chain.forward(self.Qt, coms=coms)
        return self._frames

    def project(self, wrench: np.ndarray) -> np.ndarray:
        """A(q) . W (n, N), eqs 2.10-2.11, as tau_i = z_i . (O_i x F - M)."""
        return Chain.joint_torques(self.frames(coms=False), (wrench[:3], wrench[3:]))

    def transmitted(self, wrench: np.ndarray, velocity=None, acceleration=None, gravity: bool = True) -> np.ndarray:
        """tau_model + A (W - W_model) (n, N) for velocities/accelerations (n, N) (None: at rest), in the
        fused form X_i = (W - W_model) + D_i of the module docstring."""
        chain = self.chain
        f = self.frames(coms=True)
        weights = chain.weights(f, chain.g_sensor)
        inertial = None if velocity is None else chain.inertial(f, velocity, acceleration)
        loads = weights if inertial is None else [(w[0] + d[0], w[1] + d[1]) for w, d in zip(weights, inertial)]
        # W - W_model, W_model = pedestal + all bodies (ArmModel.base_wrench)
        # (the weights' forces are constants: summed before they meet the (3, N) arrays)
        F = wrench[:3] - (chain.pedestal[:3, None] + sum(w[0] for w in weights))
        M = wrench[3:] - chain.pedestal[3:, None]
        for w in weights:
            M = M - w[1]
        for d in inertial or ():
            F = F - d[0]
            M = M - d[1]
        if not gravity:
            distal = inertial
        elif np.array_equal(chain.g_fixed, chain.g_sensor):
            distal = loads
        else:  # a tilted sensor: RNEA's gravity is the world's
            distal = chain.weights(f, chain.g_fixed)
            if inertial is not None:
                distal = [(w[0] + d[0], w[1] + d[1]) for w, d in zip(distal, inertial)]
        X = [None] * chain.n
        for i in reversed(range(chain.n)):
            if distal is not None:
                F, M = F + distal[i][0], M + distal[i][1]
            X[i] = (F, M)
        tau = Chain.joint_torques(f, X)
        if acceleration is not None and chain.armature.any():
            tau += chain.armature[:, None] * acceleration
        return tau


def _chunked(model: ArmModel, Q: np.ndarray, torques) -> np.ndarray:
    """tau (N, n): ``torques(terms, sl)`` (n, len) for every chunk ``sl`` of the samples of Q (N, n)."""
    chain, Qt = model.chain(), _soa(Q)
    out = np.empty(Qt.shape)
    for lo in range(0, Qt.shape[1], CHUNK):
        sl = slice(lo, lo + CHUNK)
        out[:, sl] = torques(ChainTerms(chain, Qt[:, sl]), sl)
    return out.T


# ------------------------------------------------------------------ public pieces
def torque_maps(model: ArmModel, Q) -> np.ndarray:
    """A(q) (N, n, 6) of eq 2.11 for every configuration of Q (N, n): rows [(z_i x O_i)^T, -z_i^T]."""
    return torque_map_from_frames(*model.joint_frames_batch(_positions(model, Q)))


def static_torques_batch(model: ArmModel, Q, W, remove_gravity: bool = False) -> np.ndarray:
    """:func:`ft_estimator.modes.static_torques` (eq 2.7 at rest, eq 2.10; minus g(q), eq 2.6, with
    ``remove_gravity``) for N samples: tau (N, n) from Q (N, n) and calibrated base wrenches W (N, 6)."""
    Q, W = _positions(model, Q), _wrenches(W)
    _same_length(positions=Q, wrench=W)
    Wt = _soa(W)
    return _chunked(model, Q, lambda terms, sl: static_torques(terms, Wt[:, sl], remove_gravity))


def tare_torques_batch(model: ArmModel, Q, W, tare_wrench, tare_torque=None) -> np.ndarray:
    """:func:`ft_estimator.modes.tare_torques` (ch. 2.2.3, eqs 2.10-2.11) for N samples: A(q) (W - W_tare)
    (+ tau_tare (n,) if given), tau (N, n)."""
    Q, W = _positions(model, Q), _wrenches(W)
    _same_length(positions=Q, wrench=W)
    Wt = _soa(W)
    W0 = _array(tare_wrench, (6,), "tare wrench")[:, None]
    tau0 = None if tare_torque is None else _array(tare_torque, (model.nq,), "tare torque")[:, None]
    return _chunked(model, Q, lambda terms, sl: tare_torques(terms, Wt[:, sl], W0, tau0))


def dynamic_torques_batch(model: ArmModel, Q, V, Acc, W, remove_gravity: bool = False) -> np.ndarray:
    """:func:`ft_estimator.modes.dynamic_torques` (full Newton-Euler, eqs 2.7-2.9; minus g(q) with
    ``remove_gravity``) for N samples with given V, Acc (N, n): tau (N, n)."""
    Q = _positions(model, Q)
    V = _array(V, (None, model.nq), "joint velocities")
    Acc = _array(Acc, (None, model.nq), "joint accelerations")
    W = _wrenches(W)
    _same_length(positions=Q, velocities=V, accelerations=Acc, wrench=W)
    Vt, At, Wt = _soa(V), _soa(Acc), _soa(W)
    return _chunked(model, Q, lambda terms, sl: dynamic_torques(terms, Wt[:, sl], Vt[:, sl], At[:, sl],
                                                                remove_gravity))


def differentiate_svf(config: FilterConfig, t, Q) -> tuple[np.ndarray, np.ndarray]:
    """Velocities and accelerations (N, n) of the ``svf`` filter (:mod:`ft_estimator.differentiation`)
    for a fresh filter fed the rows of Q (N, n) at times t (N,) in order: what ``Differentiator``
    returns sample by sample (at rest on the first sample and after a gap > max_gap or a step <= 0)."""
    config.validate()
    if config.method != "svf":
        raise ValueError(f"differentiate_svf: filter method is '{config.method}', not 'svf'")
    Q = _array(Q, (None, None), "joint positions")
    t = _array(t, (None,), "times")
    _same_length(times=t, positions=Q)
    V, Acc = svf_run(config, t, _soa(Q))
    return V.T, Acc.T


# ------------------------------------------------------------------ the whole run
@dataclass(frozen=True)
class BatchEstimate:
    """A whole run's estimate (what :func:`estimate_batch` returns), sample-first arrays."""

    torque: np.ndarray  # (N, n) all joints, URDF order
    wrench: np.ndarray  # (N, 6) calibrated
    velocity: np.ndarray | None  # (N, n) used by ``dynamic`` (filter or measured), else None
    acceleration: np.ndarray | None  # (N, n) filter, ``dynamic`` only
    tare_wrench: np.ndarray  # (6,) the first sample's calibrated wrench
    tare_torque: np.ndarray  # (n,) static torque at the tare


def estimate_batch(model: ArmModel, config: EstimatorConfig, t, Q, readings, velocity=None,
                   calibration: Calibration | None = None) -> BatchEstimate:
    """All samples at once: what a fresh ``TorqueEstimator(model, config, calibration)`` returns when
    fed ``update(t[k], Q[k], readings[k], velocity[k])`` for k = 0..N-1 (the first sample is the tare;
    no re-tare in between). ``t`` (N,) s, ``Q`` (N, n) rad, ``readings`` (N, 6) raw sensor samples;
    ``velocity`` (N, n) rad/s is used only with ``config.use_measured_velocity`` in ``dynamic`` mode.
    ValueError for a shape/length mismatch, non-finite inputs or an unsupported configuration
    (:func:`supported`). The arrays returned are sample-first views (transposes).
    """
    config.validate(list(model.joint_names))
    if not supported(config):
        raise ValueError(f"batch estimation does not support mode '{config.mode}' with filter "
                         f"'{config.filter.method}' (use TorqueEstimator sample by sample)")
    calibration = calibration or Calibration()
    Q = _positions(model, Q)
    raw = _wrenches(readings, "sensor readings")
    t = _array(t, (None,), "times")
    use_velocity = config.mode == "dynamic" and config.use_measured_velocity and velocity is not None
    if use_velocity:
        velocity = _array(velocity, (None, model.nq), "joint velocities")
    _same_length(times=t, positions=Q, readings=raw, velocities=velocity if use_velocity else None)
    Qt = _soa(Q)
    Wt = calibration.apply_columns(_soa(raw))
    chain = model.chain()
    tare_wrench = Wt[:, :1]
    tare_torque = static_torques(ChainTerms(chain, Qt[:, :1]), tare_wrench)
    Vt = At = None
    if config.mode == "dynamic":
        Vt, At = svf_run(config.filter, t, Qt)
        if use_velocity:
            Vt = _soa(velocity)
    tau = np.empty(Qt.shape)
    for lo in range(0, Qt.shape[1], CHUNK):
        sl = slice(lo, lo + CHUNK)
        tau[:, sl] = mode_torques(ChainTerms(chain, Qt[:, sl]), config.mode, config.remove_gravity, Wt[:, sl],
                                  None if Vt is None else Vt[:, sl], None if At is None else At[:, sl],
                                  tare_wrench, tare_torque)
    return BatchEstimate(tau.T, Wt.T, None if Vt is None else Vt.T, None if At is None else At.T,
                         Wt[:, 0].copy(), tare_torque[:, 0])


def estimate_run(estimator, t, Q, readings, velocity=None) -> np.ndarray:
    """:func:`estimate_batch` with a ``TorqueEstimator``'s model, configuration and calibration, as if it
    were reset and fed the rows in order; the torques of its output joints (N, k). The estimator's
    own state is not changed."""
    result = estimate_batch(estimator.model, estimator.config, t, Q, readings, velocity, estimator.calibration)
    return result.torque[:, estimator.output_index]
