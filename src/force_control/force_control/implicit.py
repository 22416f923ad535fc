"""Implicit (position-based) force control: the desired position from a desired force (thesis
eqs 3.9-3.12), no ROS. The position is then tracked by an ordinary position law from
:mod:`joint_controllers.laws` (``pd``: eq 3.13 in joint space; ``torque``: PD with the base-sensor
torque loop, eqs 2.13-2.15, Fig 3.14).

Stiffness model (eq 3.9): the arm and the environment are springs in series along the force
direction d (unit, the direction the arm pushes the environment, = minus the surface normal),

    1/K_tot = 1/K_arm + 1/K_env.

The arm's stiffness comes from the diagonal joint stiffness K (for a position-controlled joint the
servo stiffness, i.e. its Kp) through the kinematics. Eq 3.11 writes the Cartesian stiffness as
"J^T K J" (Craig); dimensionally the Cartesian *compliance* is C = J K^-1 J^T (3 x 3, J the
linear 3 x n Jacobian of the contact point), so along d

    K_arm = 1 / (d^T J K^-1 J^T d),

which for one joint with lever r = d . J_i is K_i / r² (joints of infinite stiffness add no
compliance). The commanded position lies x_des = F_des / K_tot beyond the surface along d (eq 3.10;
the inverse is eq 3.12, F = K_tot x_des), and the joint target is that point mapped through the
least-squares inverse of J at the start configuration (restricted to the force joints). The map is
linearised: for the sub-millimetre displacements of these tasks the second-order error is below
1e-7 m.

At equilibrium with an ideal (frictionless) position loop q_d - q = J^T F / K and the surface
penetration is F / K_env, so the force is exactly F_des when K_env and K are right; any error in the
stiffness estimate scales the force (implicit force control is inaccurate, ch. 3.5.1) but not its
resolution.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


def arm_stiffness(jacobian, joint_stiffness, direction) -> float:
    """K_arm (N/m) along unit ``direction`` for the linear Jacobian (3 x n) and joint stiffnesses
    (n,) in N·m/rad (inf = rigid joint)."""
    J = np.asarray(jacobian, dtype=float)
    k = np.asarray(joint_stiffness, dtype=float)
    d = np.asarray(direction, dtype=float)
    d = d / np.linalg.norm(d)
    if np.any(k <= 0) or np.any(np.isnan(k)):
        raise ValueError(f"joint stiffnesses must be > 0, got {k.tolist()}")
    compliance = np.where(np.isinf(k), 0.0, 1.0 / np.where(np.isinf(k), 1.0, k))
    lever = d @ J  # (n,): how far the contact point moves along d per rad of each joint
    c = float(np.sum(lever**2 * compliance))
    return np.inf if c == 0.0 else 1.0 / c


def total_stiffness(k_arm: float, k_env: float) -> float:
    """Eq 3.9: 1/K_tot = 1/K_arm + 1/K_env (N/m)."""
    if k_arm <= 0 or k_env <= 0:
        raise ValueError(f"stiffnesses must be > 0, got K_arm {k_arm}, K_env {k_env}")
    return 1.0 / (1.0 / k_arm + 1.0 / k_env)


def position_for_force(f_des, k_tot: float):
    """Eq 3.10: x_des = F_des / K_tot, the distance beyond the surface (m)."""
    return np.asarray(f_des, dtype=float) / k_tot


def force_for_position(x_des, k_tot: float):
    """Eq 3.12: F = K_tot x_des (N)."""
    return np.asarray(x_des, dtype=float) * k_tot


@dataclass(frozen=True)
class ImplicitForceConfig:
    """What the implicit setpoint needs: the environment stiffness estimate K_env (N/m), the joint stiffnesses K
    (N·m/rad per joint, inf = rigid), the push direction d, the joints moved to apply the force and the contact
    frame."""

    k_env: float  # N/m, the environment stiffness estimate
    joint_stiffness: tuple[float, ...]  # N·m/rad per joint (n,), inf = rigid
    direction: tuple[float, float, float]  # unit vector the arm pushes along (= -surface normal)
    joints: tuple[int, ...] = (0,)  # joints moved to apply the force
    frame: str = "tool0"

    def __post_init__(self):
        if not (self.k_env > 0 and np.isfinite(self.k_env)):
            raise ValueError(f"k_env must be > 0 and finite, got {self.k_env}")
        if not self.joints:
            raise ValueError("implicit force control needs at least one joint")
        d = np.asarray(self.direction, dtype=float)
        if d.shape != (3,) or np.linalg.norm(d) == 0:
            raise ValueError(f"direction must be a nonzero 3-vector, got {self.direction}")


class ImplicitForceSetpoint:
    """Joint targets for desired forces, linearised at the start configuration.

    ``start`` is the configuration at the start (in contact or touching); ``depth0`` the surface
    penetration there (m, from the measured surface location; 0 when touching). ``target(f)`` gives
    the joint positions (n,) that put the contact point x_des(f) + ... beyond the surface.
    """

    def __init__(self, model, config: ImplicitForceConfig, start, depth0: float = 0.0):
        self.config = config
        self.start = np.asarray(start, dtype=float).copy()
        self.depth0 = float(depth0)
        d = np.asarray(config.direction, dtype=float)
        self.direction = d / np.linalg.norm(d)
        J = model.frame_jacobian(self.start, config.frame)[:3]
        self.jacobian = J
        self.k_arm = arm_stiffness(J, config.joint_stiffness, self.direction)
        self.k_tot = total_stiffness(self.k_arm, config.k_env)
        idx = list(config.joints)
        Jt = J[:, idx]
        # least-squares joint motion per metre along d
        self.joint_per_metre = np.zeros(self.start.size)
        self.joint_per_metre[idx] = np.linalg.lstsq(Jt, self.direction, rcond=None)[0]

    def depth(self, f_des: float) -> float:
        """Commanded penetration beyond the surface (m), eq 3.10."""
        return float(position_for_force(f_des, self.k_tot))

    def target(self, f_des: float) -> np.ndarray:
        """Joint positions (rad, n) commanding force ``f_des`` (N)."""
        return self.start + (self.depth(f_des) - self.depth0) * self.joint_per_metre

    def target_rate(self, f_rate: float) -> np.ndarray:
        """Joint velocities (rad/s) for a desired force rate (N/s)."""
        return (f_rate / self.k_tot) * self.joint_per_metre
