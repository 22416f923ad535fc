"""The chain of an :class:`~arm_description.model.ArmModel` evaluated at N configurations at once.

Vectorised forward kinematics and per-body Newton-Euler loads in plain numpy, the sample index as an
array axis instead of a Python loop over Pinocchio calls (offline estimation, identification). Same
numbers as the per-sample model (Pinocchio) to rounding, not bit for bit: sums are taken in another
order. Everything is in the sensor frame, the sample index last: a vector is (3, N), a matrix is given
by its three columns (3, N) each. Units: rad, rad/s, rad/s², m, kg, N and N·m about the sensor centre.

Kinematics. Every body frame is re-expressed with its joint axis as local z (a constant rotation T_j
with T_j e_z = u_j, u_j the URDF axis), so joint j is R'_j = R'_{j-1} C_j Rz(q_j) with a constant C_j
(a signed permutation, costing nothing, for URDFs with axis-aligned joints), its axis z_j is the third
column of R'_j and its origin O_j = O_{j-1} + R'_{j-1} t_j. The body rotation of the URDF frame is
R_j = R'_j T_j^T (:meth:`ChainFrames.rotation`).

Loads (thesis eqs 2.6 and 2.8): per moving body j, its weight minus its rate of change of momentum,

    F_j = m_j (g - a_Gj),   M_j = c_j x F_j - (I_j alpha_j + omega_j x I_j omega_j)   (about S),

c_j = O_j + R'_j l_j its centre of mass, I_j its inertia about c_j. Velocities and accelerations follow
the forward recursion of Newton-Euler with the base at rest:

    omega_j = omega_{j-1} + z_j qd_j,  alpha_j = alpha_{j-1} + z_j qdd_j + omega_{j-1} x z_j qd_j,
    a_Oj = a_O(j-1) + alpha_{j-1} x d + omega_{j-1} x (omega_{j-1} x d),  d = O_j - O_{j-1},
    a_Gj = a_Oj + alpha_j x r + omega_j x (omega_j x r),  r = c_j - O_j.

The sum of all loads and the pedestal's weight is the base wrench (eq 2.5, ``ArmModel.base_wrench``);
the torque joint i transmits for a wrench X_i crossing it is its projection on the joint axis,
tau_i = z_i . (O_i x F_i - M_i) (eq 2.10, :meth:`Chain.joint_torques`).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


# ------------------------------------------------------------------ sample-last vector algebra
def cross(a, b) -> np.ndarray:
    """a x b for (3, N) arrays or constant columns (3, 1), written row by row into one array (an
    np.array of a list of rows is ten times slower)."""
    out = np.empty(np.broadcast_shapes(np.shape(a), np.shape(b)))
    np.multiply(a[1], b[2], out=out[0])
    out[0] -= a[2] * b[1]
    np.multiply(a[2], b[0], out=out[1])
    out[1] -= a[0] * b[2]
    np.multiply(a[0], b[1], out=out[2])
    out[2] -= a[1] * b[0]
    return out


def dot(a, b):
    """a . b per sample for (3, N) arrays: (N,)."""
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def combine(cols, w):
    """sum_m cols[m] w[m] for constant weights w (3,): a rotation given by its columns times a constant
    vector. Zero weights and multiplications by +-1 are skipped (exact, and most of the cost saved for
    axis-aligned URDFs)."""
    out = None
    for m in range(3):
        if w[m] == 0.0:
            continue
        term = cols[m] if w[m] == 1.0 else (-cols[m] if w[m] == -1.0 else cols[m] * w[m])
        out = term if out is None else out + term
    return np.zeros_like(cols[0]) if out is None else out


def _matvec(M: np.ndarray, v):
    """M (3, 3) constant times v (3, N) (explicit sums: a BLAS call per product is slower for 3 rows)."""
    return np.stack([M[r, 0] * v[0] + M[r, 1] * v[1] + M[r, 2] * v[2] for r in range(3)])


def _clean(M: np.ndarray) -> np.ndarray:
    """Round entries within 1e-14 of 0 or +-1 (rpy of multiples of pi/2) so that sparsity is seen."""
    M = np.array(M, dtype=float)
    M[np.abs(M) < 1e-14] = 0.0
    M[np.abs(np.abs(M) - 1.0) < 1e-14] = np.sign(M[np.abs(np.abs(M) - 1.0) < 1e-14])
    return M


def _axis_frame(u: np.ndarray) -> np.ndarray:
    """A rotation T with T e_z = u (an exact signed permutation for a coordinate axis)."""
    u = np.asarray(u, dtype=float)
    k = int(np.argmax(np.abs(u)))
    if abs(abs(u[k]) - 1.0) < 1e-14:
        e = np.eye(3)
        z = np.sign(u[k]) * e[k]
        x = e[(k + 1) % 3]
        return np.column_stack([x, np.cross(z, x), z])
    h = np.eye(3)[int(np.argmin(np.abs(u)))]
    x = np.cross(h, u)
    x /= np.linalg.norm(x)
    return np.column_stack([x, np.cross(u, x), u])


# ------------------------------------------------------------------ the chain's constants
@dataclass(frozen=True)
class Body:
    """One moving body of the chain in its axis-as-z frame (see the module docstring)."""

    C: np.ndarray  # (3, 3) constant between R'_{j-1} and Rz(q_j) (first body: includes the sensor placement)
    t: np.ndarray  # (3,) joint origin offset in R'_{j-1} axes (first body: the origin itself, sensor frame)
    T: np.ndarray  # (3, 3) the URDF body frame's axes to the axis-as-z frame: R_j = R'_j T^T
    lever: np.ndarray  # (3,) m, centre of mass in R'_j axes
    inertia: np.ndarray  # (3, 3) kg·m², about the centre of mass, R'_j axes
    mass: float  # kg


@dataclass(frozen=True)
class ChainFrames:
    """Forward kinematics of N configurations, per joint j (lists of length n), sample index last."""

    origins: list  # O_j (3, N), m
    axes: list  # z_j (3, N), unit
    cols: list  # the three columns (3, N) each of R'_j (the body frame with the joint axis as z)
    coms: list  # c_j (3, N), m (empty when not asked for)

    def rotation(self, j: int, T: np.ndarray) -> np.ndarray:
        """R_j = R'_j T^T (3, 3, N), the rotation of body j's URDF frame (``T`` = ``Chain.bodies[j].T``)."""
        return np.stack([combine(self.cols[j], T[m]) for m in range(3)], axis=1)


@dataclass(frozen=True)
class Chain:
    """The constants of an ArmModel's chain for vectorised evaluation, read at :meth:`of` time (so
    identified parameters and payloads applied before are included)."""

    bodies: tuple[Body, ...]
    pedestal: np.ndarray  # (6,) the pedestal's weight about S (the floating model's gravity)
    g_sensor: np.ndarray  # (3,) m/s², gravity of the floating model (base_wrench), sensor axes
    g_fixed: np.ndarray  # (3,) m/s², gravity of the fixed model (RNEA, g(q)) in sensor axes
    armature: np.ndarray  # (n,) kg·m², Pinocchio's rnea adds armature * qdd

    @classmethod
    def of(cls, model) -> "Chain":
        """Read from ``model`` (an :class:`~arm_description.model.ArmModel`) through its public API."""
        fixed, floating = model.model, model.floating
        s_inv = model.sensor_from_world()
        bodies, T_prev = [], None
        for k, u in enumerate(model.joint_axes):
            X, inert = fixed.jointPlacements[k + 1], fixed.inertias[k + 1]
            T = _axis_frame(u)
            if T_prev is None:  # R'_0 = (s_inv.R X.R T_0) Rz(q_0), O_0 = s_inv.t + s_inv.R X.t
                C = s_inv.rotation @ X.rotation @ T
                t = s_inv.translation + s_inv.rotation @ X.translation
            else:
                C = T_prev.T @ X.rotation @ T
                t = T_prev.T @ X.translation
            bodies.append(Body(C=_clean(C), t=np.asarray(t, dtype=float), T=T, lever=T.T @ np.asarray(inert.lever),
                               inertia=T.T @ np.asarray(inert.inertia) @ T, mass=float(inert.mass)))
            T_prev = T
        pedestal = floating.inertias[1]  # the free-flyer body: the sensor link and what is fixed to it
        g_s = np.asarray(floating.gravity.linear, dtype=float).copy()
        F = pedestal.mass * g_s
        return cls(bodies=tuple(bodies), pedestal=np.concatenate([F, np.cross(np.asarray(pedestal.lever), F)]),
                   g_sensor=g_s, g_fixed=s_inv.rotation @ np.asarray(fixed.gravity.linear, dtype=float),
                   armature=np.asarray(fixed.armature, dtype=float).copy())

    @property
    def n(self) -> int:
        """Number of joints."""
        return len(self.bodies)

    def forward(self, Qt: np.ndarray, coms: bool = True) -> ChainFrames:
        """Joint origins, axes, body rotations (axis as z) and (``coms``) centres of mass of every body
        for the configurations Qt (n, N) rad, sample index last."""
        ones = np.ones(Qt.shape[1])
        f = ChainFrames([], [], [], [])
        cols = p = None
        for k, b in enumerate(self.bodies):
            c, s = np.cos(Qt[k]), np.sin(Qt[k])
            if cols is None:
                B = [b.C[:, m, None] * ones for m in range(3)]
                O = b.t[:, None] * ones
            else:
                B = [combine(cols, b.C[:, m]) for m in range(3)]
                O = p + combine(cols, b.t)
            cols = [B[0] * c + B[1] * s, B[1] * c - B[0] * s, B[2]]  # R'_j = B Rz(q_j)
            p = O
            f.origins.append(O)
            f.axes.append(B[2])
            f.cols.append(cols)
            if coms:
                f.coms.append(O + combine(cols, b.lever))
        return f

    def weights(self, f: ChainFrames, g: np.ndarray) -> list:
        """Per body (F (3, 1), M (3, N)): its weight m_j g about S (eq 2.6), for gravity ``g`` (3,)."""
        out = []
        for b, com in zip(self.bodies, f.coms):
            F = (b.mass * g)[:, None]
            out.append((F, cross(com, F)))
        return out

    def inertial(self, f: ChainFrames, Vt: np.ndarray, At: np.ndarray) -> list:
        """Per body (F, M) (3, N) each: minus its rate of change of momentum about S (eq 2.8), the base
        at rest, for joint velocities Vt and accelerations At (n, N)."""
        N = Vt.shape[1]
        omega, alpha, a_O = np.zeros((3, N)), np.zeros((3, N)), np.zeros((3, N))
        out = []
        for k, b in enumerate(self.bodies):
            O, z, cols, com = f.origins[k], f.axes[k], f.cols[k], f.coms[k]
            if k:
                d = O - f.origins[k - 1]
                a_O = a_O + cross(alpha, d) + cross(omega, cross(omega, d))
            zv = z * Vt[k]
            alpha = alpha + z * At[k] + cross(omega, zv)
            omega = omega + zv
            r = com - O
            a_G = a_O + cross(alpha, r) + cross(omega, cross(omega, r))
            F = -b.mass * a_G
            wb = np.stack([dot(cols[m], omega) for m in range(3)])  # R'^T omega, body axes
            ab = np.stack([dot(cols[m], alpha) for m in range(3)])
            h = _matvec(b.inertia, ab) + cross(wb, _matvec(b.inertia, wb))  # I alpha + omega x I omega
            dH = cols[0] * h[0] + cols[1] * h[1] + cols[2] * h[2]
            out.append((F, cross(com, F) - dH))
        return out

    @staticmethod
    def joint_torques(f: ChainFrames, X) -> np.ndarray:
        """tau (n, N), tau_i = z_i . (O_i x F_i - M_i) (eq 2.10): the torque of joint i for the wrench
        X_i = (F_i, M_i) (about S, sensor axes) crossing it; ``X`` one (F, M) for every joint or a list."""
        n = len(f.origins)
        tau = np.empty((n, f.origins[0].shape[1]))
        for i in range(n):
            F, M = X[i] if isinstance(X, list) else X
            tau[i] = dot(f.axes[i], cross(f.origins[i], F) - M)
        return tau
