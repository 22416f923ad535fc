"""Force laws (force_laws.py) against hand-computed outputs: eq 3.6, eqs 2.13 / 3.7 / 3.8 and the
explicit PI, saturation and anti-windup."""
import math

import numpy as np
import pytest

from force_control.laws import (ExplicitForceConfig, ExplicitForceControl, ExplicitForceGains, ForceTask,
                                          TorqueForceConfig, TorqueForceControl, TorqueForceGains, desired_torque,
                                          pole_alpha)

T = 0.008
# a 2-joint toy: the contact point moves along (0.6, 0.8, 0) per rad of joint 0 (lever 0.5 m when d is
# that direction) and along z for joint 1
J = np.array([[0.3, 0.0], [0.4, 0.0], [0.0, 0.2]])
D_DIR = (0.6, 0.8, 0.0)
TASK = ForceTask(D_DIR, (0,))


def torque_law(k_int, damping=0.0, pole=0.0, limit=100.0, pole_on="desired"):
    return TorqueForceControl(TASK, TorqueForceConfig(TorqueForceGains(k_int, damping, pole), (limit,), T,
                                                      pole_on=pole_on))


def test_desired_torque_is_jacobian_transpose_of_force():
    # J^T (f d): joint 0 gets f (0.3*0.6 + 0.4*0.8) = 0.5 f, joint 1 gets 0
    np.testing.assert_allclose(desired_torque(J, D_DIR, 10.0), [5.0, 0.0])
    np.testing.assert_allclose(desired_torque(J, (0, 0, 2.0), 3.0), [0.0, 0.6])  # direction normalised
    with pytest.raises(ValueError):
        desired_torque(J, (0, 0, 0), 1.0)


def test_integral_law_hand_computed():
    law = torque_law(k_int=50.0)
    qdot = np.zeros(2)
    ff = np.array([0.7, 0.0])
    # step 1: tau_des = 5, tau_est = 1 -> I = 50*T*(5-1) = 1.6; u = ff + tau_des + I
    out = law.update(qdot, J, 10.0, np.array([1.0, 0.0]), ff)
    assert out.tau_des[0] == pytest.approx(5.0)
    assert out.integral[0] == pytest.approx(1.6)
    assert out.command[0] == pytest.approx(0.7 + 5.0 + 1.6)
    # step 2: tau_est = 4 -> I = 1.6 + 50*T*1 = 2.0
    out = law.update(qdot, J, 10.0, np.array([4.0, 0.0]), ff)
    assert out.command[0] == pytest.approx(0.7 + 5.0 + 2.0)
    assert out.f_cmd == 10.0


def test_damping_law_subtracts_velocity_term():
    law = torque_law(k_int=0.0, damping=30.0)
    out = law.update(np.array([0.1, 5.0]), J, 2.0, np.zeros(2))
    assert out.command[0] == pytest.approx(0.5 * 2.0 - 30.0 * 0.1)


def test_dominant_pole_exact_zoh_and_integrator_on_filtered_reference():
    a = 1.43
    alpha = 1 - math.exp(-a * T)
    assert pole_alpha(a, T) == pytest.approx(alpha)
    assert pole_alpha(0.0, T) == 0.0
    law = torque_law(k_int=20.0, pole=a)
    y1 = alpha * 5.0
    out = law.update(np.zeros(2), J, 10.0, np.zeros(2))
    assert out.command[0] == pytest.approx(y1 + 20 * T * y1)
    y2 = y1 + alpha * (5.0 - y1)
    out = law.update(np.zeros(2), J, 10.0, np.zeros(2))
    assert out.command[0] == pytest.approx(y2 + 20 * T * (y1 + y2))
    # eq 3.8 read literally: the integrator sees the raw tau_des
    lit = torque_law(k_int=20.0, pole=a, pole_on="feedforward")
    out = lit.update(np.zeros(2), J, 10.0, np.zeros(2))
    assert out.command[0] == pytest.approx(y1 + 20 * T * 5.0)


def test_first_order_pole_reaches_63_percent_after_one_time_constant():
    a = 1.43
    law = torque_law(k_int=0.0, pole=a)
    steps = int(round(1 / a / T))
    for _ in range(steps):
        out = law.update(np.zeros(2), J, 10.0, np.zeros(2))
    assert out.command[0] / 5.0 == pytest.approx(1 - math.exp(-a * steps * T), rel=1e-9)


def test_saturation_and_anti_windup():
    law = torque_law(k_int=100.0, limit=6.0)
    for _ in range(50):
        out = law.update(np.zeros(2), J, 10.0, np.zeros(2))  # tau_des 5, never reached
    assert out.command[0] == pytest.approx(6.0) and out.saturated[0]
    # the integral stopped at the saturation point (6 - 5 = 1), it did not wind up
    assert out.integral[0] == pytest.approx(1.0)
    out = law.update(np.zeros(2), J, 10.0, np.array([7.0, 0.0]))  # now above: unwinds at once
    assert out.command[0] == pytest.approx(5.0 + 1.0 + 100 * T * (5.0 - 7.0))


