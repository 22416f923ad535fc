"""Excitation trajectories: finite Fourier series optimised for the condition number of the
filtered base regressor, within joint position, velocity and torque limits (thesis 4.3.2: "suitably
exciting trajectories were those which yielded well-conditioned (Y^T Y) matrices").

Per moving joint j (Swevers' parametrisation, base pulsation w_f, harmonics k = 1..K)::

    q_j(t) = q0_j + sum_k  a_jk/(k w_f) sin(k w_f t) - b_jk/(k w_f) cos(k w_f t)

with sum_k a_jk = 0 and sum_k k b_jk = 0 imposed (the last harmonic absorbs them) so that the arm
starts at rest with zero acceleration: a tracking controller can follow it from a standstill.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from identification.base_params import find_base_parameters
from identification.filters import DoubleFilter
from identification.parameters import ParameterSpace
from identification.regressor import WrenchRegressor


@dataclass
class FourierTrajectory:
    """Finite Fourier series excitation (Swevers et al. form): q_i(t) = q0_i + sum_k a_ik/(k w) sin(k w t) - b_ik/(k w) cos(k w t), rad."""
    q0: np.ndarray  # (n,) offsets (held joints: their angle)
    a: np.ndarray  # (n, K) (rad/s)
    b: np.ndarray  # (n, K)
    omega: float  # base pulsation w_f, rad/s

    @property
    def period(self) -> float:
        """Period of the excitation [s]."""
        return 2 * np.pi / self.omega

    def __call__(self, t) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(q, qd, qdd), each (len(t), n)."""
        t = np.atleast_1d(np.asarray(t, float))
        K = self.a.shape[1]
        k = np.arange(1, K + 1)
        wt = np.outer(t, k * self.omega)  # (N, K)
        s, c = np.sin(wt), np.cos(wt)
        wk = k * self.omega
        q = self.q0 + s @ (self.a / wk).T - c @ (self.b / wk).T
        qd = c @ self.a.T + s @ self.b.T
        qdd = -s @ (self.a * wk).T + c @ (self.b * wk).T
        return q, qd, qdd

    def to_dict(self) -> dict:
        """The trajectory as plain data (the excitation YAML's form)."""
        return {"type": "fourier", "omega": float(self.omega), "period": float(self.period),
                "q0": self.q0.tolist(), "a": self.a.tolist(), "b": self.b.tolist()}

    @classmethod
    def from_dict(cls, d: dict) -> "FourierTrajectory":
        """The inverse of :meth:`to_dict`."""
        return cls(np.asarray(d["q0"], float), np.asarray(d["a"], float), np.asarray(d["b"], float),
                   float(d["omega"]))


def _coefficients(x: np.ndarray, moving: np.ndarray, K: int):
    """Free variables -> (q0 of the moving joints, a, b) with the rest-start constraints."""
    m = int(moving.sum())
    x = x.reshape(m, 2 * (K - 1) + 1)
    q0 = x[:, 0]
    a = np.zeros((m, K))
    b = np.zeros((m, K))
    a[:, :-1] = x[:, 1:K]
    b[:, :-1] = x[:, K:]
    a[:, -1] = -a[:, :-1].sum(axis=1)
    b[:, -1] = -(np.arange(1, K) * b[:, :-1]).sum(axis=1) / K
    return q0, a, b


def _trajectory(x, moving, fixed, K, omega) -> FourierTrajectory:
    n = len(moving)
    q0m, am, bm = _coefficients(x, moving, K)
    q0 = np.array(fixed, float).copy()
    a = np.zeros((n, K))
    b = np.zeros((n, K))
    q0[moving], a[moving], b[moving] = q0m, am, bm
    return FourierTrajectory(q0, a, b, omega)


