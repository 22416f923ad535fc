"""Payload estimation: the mass, centre of mass and (in motion) inertia of a grasped load from the change
of the base wrench (beyond the thesis; the identification of ch. 4 restricted to one body).

A load held rigidly by the last link adds its standard parameters dphi (m, m c, I about the body
origin; :mod:`identification.parameters`) to the last body's, and the base wrench is linear in them
(the regressors of :mod:`identification.regressor`, eq 4.7 at rest, eqs 4.11/4.26 in motion)::

    w_loaded - w_unloaded = G_n(q) dphi - d/dt (H_n(q, qdot) dphi)

with G_n, H_n the last body's columns of the base-wrench regressors. Two estimates:

- :func:`estimate_static` (at rest): dphi = (m, m c) from the wrench change at one or more poses.
  The force gives m (3 equations); the moment (p + R c) x m g gives the two components of c normal
  to gravity (in body axes R^T g varies with the pose): one pose fixes them, poses where the last
  link is turned differently against gravity fix the third. At one pose the component of c along
  gravity is taken from ``com_prior`` (the known structure, e.g. a gripper's load on its tool axis);
  ``observed`` says how many components came from the data.
- :func:`estimate_motion` (in motion): all 10 parameters (or the 4 of mass) from a stream of samples,
  the arm's own wrench removed with its known (URDF or identified) parameters, both sides filtered
  by the double filter of eqs 4.25-4.27 (:class:`identification.filters.DoubleFilter`: no
  acceleration needed, only the joint velocities); from encoder positions the velocities are
  :mod:`ft_estimator.differentiation`'s state-variable filter, positions and wrench filtered alike
  (:func:`smoothed`).

- :class:`RestPayload`: the at-rest estimate of a sample stream (rest windows, stops, the reference
  captured before the grasp), what the ``payload_estimator`` node (:mod:`identification.payload_node`)
  runs.

The reference (the unloaded wrench) cancels the sensor offset and most of the model error:
:func:`wrench_change` takes it measured at rest before the grasp (at the same poses, or at others,
corrected by the model's prediction), :func:`sensor_offset` for the motion estimate.

Contract: wrenches are the arm on the sensor, sensor frame, (N, N·m) about its centre; q in rad,
qdot in rad/s; the result's ``com`` (m) and ``inertia`` (kg·m², about the COM) are in the axes of
``frame`` (default ``tool0``, the flange, fixed to the last link), SI units throughout.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from identification.filters import DoubleFilter
from identification.parameters import ParameterSpace, to_link_inertial
from identification.regressor import WrenchRegressor

#: default sensor noise (N, N·m), used as the weights of the least squares (force and moment rows differ in unit)
DEFAULT_SIGMA = (0.5, 0.5, 0.5, 0.05, 0.05, 0.05)


class PayloadError(ValueError):
    """The data cannot give the payload (too few samples, wrong shapes, no mass seen); the reason in words."""


@dataclass(frozen=True)
class PayloadEstimate:
    """A payload: ``mass`` kg, ``com`` (3,) m and ``inertia`` (3, 3) kg·m² about the COM (None when not
    identified) in the axes of ``frame``; ``observed`` COM components from the data (3, or 2 at one pose
    with the rest from the prior); ``samples`` used, ``residual_rms`` (6,) of the fit (N, N·m)."""

    mass: float
    com: np.ndarray
    frame: str
    inertia: np.ndarray | None = None
    observed: int = 3
    samples: int = 0
    residual_rms: np.ndarray = field(default_factory=lambda: np.zeros(6))

    def as_dict(self) -> dict:
        """Plain numbers (results.json, YAML)."""
        return {"mass": float(self.mass), "com": [float(x) for x in self.com], "frame": self.frame,
                "inertia": None if self.inertia is None else np.asarray(self.inertia).tolist(),
                "observed": int(self.observed), "samples": int(self.samples),
                "residual_rms": [float(x) for x in self.residual_rms]}


class PayloadRegressor:
    """The last body's columns of the base-wrench regressors of ``model`` and the fixed placement of
    ``frame`` in that body (the payload's parameters are identified in the body frame and reported in
    ``frame``'s axes)."""

    def __init__(self, model, frame: str = "tool0"):
        self.model = model
        self.frame = frame
        self.space = ParameterSpace.from_model(model, "inertial")
        self.regressor = WrenchRegressor(model, self.space)
        self.body = self.space.n_bodies - 1
        self.columns = self.body * self.space.per_body + np.arange(10)
        pm = model.model
        if not pm.existFrame(frame):
            raise PayloadError(f"frame '{frame}' is not in the arm's URDF")
        f = pm.frames[pm.getFrameId(frame)]
        if f.parentJoint != pm.njoints - 1:
            raise PayloadError(f"frame '{frame}' is not fixed to the last link (a payload is held by the last link)")
        self.placement = f.placement  # frame in the body (joint) frame

    def to_frame(self, dphi: np.ndarray) -> tuple[float, np.ndarray, np.ndarray]:
        """(mass, com, inertia about the COM) in ``frame`` axes from 10 body-frame parameters."""
        m, c_body, i6 = to_link_inertial(dphi)
        R, p = self.placement.rotation, self.placement.translation
        com = R.T @ (c_body - p)
        ixx, ixy, ixz, iyy, iyz, izz = i6
        I_body = np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])
        return m, com, R.T @ I_body @ R

    def from_frame(self, com) -> np.ndarray:
        """A point given in ``frame`` as a point of the body frame."""
        return self.placement.act(np.asarray(com, float))


