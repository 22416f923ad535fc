"""Base-wrench regressors built from the URDF, for any serial arm, vectorised over samples.

The base sensor carries the whole arm. About the sensor centre O, in sensor axes, the wrench the
arm exerts on the sensor is (Newton-Euler for the carried system, O fixed)::

    w = sum_i (m_i g, (m_i c_i) x g)  -  d/dt h(q, qdot),     h = sum_i (P_i, L_i^O)

h is the spatial momentum of all bodies (linear momentum, angular momentum about O). Both the
gravity wrench and h are linear in each body's standard parameters (thesis eq 4.11, in the body
frame), so ``w = G(q) phi - d/dt (H(q, qdot) phi)``; at rest ``w = G(q) phi`` (eq 4.7). The
regressors here return G and H per sample, shape (N, 6, P) in the layout of a
:class:`~identification.parameters.ParameterSpace` (offset columns, if any, are the identity in G
and zero in H). Kinematics come from ``ArmModel.body_placements_batch`` (the one model).
"""
from __future__ import annotations

import numpy as np
import pinocchio as pin

from identification.parameters import ParameterSpace


class WrenchRegressor:
    """G(q) and H(q, qdot) of one arm for one :class:`ParameterSpace`."""

    def __init__(self, model, space: ParameterSpace):
        self.model = model
        self.space = space
        # gravity in sensor axes (the sensor frame may be tilted with respect to the world)
        self.gravity = model.sensor_from_world().rotation @ model.gravity

    @property
    def size(self) -> int:
        """Number of standard parameters (columns of the regressor)."""
        return self.space.size

    def kinematics(self, Q: np.ndarray):
        """Body rotations (n, 3, 3, N), origins and joint axes (n, 3, N) for Q, sample index last
        (reusable by both regressors)."""
        return self.model.body_placements_batch(np.atleast_2d(np.asarray(Q, float)), soa=True)

    def _plan(self, columns):
        """Requested columns grouped per body: {body: [(kind, out index)]}, offsets [(axis, idx)]."""
        cols = np.arange(self.space.size) if columns is None else np.asarray(columns, int)
        k = self.space.per_body
        per_body: dict[int, list[tuple[int, int]]] = {}
        offsets = []
        for out_idx, c in enumerate(cols):
            if c >= self.space.n_physical:
                offsets.append((int(c - self.space.n_physical), out_idx))
            else:
                per_body.setdefault(int(c // k), []).append((int(c % k), out_idx))
        return len(cols), per_body, offsets

    def gravity_regressor(self, Q: np.ndarray, columns=None, kin=None) -> np.ndarray:
        """G(q): (N, 6, P) with w_static = G phi (+ offsets when the space has them); only the
        ``columns`` of the space if given (then (N, 6, len(columns)))."""
        Q = np.atleast_2d(np.asarray(Q, float))
        N = Q.shape[0]
        m, plan, offsets = self._plan(columns)
        R, p, _ = self.kinematics(Q) if kin is None else kin
        g = self.gravity
        out = np.zeros((6, m, N))
        for b, items in plan.items():
            if b == 0:  # pedestal: at the sensor frame origin, sensor axes
                for kind, o in items:
                    if kind == 0:
                        out[:3, o, :] = g[:, None]
                    elif kind <= 3:
                        e = np.zeros(3)
                        e[kind - 1] = 1.0
                        out[3:, o, :] = np.cross(e, g)[:, None]
                continue
            Rb = R[b - 1]  # (3, 3, N)
            pb = p[b - 1]  # (3, N)
            for kind, o in items:
                if kind == 0:
                    out[:3, o, :] = g[:, None]
                    out[3:, o, :] = _cross3(pb, g[:, None])
                elif kind <= 3:
                    out[3:, o, :] = _cross3(Rb[:, kind - 1], g[:, None])
        for axis, o in offsets:
            out[axis, o, :] = 1.0
        return np.ascontiguousarray(out.transpose(2, 0, 1))

    def momentum_regressor(self, Q: np.ndarray, QD: np.ndarray, columns=None, kin=None) -> np.ndarray:
        """H(q, qdot): (N, 6, P), the spatial momentum (P, L about O) = H phi, sensor axes; only
        the ``columns`` of the space if given."""
        if self.space.kind == "mass":
            raise ValueError("the momentum needs the inertial parameter space (kind='inertial')")
        Q = np.atleast_2d(np.asarray(Q, float))
        QD = np.atleast_2d(np.asarray(QD, float))
        N, n = Q.shape
        m, plan, _ = self._plan(columns)
        R, p, z = self.kinematics(Q) if kin is None else kin
        out = np.zeros((6, m, N))
        last = max(plan) if plan else 0
        zT, pT = z, p  # (n, 3, N)
        qd = QD.T  # (n, N)
        w = np.zeros((3, N))
        for b in range(1, last + 1):
            i = b - 1
            w = w + zT[i] * qd[i]
            items = plan.get(b)
            if not items:
                continue
            pb = pT[i]
            Rb = R[i]  # (3, 3, N): Rb[:, k] is column k
            # velocity of the body origin: sum_j z_j x (p_i - p_j) qdot_j
            v = np.zeros((3, N))
            for j in range(i):
                v += _cross3(zT[j], pb - pT[j]) * qd[j]
            wl = None
            for kind, o in items:
                if kind == 0:
                    out[:3, o] = v
                    out[3:, o] = _cross3(pb, v)
                elif kind <= 3:
                    col = Rb[:, kind - 1]
                    lin = _cross3(w, col)
                    out[:3, o] = lin
                    out[3:, o] = _cross3(col, v) + _cross3(pb, lin)
                else:
                    if wl is None:
                        wl = np.einsum("jin,jn->in", Rb, w)  # body-frame angular velocity R^T w
                        R0, R1, R2 = Rb[:, 0], Rb[:, 1], Rb[:, 2]
                        wx, wy, wz = wl[0], wl[1], wl[2]
                    out[3:, o] = {4: lambda: wx * R0, 5: lambda: wy * R0 + wx * R1, 6: lambda: wy * R1,
                                  7: lambda: wz * R0 + wx * R2, 8: lambda: wz * R1 + wy * R2,
                                  9: lambda: wz * R2}[kind]()
        return np.ascontiguousarray(out.transpose(2, 0, 1))


def _cross3(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Cross product of (3, N) arrays (components first)."""
    return np.stack([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]])


def pinocchio_wrench_regressor(model, q, v, a) -> np.ndarray:
    """Oracle: the full base-wrench regressor Y(q, qdot, qddot) (6, 10 (n+1)) from Pinocchio's
    joint-torque regressor of the free-flyer model rooted at the sensor (w = Y phi, arm on sensor)."""
    fl = model.floating
    data = fl.createData()
    qf = np.concatenate([[0, 0, 0, 0, 0, 0, 1.0], np.asarray(q, float)])
    vf = np.concatenate([np.zeros(6), np.asarray(v, float)])
    af = np.concatenate([np.zeros(6), np.asarray(a, float)])
    Y = pin.computeJointTorqueRegressor(fl, data, qf, vf, af)
    return -np.asarray(Y[:6]).copy()


def joint_torque_regressor(model, q, v, a) -> np.ndarray:
    """Conventional joint-torque regressor (n, 10 n) of the fixed-base model: tau = Y phi_links."""
    data = model.model.createData()
    return np.asarray(pin.computeJointTorqueRegressor(model.model, data, np.asarray(q, float),
                                                      np.asarray(v, float), np.asarray(a, float))).copy()