def filtered_regressor(model, base, traj: FourierTrajectory, duration: float, dt: float, l: float, d: float) -> np.ndarray:
    """The filtered base regressor ((Y)_l)_d along ``traj`` sampled at ``dt``: (m * 6, r)."""
    t = np.arange(0.0, duration, dt)
    q, qd, _ = traj(t)
    reg = WrenchRegressor(model, base.space)
    kin = reg.kinematics(q)
    H = reg.momentum_regressor(q, qd, base.independent, kin)
    G = reg.gravity_regressor(q, base.independent, kin) if base.structure == "full" else None
    return DoubleFilter(l, d, dt, "point").regressor(G, H).reshape(-1, base.size)


def _cond(Y: np.ndarray) -> float:
    Y = Y / np.maximum(np.linalg.norm(Y, axis=0), 1e-300)
    s = np.linalg.svd(Y, compute_uv=False)
    return float(s[0] / s[-1]) if s[-1] > 0 else 1e16


def filtered_condition(model, base, traj: FourierTrajectory, duration: float, dt: float, l: float, d: float) -> float:
    """Condition number (unit-norm columns) of the filtered base regressor along ``traj``."""
    return _cond(filtered_regressor(model, base, traj, duration, dt, l, d))


def limits_violation(model, traj: FourierTrajectory, duration: float, dt: float, lower, upper,
                     vmax, tmax) -> tuple[float, dict]:
    """Largest relative excess over the position, velocity and torque limits (0 = all within)."""
    t = np.arange(0.0, duration, dt)
    q, qd, qdd = traj(t)
    span = np.maximum(upper - lower, 1e-9)
    pos = np.maximum(np.maximum(q - upper, lower - q) / span, 0).max()
    vel = np.maximum(np.abs(qd) / vmax - 1, 0).max()
    J = np.array([j.rotor_inertia for j in model.joints])
    tau = np.array([model.inverse_dynamics(a, b, c) for a, b, c in zip(q, qd, qdd)]) + J * qdd
    trq = np.maximum(np.abs(tau) / tmax - 1, 0).max()
    peak = {"position_margin": float(np.min(np.minimum(upper - q, q - lower))),
            "velocity_ratio": float((np.abs(qd) / vmax).max()),
            "torque_ratio": float((np.abs(tau) / tmax).max())}
    return float(max(pos, vel, trq)), peak


