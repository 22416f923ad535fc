"""Implicit force control setpoints (eqs 3.9-3.12) against hand-computed values."""
import math

import numpy as np
import pytest

from arm_description import urdf_path
from arm_description.model import ArmModel
from force_control.implicit import (ImplicitForceConfig, ImplicitForceSetpoint, arm_stiffness,
                                              force_for_position, position_for_force, total_stiffness)

Q_FORCE = np.array([0.0, 0.0, math.pi / 2, 0.0, 0.0])


def test_series_stiffness_and_inverse():
    assert total_stiffness(100e3, 50e3) == pytest.approx(1 / (1 / 100e3 + 1 / 50e3))
    k = total_stiffness(100e3, 50e3)
    assert position_for_force(10.0, k) == pytest.approx(10.0 / k)  # eq 3.10
    assert force_for_position(position_for_force(10.0, k), k) == pytest.approx(10.0)  # eq 3.12
    with pytest.raises(ValueError):
        total_stiffness(0.0, 50e3)


def test_arm_stiffness_one_joint_is_k_over_lever_squared():
    J = np.array([[0.3, 0.0], [0.4, 0.0], [0.0, 0.2]])
    d = (0.6, 0.8, 0.0)  # lever 0.5 m on joint 0, joint 1 orthogonal
    assert arm_stiffness(J, [2000.0, 10.0], d) == pytest.approx(2000.0 / 0.25)
    # compliances add: along z only joint 1 (lever 0.2)
    assert arm_stiffness(J, [2000.0, 10.0], (0, 0, 1)) == pytest.approx(10.0 / 0.04)
    assert arm_stiffness(J, [np.inf, np.inf], d) == np.inf
    with pytest.raises(ValueError):
        arm_stiffness(J, [0.0, 1.0], d)


def test_setpoint_puts_the_tool_x_des_beyond_the_surface():
    model = ArmModel.from_urdf(urdf_path("puma550"))
    J = model.frame_jacobian(Q_FORCE, "tool0")[:3]
    d = J[:, 0] / np.linalg.norm(J[:, 0])
    r = float(d @ J[:, 0])
    kp = 2500.0
    stiff = (kp, np.inf, np.inf, np.inf, np.inf)
    sp = ImplicitForceSetpoint(model, ImplicitForceConfig(50e3, stiff, tuple(d), (0,)), Q_FORCE)
    assert sp.k_arm == pytest.approx(kp / r**2)
    k_tot = 1 / (r**2 / kp + 1 / 50e3)
    assert sp.k_tot == pytest.approx(k_tot)
    qd = sp.target(10.0)
    np.testing.assert_allclose(qd[1:], Q_FORCE[1:])
    moved = model.frame_placement(qd, "tool0").translation - model.frame_placement(Q_FORCE, "tool0").translation
    assert d @ moved == pytest.approx(10.0 / k_tot, rel=1e-6)  # x_des along d (linearised, 2nd order)
    # ideal position loop at equilibrium: Kp (qd - q) = r F and F = K_env r (q - q0): F = F_des exactly
    dq_des = qd[0] - Q_FORCE[0]
    q_eq = kp * dq_des / (kp + 50e3 * r**2)
    assert 50e3 * r * q_eq == pytest.approx(10.0, rel=1e-9)
    np.testing.assert_allclose(sp.target_rate(2.0), sp.joint_per_metre * 2.0 / k_tot)
    # starting 0.1 mm inside the surface, the target is 0.1 mm less far
    sp2 = ImplicitForceSetpoint(model, ImplicitForceConfig(50e3, stiff, tuple(d), (0,)), Q_FORCE, depth0=1e-4)
    assert (sp.target(10.0) - sp2.target(10.0))[0] == pytest.approx(1e-4 / r, rel=1e-9)