def test_explicit_blend_hand_computed():
    """c_k = c + beta (tau_c - tau_est - c); the loop integrates F_a(tau_des) - (tau_est + c)."""
    wb, a, k = 2.0, 1.43, 50.0
    beta, alpha = 1 - math.exp(-wb * T), 1 - math.exp(-a * T)
    law = ExplicitForceControl(TASK, ExplicitForceConfig(ExplicitForceGains(k, wb, a), (100.0,), T))
    est = np.array([1.0, 0.0])
    # step 1: measured contact 4 N -> tau_c = 2; c = beta (2 - 1); fb = 1 + c
    out = law.update(np.zeros(2), J, 10.0, 4.0, est)
    c1 = beta * (2.0 - 1.0)
    y1 = alpha * 5.0
    assert out.command[0] == pytest.approx(y1 + k * T * (y1 - (1.0 + c1)))
    assert law.correction[0] == pytest.approx(c1)
    out2 = law.update(np.zeros(2), J, 10.0, 4.0, est)
    c2 = c1 + beta * (1.0 - c1)
    y2 = y1 + alpha * (5.0 - y1)
    assert out2.command[0] == pytest.approx(y2 + k * T * ((y1 - 1.0 - c1) + (y2 - 1.0 - c2)))
    assert out2.f_meas == 4.0


def test_explicit_regulates_the_measured_force_despite_a_torque_estimate_error():
    """A frictionless joint against a spring, with a torque estimate 20 % low: the torque law settles
    20 % off, the explicit law on the measured contact force (discrete simulation, hand-made plant)."""
    lever, k_c, rotor, link = 0.5, 1000.0, 1.0, 1.0  # N·m/rad at the joint, kg·m² each side

    def simulate(law, explicit):
        q = v = acc = 0.0
        u_prev = 0.0
        for _ in range(6000):
            f = k_c * q / lever  # the contact force
            transmitted = link * acc + k_c * q  # what a base sensor measures (collocated)
            est = np.array([0.8 * transmitted, 0.0])
            if explicit:
                out = law.update(np.array([v, 0.0]), J, 10.0, f, est)
            else:
                out = law.update(np.array([v, 0.0]), J, 10.0, est)
            acc = (u_prev - k_c * q - 30.0 * v) / (rotor + link)  # viscous friction, one-period delay
            v += acc * T
            q += v * T
            u_prev = out.command[0]
        return f

    f_torque = simulate(torque_law(k_int=20.0, pole=1.43), False)
    explicit = ExplicitForceControl(TASK, ExplicitForceConfig(ExplicitForceGains(20.0, 1.43, 1.43), (100.0,), T))
    f_explicit = simulate(explicit, True)
    assert f_torque == pytest.approx(12.5, rel=1e-3)  # 10 / 0.8
    assert f_explicit == pytest.approx(10.0, rel=1e-3)


def test_config_validation():
    with pytest.raises(ValueError):
        ForceTask((0, 0, 0))
    with pytest.raises(ValueError):
        TorqueForceControl(TASK, TorqueForceConfig(TorqueForceGains(1.0), (1.0, 2.0)))
    with pytest.raises(ValueError):
        TorqueForceConfig(TorqueForceGains(1.0), (1.0,), pole_on="sideways")
    with pytest.raises(ValueError):
        ExplicitForceConfig(ExplicitForceGains(1.0, 0.0), (1.0,))


def test_force_cycle_per_period_api():
    """ForceCycle: contact estimate from the wrench, the law, the supervisor (what a node calls)."""
    from arm_description import urdf_path
    from arm_description.model import ArmModel
    from force_control.cycle import ForceCycle
    from force_control.safety import SafetyLimits

    model = ArmModel.from_urdf(urdf_path("puma550"))
    q = np.array([0.0, 0.0, math.pi / 2, 0.0, 0.0])
    Jt = model.frame_jacobian(q, "tool0")[:3]
    d = Jt[:, 0] / np.linalg.norm(Jt[:, 0])
    task = ForceTask(tuple(d), (0,))
    z = np.zeros(5)
    w0 = model.base_wrench(q, z, z)
    cycle = ForceCycle(model, "pole", {"k_int": 100.0, "pole": 1.43}, task, [97.6] * 5, T,
                       limits=SafetyLimits(force_limit=20.0))
    cycle.start(q, w0)
    lever = float(d @ Jt[:, 0])
    w = model.base_wrench(q, z, z, external={"tool0": -6.0 * d})  # the surface pushes back with 6 N
    tau_est = np.zeros(5)
    tau_est[0] = 6.0 * lever
    out = cycle.step(0.0, q, z, w, tau_est, 10.0)
    assert out.f_meas == pytest.approx(6.0, abs=1e-9)
    y = (1 - math.exp(-1.43 * T)) * 10.0 * lever
    assert out.command[0] == pytest.approx(y + 100.0 * T * (y - 6.0 * lever))
    assert not out.stopped
    w = model.base_wrench(q, z, z, external={"tool0": -25.0 * d})
    out = cycle.step(T, q, z, w, tau_est, 10.0)
    assert out.stopped and out.reason == "force_limit" and out.command[0] == 0.0
    with pytest.raises(ValueError):
        ForceCycle(model, "implicit_pd", {"kp": 1.0, "kd": 1.0}, task, [97.6] * 5, T)  # needs k_env