def _weights(sigma) -> np.ndarray:
    s = np.asarray(DEFAULT_SIGMA if sigma is None else sigma, float).reshape(6)
    if np.any(~np.isfinite(s)) or np.any(s <= 0):
        raise PayloadError(f"sigma must be six positive noise levels (N, N·m), got {s.tolist()}")
    return 1.0 / s


def _check(Q: np.ndarray, W: np.ndarray, n: int, what: str) -> tuple[np.ndarray, np.ndarray]:
    Q = np.atleast_2d(np.asarray(Q, float))
    W = np.atleast_2d(np.asarray(W, float))
    if Q.shape[1] != n or W.shape != (Q.shape[0], 6):
        raise PayloadError(f"{what}: positions (N, {n}) and wrenches (N, 6) expected, got {Q.shape} and {W.shape}")
    if not (np.all(np.isfinite(Q)) and np.all(np.isfinite(W))):
        raise PayloadError(f"{what}: non-finite positions or wrenches")
    return Q, W


def wrench_change(model, Q, W, Q_ref, W_ref) -> np.ndarray:
    """The base wrench's change (N, 6) due to the load: the loaded readings W at rest at Q minus the
    unloaded reference readings W_ref at rest at Q_ref (one row, or one per row of Q), corrected by what
    ``model`` predicts for the difference of the poses (exact when Q_ref == Q, and the sensor offset
    cancels whatever the poses)."""
    n = model.nq
    Q, W = _check(Q, W, n, "loaded samples")
    Q_ref, W_ref = _check(Q_ref, W_ref, n, "reference samples")
    if Q_ref.shape[0] not in (1, Q.shape[0]):
        raise PayloadError(f"one reference or one per sample expected, got {Q_ref.shape[0]} for {Q.shape[0]}")
    zero = np.zeros(n)
    pred = np.array([model.base_wrench(q, zero, zero) for q in Q])
    pred_ref = np.array([model.base_wrench(q, zero, zero) for q in Q_ref])
    return W - W_ref - (pred - pred_ref)


def sensor_offset(model, Q_ref, W_ref) -> np.ndarray:
    """The sensor offset (6,) from unloaded readings at rest: mean of measured minus predicted."""
    Q_ref, W_ref = _check(Q_ref, W_ref, model.nq, "reference samples")
    zero = np.zeros(model.nq)
    return np.mean(W_ref - np.array([model.base_wrench(q, zero, zero) for q in Q_ref]), axis=0)


