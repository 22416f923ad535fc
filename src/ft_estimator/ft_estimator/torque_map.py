"""The static torque map A(q) of thesis eqs 2.10-2.11, for any serial chain, from its URDF.

Eq 2.10: the torque of joint i is the base wrench moved to the joint's origin O_i and projected on
its axis z_i, with the sign fixed by eq 2.7 (the sensor exerts -W_base on the arm):

    tau_i = -z_i . M_base^{O_i},   M^{O_i} = M^{S} + (S - O_i) x F = M^{S} - O_i x F

for a wrench W = (F, M^S) about the sensor centre S (origin of the sensor frame). With the scalar
triple product z.(O x F) = F.(z x O), row i of A (eq 2.11, tau = A(q) W) is

    A_i = [ (z_i x O_i)^T , -z_i^T ].

O_i and z_i come from :meth:`arm_description.model.ArmModel.joint_frames` (Pinocchio), so nothing
is written per robot. For the PUMA 550 the rows reduce to the closed form of eq 2.16 (corrected, see
tests/ft_estimator/test_torque_map.py). Units: W in (N, N·m), tau in N·m.

The torque a joint transmits is this projection applied to the wrench that actually crosses the joint,
i.e. the base wrench minus the loads of the proximal bodies (eq 2.7; see :mod:`ft_estimator.modes`):
``project(A, W, P)`` computes tau_i = A_i . (W - P_i) row by row.
"""
from __future__ import annotations

import numpy as np

from arm_description.model import ArmModel


def torque_map_from_frames(origins: np.ndarray, axes: np.ndarray) -> np.ndarray:
    """A (n, 6) from joint origins O_i (n, 3) and unit axes z_i (n, 3), both in the sensor frame
    (or (N, n, 6) from (N, n, 3) each: N configurations at once)."""
    origins = np.asarray(origins, dtype=float)
    axes = np.asarray(axes, dtype=float)
    return np.concatenate([np.cross(axes, origins), -axes], axis=-1)


def torque_map(model: ArmModel, q: np.ndarray) -> np.ndarray:
    """A(q) (n, 6) of eq 2.11 acting on a wrench (F, M) about the sensor centre, sensor axes."""
    origins, axes = model.joint_frames(q)
    return torque_map_from_frames(origins, axes)


def project(A: np.ndarray, wrench: np.ndarray, proximal: np.ndarray | None = None) -> np.ndarray:
    """Joint torques tau_i = A_i . (W - P_i) (eq 2.10 applied to the wrench crossing joint i).

    ``wrench`` (6,) is the base wrench W_base; ``proximal`` (n, 6), row i, is the summed load of the
    bodies proximal to joint i (None: nothing subtracted, the fine-motion form of eq 2.10).
    """
    wrench = np.asarray(wrench, dtype=float)
    if proximal is None:
        return A @ wrench
    return np.einsum("ij,ij->i", A, wrench[None, :] - proximal)