def optimise_excitation(model, moving, fixed, lower=None, upper=None, period: float = 10.0,
                        harmonics: int = 5, periods: int = 1, l: float = 1.0, d: float = 50.0,
                        velocity_margin: float = 0.8, torque_margin: float = 0.7, offsets: bool = False,
                        structure: str = "dynamic", seed: int = 0, starts: int = 2, maxiter: int = 15,
                        dt: float = 0.04, max_evals: int = 400, budget: float = 120.0,
                        signal_weight: float = 1.0) -> tuple[FourierTrajectory, dict]:
    """A Fourier excitation minimising the filtered regressor's condition number within limits.

    Cost: log cond(Y_f) (unit-norm columns) - ``signal_weight`` * log RMS(Y_f phi_prior): the
    condition number is blind to amplitude, the second term asks for a strong filtered wrench
    (the URDF prior's prediction) so that sensor noise matters less.

    ``lower``/``upper``: position bounds (default: the URDF limits, capped at +-pi); velocity and
    torque limits are the URDF's times the margins (torque including the reflected rotor inertia).
    The search (L-BFGS-B from ``starts`` random starts, at most ``maxiter`` iterations each) stops
    after ``max_evals`` cost evaluations (deterministic for a seed) or ``budget`` seconds with the
    best point seen. Returns (trajectory, info with condition
    numbers and limit ratios).
    """
    import time

    from scipy.optimize import minimize

    moving = np.asarray(moving, bool)
    fixed = np.asarray(fixed, float)
    lo = np.array([max(j.lower, -np.pi) for j in model.joints]) if lower is None else np.asarray(lower, float)
    hi = np.array([min(j.upper, np.pi) for j in model.joints]) if upper is None else np.asarray(upper, float)
    vmax = np.array([j.velocity for j in model.joints]) * velocity_margin
    tmax = np.array([j.effort for j in model.joints]) * torque_margin
    space = ParameterSpace.from_model(model, "inertial", offsets and structure == "full")
    base = find_base_parameters(model, space, structure, moving, fixed)
    omega = 2 * np.pi / period
    duration = period * periods
    K = harmonics
    rng = np.random.default_rng(seed)
    inset = 0.01 * (hi - lo)  # keep 1 % of each range clear (the penalty allows tiny excursions)
    lo, hi = lo + inset, hi - inset
    lom, him = lo[moving], hi[moving]

    seen = {"f": np.inf, "x": None, "evals": 0}
    t_start = time.monotonic()

    class _Budget(Exception):
        pass

    prior = base.map(space.true_vector(model))

    def cost(x):
        traj = _trajectory(x, moving, fixed, K, omega)
        Y = filtered_regressor(model, base, traj, duration, dt, l, d)
        cond = _cond(Y)
        # signal strength: RMS of the filtered wrench the URDF prior predicts (noise immunity)
        signal = float(np.sqrt(np.mean((Y @ prior) ** 2))) + 1e-12
        excess, _ = limits_violation(model, traj, period, dt, lo, hi, vmax, tmax)
        f = np.log(cond) - signal_weight * np.log(signal) + 50.0 * excess + 500.0 * excess**2
        seen["evals"] += 1
        if f < seen["f"]:
            seen["f"], seen["x"] = f, np.array(x)
        if seen["evals"] >= max_evals or time.monotonic() - t_start > budget:
            raise _Budget
        return f

    for s in range(starts):
        amp = 0.3 * vmax[moving] / np.sqrt(K)
        x0 = []
        for j in range(int(moving.sum())):
            x0 += [0.5 * (lom[j] + him[j])] + list(rng.normal(0, amp[j], K - 1)) + list(rng.normal(0, amp[j], K - 1))
        x0 = np.array(x0)
        # shrink the start's harmonics until it is within the limits
        shrink = np.tile(np.r_[1.0, np.full(2 * K - 2, 0.7)], int(moving.sum()))
        for _ in range(20):
            traj0 = _trajectory(x0, moving, fixed, K, omega)
            if limits_violation(model, traj0, period, dt, lo, hi, vmax, tmax)[0] == 0:
                break
            x0 = x0 * shrink
        try:
            minimize(cost, x0, method="L-BFGS-B", options={"maxiter": maxiter})
        except _Budget:
            break
    best = type("Best", (), {"x": seen["x"], "nit": seen["evals"]})
    traj = _trajectory(best.x, moving, fixed, K, omega)
    Y = filtered_regressor(model, base, traj, duration, dt, l, d)
    cond = _cond(Y)
    excess, peak = limits_violation(model, traj, period, dt / 2, lo, hi, vmax / velocity_margin, tmax / torque_margin)
    return traj, {"condition_number_scaled": cond,
                  "prior_filtered_wrench_rms": float(np.sqrt(np.mean((Y @ prior) ** 2))), "limit_excess": excess, **peak,
                  "base_parameters": base.size, "period": period, "harmonics": K, "evaluations": int(best.nit),
                  "seconds": time.monotonic() - t_start}


def random_excitation(model, moving, fixed, amplitude: float = 0.5, period: float = 10.0,
                      harmonics: int = 5, seed: int = 1) -> FourierTrajectory:
    """A random (not optimised) Fourier trajectory around ``fixed`` (for validation runs)."""
    moving = np.asarray(moving, bool)
    rng = np.random.default_rng(seed)
    K = harmonics
    x = []
    for j in np.flatnonzero(moving):
        x += [fixed[j]] + list(rng.normal(0, amplitude / K, K - 1)) + list(rng.normal(0, amplitude / K, K - 1))
    return _trajectory(np.array(x), moving, fixed, K, 2 * np.pi / period)