def estimate_static(model, Q, dW, frame: str = "tool0", com_prior=(0.0, 0.0, 0.0), sigma=None,
                    rcond: float = 1e-6) -> PayloadEstimate:
    """Mass and COM of the load from the base wrench changes ``dW`` (N, 6) at rest at ``Q`` (N, n)
    (see the module docstring; :func:`wrench_change` gives dW). ``com_prior`` (m, ``frame``) supplies the
    COM components the poses cannot see (along gravity, at a single orientation of the last link)."""
    reg = PayloadRegressor(model, frame)
    Q, dW = _check(Q, dW, model.nq, "payload samples")
    w = _weights(sigma)
    G = reg.regressor.gravity_regressor(Q, columns=reg.columns[:4])  # (N, 6, 4)
    A = (G * w[None, :, None]).reshape(-1, 4)
    b = (dW * w[None, :]).reshape(-1)
    # the mass from the force rows alone (the moment rows carry m only through p x m g)
    Af, bf = A.reshape(-1, 6, 4)[:, :3, 0].reshape(-1), b.reshape(-1, 6)[:, :3].reshape(-1)
    mass = float(Af @ bf / (Af @ Af))
    if not mass > 0:
        raise PayloadError(f"no load seen: the force change gives a mass of {mass:.4g} kg")
    x0 = np.concatenate([[mass], mass * reg.from_frame(com_prior)])
    # the first moments: the minimum-norm correction of the prior (what the data cannot see stays the prior's)
    M = A[:, 1:]
    s = np.linalg.svd(M, compute_uv=False)
    observed = int(np.sum(s > rcond * s[0])) if s.size and s[0] > 0 else 0
    dx = np.linalg.lstsq(M, b - A @ x0, rcond=rcond)[0]
    x = x0.copy()
    x[1:] += dx
    dphi = np.concatenate([x, np.zeros(6)])
    m, com, _ = reg.to_frame(dphi)
    res = (b - A @ x).reshape(-1, 6) / w
    return PayloadEstimate(m, com, frame, None, observed, Q.shape[0], np.sqrt(np.mean(res**2, axis=0)))


def smoothed(t, Q, W, cutoff: float = 5.0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Positions, velocities and wrenches through the same state-variable filter of
    :mod:`ft_estimator.differentiation` (``svf``, ``cutoff`` Hz, critically damped): (Q_f, QD_f, W_f).

    The velocity of encoder positions needs a filter (a Titan II resolver count over 7 ms is 0.2 rad/s),
    and a filter delays: filtering the positions and the wrench by the same H(s) keeps them consistent
    (the wrench of the delayed motion is the delayed wrench up to the regressor's curvature), where a
    filtered velocity next to raw positions and wrenches is off by the delay (about 2 zeta / wn)."""
    from ft_estimator.differentiation import FilterConfig, svf_run

    config = FilterConfig(cutoff=cutoff)
    wn = 2.0 * np.pi * cutoff
    t = np.asarray(t, float)

    def lowpass(X):
        V, A = svf_run(config, t, np.asarray(X, float).T)
        return (np.asarray(X, float).T - (A + 2.0 * config.damping * wn * V) / wn**2).T, V.T

    Qf, QD = lowpass(Q)
    Wf, _ = lowpass(W)
    return Qf, QD, Wf


def estimate_motion(model, t, Q, QD, W, offset=None, frame: str = "tool0", inertia: bool = True,
                    bandwidth: float = 2 * np.pi * 5.0, sampling: str = "point", sigma=None,
                    skip: float = 1.0, cutoff: float = 5.0) -> PayloadEstimate:
    """Mass, COM and (``inertia``) the rotational inertia of the load from samples in motion.

    ``t`` (N,) s at a constant period, ``Q``/``QD`` (N, n) rad, rad/s, ``W`` (N, 6) the loaded readings,
    ``offset`` (6,) the sensor offset (:func:`sensor_offset`, default 0). ``QD`` None (encoder data):
    Q and W are first filtered alike and QD is the filter's (:func:`smoothed`, ``cutoff`` Hz). The arm's
    own wrench is ``model``'s (its current, unloaded parameters); ``bandwidth`` (rad/s) is the l = d of
    the double filter (eq 4.25, ``sampling`` as in :class:`~identification.filters.DoubleFilter`); the
    first ``skip`` s of filtered samples (the filters' start) are left out of the fit."""
    reg = PayloadRegressor(model, frame)
    n = model.nq
    Q, W = _check(Q, W, n, "payload samples")
    t = np.asarray(t, float).reshape(-1)
    if t.size != Q.shape[0]:
        raise PayloadError(f"{t.size} times for {Q.shape[0]} samples")
    if QD is None:
        Q, QD, W = smoothed(t, Q, W, cutoff)
    QD = np.asarray(QD, float).reshape(Q.shape)
    if t.size != Q.shape[0] or t.size < 10:
        raise PayloadError(f"at least 10 samples with their times expected, got {t.size} times for {Q.shape[0]} samples")
    dt = np.diff(t)
    T = float(np.median(dt))
    if not T > 0 or np.max(np.abs(dt - T)) > 1e-3 * T:
        raise PayloadError("the samples must be at a constant period")
    w = _weights(sigma)
    offset = np.zeros(6) if offset is None else np.asarray(offset, float).reshape(6)
    kin = reg.regressor.kinematics(Q)
    G = reg.regressor.gravity_regressor(Q, kin=kin)
    H = reg.regressor.momentum_regressor(Q, QD, kin=kin)
    F = DoubleFilter(bandwidth, bandwidth, T, sampling).regressor(G, H)  # (N', 6, P)
    data = DoubleFilter(bandwidth, bandwidth, T, sampling).data(W - offset)
    own = F @ reg.space.true_vector(model)
    cols = reg.columns if inertia else reg.columns[:4]
    start = int(round(skip / T))
    if F.shape[0] - start < 10:
        raise PayloadError(f"{t.size} samples are too few after the {skip} s the filters need")
    A = (F[start:, :, cols] * w[None, :, None]).reshape(-1, cols.size)
    b = ((data - own)[start:] * w[None, :]).reshape(-1)
    x = np.linalg.lstsq(A, b, rcond=None)[0]
    if not x[0] > 0:
        raise PayloadError(f"no load seen: the fit gives a mass of {x[0]:.4g} kg")
    dphi = np.concatenate([x, np.zeros(10 - x.size)])
    m, com, I = reg.to_frame(dphi)
    res = (b - A @ x).reshape(-1, 6) / w
    return PayloadEstimate(m, com, frame, I if inertia else None, 3, A.shape[0] // 6,
                           np.sqrt(np.mean(res**2, axis=0)))


#: a rest window's readings stay within this many sensor sigmas of their mean (else the wrench changed)
STEADY = 6.0


class RestPayload:
    """The at-rest payload estimate of a stream of samples (the payload node's library side, no ROS).

    Feed every sample to :meth:`add` (time s, positions rad, wrench N, N·m). The last ``rest_time`` s
    of samples are a *rest window* when every joint stays within ``tolerance`` rad and every reading within
    :data:`STEADY` sensor sigmas (``sigma``) of the window's mean. :meth:`capture_reference`
    takes the current window's mean as the unloaded reference (the arm at rest before the grasp);
    afterwards every rest window is a stop: a new stop when the pose differs from the last one by more
    than ``tolerance`` (rad) or its mean wrench by more than :data:`STEADY` sigmas (the load arrived),
    otherwise the last stop's average grows. :meth:`estimate` is :func:`estimate_static` over the stops
    of the loaded arm (one row each; a stop whose force differs from the reference by less than STEADY
    sigmas shows no load and is left out), the reference corrected by the model for the pose change
    (:func:`wrench_change`)."""

    def __init__(self, model, frame: str = "tool0", rest_time: float = 0.5, tolerance: float = 2e-3,
                 com_prior=(0.0, 0.0, 0.0), sigma=None):
        PayloadRegressor(model, frame)  # checks the frame
        self.model, self.frame, self.rest_time, self.tolerance = model, frame, float(rest_time), float(tolerance)
        self.com_prior, self.sigma = tuple(float(x) for x in com_prior), sigma
        self.noise = 1.0 / _weights(sigma)
        self.window: list[tuple[float, np.ndarray, np.ndarray]] = []
        self.reference: tuple[np.ndarray, np.ndarray] | None = None
        self.stops: list[list] = []  # [sum q, sum w, count]

    def reset(self) -> None:
        """Forget everything (time went back): no window, no reference, no stops."""
        self.window.clear()
        self.reference = None
        self.stops.clear()

    def add(self, t: float, q, w) -> bool:
        """One sample; True when it completed a rest window (then a stop of the loaded arm was updated,
        if a reference is set)."""
        q, w = np.asarray(q, float), np.asarray(w, float)
        self.window.append((float(t), q, w))
        while len(self.window) > 1 and self.window[1][0] <= t - self.rest_time:
            self.window.pop(0)  # keep the one sample at or before t - rest_time: the window spans rest_time
        rest = self.at_rest()
        if rest is None or self.reference is None:
            return rest is not None
        q_mean, w_mean = rest
        last = self.stops[-1] if self.stops else None
        if last is not None and np.max(np.abs(last[0] / last[2] - q_mean)) <= self.tolerance \
                and np.all(np.abs(last[1] / last[2] - w_mean) <= STEADY * self.noise):
            stop = self.stops[-1]
            stop[0] = stop[0] + q
            stop[1] = stop[1] + w
            stop[2] += 1
        else:
            n = len(self.window)
            self.stops.append([q_mean * n, w_mean * n, n])
        return True

    def at_rest(self) -> tuple[np.ndarray, np.ndarray] | None:
        """(mean q, mean w) of the current window if it spans ``rest_time`` at rest, else None."""
        if len(self.window) < 2 or self.window[-1][0] - self.window[0][0] < self.rest_time:
            return None
        Q = np.array([s[1] for s in self.window])
        if np.max(np.ptp(Q, axis=0)) > self.tolerance:
            return None
        W = np.array([s[2] for s in self.window])
        w_mean = W.mean(axis=0)
        # a steady wrench too: a window across the grasp (the arm still, the load arriving) is no stop
        if np.any(np.abs(W - w_mean) > STEADY * self.noise):
            return None
        return Q.mean(axis=0), w_mean

    def capture_reference(self) -> tuple[np.ndarray, np.ndarray] | None:
        """Take the current rest window as the unloaded reference (stops restart); None if not at rest."""
        rest = self.at_rest()
        if rest is not None:
            self.reference = rest
            self.stops.clear()
            self.window.clear()  # the loaded arm's stops are made of samples after this one
        return rest

    def estimate(self) -> PayloadEstimate | None:
        """The payload from the stops since the reference (None without a reference or a stop)."""
        if self.reference is None or not self.stops:
            return None
        Q = np.array([s[0] / s[2] for s in self.stops])
        W = np.array([s[1] / s[2] for s in self.stops])
        dW = wrench_change(self.model, Q, W, self.reference[0][None], self.reference[1][None])
        loaded = np.linalg.norm(dW[:, :3], axis=1) > STEADY * np.linalg.norm(self.noise[:3])
        if not loaded.any():
            return None
        return estimate_static(self.model, Q[loaded], dW[loaded], self.frame, self.com_prior, self.sigma)
