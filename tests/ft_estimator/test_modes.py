"""The estimation modes against exact references: Pinocchio (independent RNEA), the PyBullet simulator
at rest and in motion, friction on; identified parameters and sensor calibration."""
import numpy as np
import pytest

from arm_description import urdf_path
from arm_description.model import ArmModel
from arm_sim.config import offline_config
from arm_sim.simulator import ArmSimulator
from arm_sim.world import ArmWorld
from ft_estimator import (EstimatorConfig, SampleTerms, TorqueEstimator, dynamic_torques, proximal_form_torques,
                          static_torques, tare_torques)
from ft_estimator.identified import parse_parameters

ROBOTS = ["puma550", "titan2", "testarm"]
CONFIG = "config/puma550.yaml"


def _model(robot):
    return ArmModel.from_urdf(urdf_path(robot))


def _random_q(model, rng, margin=0.05):
    lo = np.array([max(j.lower, -np.pi) for j in model.joints])
    hi = np.array([min(j.upper, np.pi) for j in model.joints])
    m = margin * (hi - lo)
    return rng.uniform(lo + m, hi - m)


def _rel(a, b):
    return np.abs(np.asarray(a) - b).max() / max(np.abs(b).max(), 1e-12)


@pytest.mark.parametrize("robot", ROBOTS)
def test_static_is_exact_at_rest_for_100_configurations(robot):
    """Noise-free sensor: the static estimate equals the actuator torque holding the arm, i.e. the
    gravity torque of the bodies distal to each joint (ArmModel.gravity_torque), to 1e-9 relative."""
    model = _model(robot)
    est = TorqueEstimator(model, EstimatorConfig(mode="static"))
    rng = np.random.default_rng(21)
    zero = np.zeros(model.nq)
    worst = 0.0
    for k in range(100):
        q = _random_q(model, rng)
        w = model.base_wrench(q, zero, zero)
        tau = est.update(0.1 * k, q, w).torque
        worst = max(worst, _rel(tau, model.gravity_torque(q)))
        # the estimator computes g(q) + A (W - W_g); eq 2.7 literally (wrench minus the proximal
        # weights, projected on each axis) is an independent path through the kinematics:
        worst = max(worst, _rel(proximal_form_torques(model, q, w), model.gravity_torque(q)))
    assert worst < 1e-9, worst


@pytest.mark.parametrize("robot", ROBOTS)
def test_static_is_exact_in_the_simulator_at_rest(robot):
    """The real simulator (PyBullet, its own inverse dynamics for the wrench), arm at rest: reset
    samples, then a few periods held by the stiction of eq 2.12 friction on every joint."""
    model = _model(robot)
    n = model.nq
    friction = {f"friction.{j}.model": "lorentzian" for j in model.joint_names}
    friction.update({f"friction.{j}.values": [5.05, 4.94, 1.30, 0.0058, 0.466, 0.068] for j in model.joint_names})
    cfg, model = offline_config(None, robot=robot, command_delay=0, **{"encoder_resolution": [0.0] * n},
                                **friction)
    sim = ArmSimulator(cfg)
    rng = np.random.default_rng(3)
    try:
        for _ in range(10):
            q = _random_q(model, rng, margin=0.1)
            s = sim.reset(q)
            est = TorqueEstimator(model, EstimatorConfig(mode="static"))
            tau = est.update(s.time, s.position, s.wrench).torque
            assert _rel(tau, model.gravity_torque(q)) < 1e-9
            assert _rel(tau, s.transmitted) < 1e-9
            for _ in range(3):  # holding command within stiction of the gravity torque: stays at rest
                s = sim.advance(model.gravity_torque(q) + 1.0)
                assert np.abs(s.true_velocity).max() < 1e-3  # stiction motors creep slightly under large loads
                tau = est.update(s.time, s.position, s.wrench).torque
                assert _rel(tau, s.transmitted) < 1e-5
                assert np.abs(tau - s.effort).max() > 0.5  # the actuator pushes 1 N·m more: friction holds it
    finally:
        sim.close()


@pytest.mark.parametrize("robot", ROBOTS)
def test_dynamic_equals_inverse_dynamics_for_random_states(robot):
    """Full Newton-Euler form with the true q, v, a: the transmitted torques exactly (Pinocchio RNEA),
    with an external force on the tool too (it enters through the base wrench)."""
    model = _model(robot)
    rng = np.random.default_rng(9)
    for _ in range(50):
        q = _random_q(model, rng)
        v, a = rng.normal(size=model.nq), rng.normal(size=model.nq) * 3
        F = rng.normal(size=3) * 30
        w = model.base_wrench(q, v, a, external={"tool0": F})
        expected = model.inverse_dynamics(q, v, a) - model.frame_jacobian(q, "tool0")[:3].T @ F
        assert _rel(dynamic_torques(SampleTerms(model, q), w, v, a), expected) < 1e-9
        # static at rest with the same force: the torques holding the arm against gravity and F
        w0 = model.base_wrench(q, 0 * v, 0 * a, external={"tool0": F})
        expected0 = model.gravity_torque(q) - model.frame_jacobian(q, "tool0")[:3].T @ F
        assert _rel(static_torques(SampleTerms(model, q), w0), expected0) < 1e-9


@pytest.mark.parametrize("robot", ROBOTS)
def test_dynamic_matches_the_simulators_transmitted_torque_with_friction(robot):
    """One PyBullet step from a moving state with friction and rotor inertia: dynamic(q, v, a, wrench)
    is the torque transmitted to the links (actuator - friction - rotor inertia * qdd), not the actuator's."""
    model = _model(robot)
    rotor = np.array([j.rotor_inertia for j in model.joints])
    world = ArmWorld(urdf_path(robot), model.joint_names, rotor)
    rng = np.random.default_rng(1)
    try:
        for _ in range(10):
            q = _random_q(model, rng, margin=0.1)
            v = rng.uniform(-1, 1, model.nq)
            world.reset(q, v)
            tau = model.gravity_torque(q) + rng.uniform(-20, 20, model.nq)
            r = world.step(tau, lambda vel: np.full(model.nq, 4.0))
            est = dynamic_torques(SampleTerms(model, q), r.base_wrench, v, r.a)
            assert _rel(est, r.transmitted) < 1e-8
            assert np.abs(est - tau).max() > 3.0  # friction (4 N·m) and rotor inertia are not in it
    finally:
        world.close()


def test_friction_is_invisible_joint_1_sliding_under_7_nm():
    """Thesis eq 2.12 friction on joints 1-3 (F(0) = 6.82 N·m): 7 N·m on joint 1 makes it slide and
    the estimate follows the transmitted torque 7 - F(v) - J qdd, far from the 7 N·m command."""
    cfg, model = offline_config(CONFIG)  # friction on, quantized encoders, noise off
    sim = ArmSimulator(cfg)
    q0 = cfg.initial_positions
    est = {m: TorqueEstimator(model, EstimatorConfig(mode=m)) for m in ("static", "tare", "dynamic")}
    M = model.mass_matrix(q0).diagonal() + cfg.rotor_inertia
    kp, kd = 100 * M, 20 * M
    try:
        s = sim.sample
        sliding = 0
        for _ in range(150):
            for e in est.values():
                e.update(s.time, s.position, s.wrench)
            if s.effort[0] == 7.0 and abs(s.true_velocity[0]) > 0.01:
                sliding += 1
                for e in est.values():
                    assert e.last.torque[0] == pytest.approx(s.transmitted[0], abs=1e-6)
                friction = cfg.friction[0].magnitude(s.true_velocity[0])
                expected = 7.0 - friction - cfg.rotor_inertia[0] * s.true_acceleration[0]
                assert est["static"].last.torque[0] == pytest.approx(expected, abs=0.2)
                assert abs(est["static"].last.torque[0] - 7.0) > 4.0
            cmd = model.gravity_torque(q0) + kp * (q0 - s.position) - kd * s.velocity
            cmd[0] = 7.0
            s = sim.advance(cmd)
        assert sliding > 100
        assert s.true_velocity[0] > 0.1  # it really slid
    finally:
        sim.close()


def test_proximal_only_distal_masses_and_payload_do_not_matter():
    """The estimate of joint i subtracts only bodies proximal to it: an unknown payload (or a wrong
    tool mass) changes nothing, a wrong proximal mass biases only the joints distal to it."""
    true = _model("puma550")
    true.add_point_mass("payload", 3.0)
    rng = np.random.default_rng(6)
    q = _random_q(true, rng)
    w = true.base_wrench(q, np.zeros(5), np.zeros(5))
    nominal = _model("puma550")
    assert _rel(static_torques(SampleTerms(nominal, q), w), true.gravity_torque(q)) < 1e-9
    wrong = _model("puma550")
    wrong.set_link_inertia("link_2", 25.0, [-0.1, 0.2, 0.0], [0.2, 0, 0, 0.5, 0, 0.5])
    err = static_torques(SampleTerms(wrong, q), w) - true.gravity_torque(q)
    assert np.abs(err[:2]).max() < 1e-9 and np.abs(err[2:]).max() > 0.1


def test_identified_parameter_file_fixes_a_wrong_urdf_and_calibrates_the_sensor():
    rng = np.random.default_rng(12)
    true = _model("testarm")
    links = {"base_ft_sensor": (7.0, [0.03, -0.02, 0.05], [0.06, 0.001, 0, 0.05, 0, 0.04]),
             "link_1": (7.5, [0.06, 0.02, 0.12], [0.07, 0, 0.002, 0.06, 0, 0.05]),
             "link_2": (9.0, [0.17, 0.02, 0.03], [0.05, 0.03, 0.04, 0.15, -0.01, 0.13])}
    for name, (mass, com, inertia) in links.items():
        true.set_link_inertia(name, mass, com, inertia)
    C_sensor = np.eye(6) + 0.02 * rng.normal(size=(6, 6))
    offset = rng.normal(size=6) * 3
    doc = {"sensor": {"offset": offset.tolist(), "calibration_matrix": np.linalg.inv(C_sensor).ravel().tolist()},
           "links": {k: {"mass": m, "com": c, "inertia": i} for k, (m, c, i) in links.items()},
           "identification": {"residual": 0.01}}  # unknown keys are ignored
    params = parse_parameters(doc, "test.yaml")
    good = TorqueEstimator(_model("testarm"), EstimatorConfig(mode="dynamic"), parameters=params)
    plain = TorqueEstimator(_model("testarm"), EstimatorConfig(mode="dynamic"))
    for k in range(20):
        q = _random_q(true, rng)
        w = true.base_wrench(q, np.zeros(4), np.zeros(4))
        reading = C_sensor @ w + offset
        good.differentiator.reset(), plain.differentiator.reset()
        assert _rel(good.update(k, q, reading).torque, true.gravity_torque(q)) < 1e-9
        assert _rel(plain.update(k, q, reading).torque, true.gravity_torque(q)) > 1e-3


def test_tare_is_exact_for_the_moving_joint_and_its_kinematic_form_removes_offsets():
    """Only joint 3 moves (statically, different q3): its proximal bodies and A row do not change, so
    A(q)(W - W_tare) + tau_tare is exact. With remove_gravity the thesis' kinematic-only form
    A(q)(W - W_tare) also cancels a constant sensor offset; the full form adds back the static
    estimate at the tare, which carries the offset like the static mode does."""
    model = _model("puma550")
    q0 = np.array([-2.0, 0.4, -1.2, 0.3, 0.2])
    offset = np.array([5.0, -3.0, 2.0, 1.0, -2.0, 4.0])
    z = np.zeros(5)
    for off in (np.zeros(6), offset):
        est = TorqueEstimator(model, EstimatorConfig(mode="tare"))
        est.update(0.0, q0, model.base_wrench(q0, z, z) + off)  # the tare: first sample
        bias = static_torques(SampleTerms(model, q0), model.base_wrench(q0, z, z) + off) - model.gravity_torque(q0)
        for dq in (0.001, 0.01, 0.1):
            q = q0 + np.array([0, 0, dq, 0, 0])
            tau = est.update(dq, q, model.base_wrench(q, z, z) + off).torque
            assert tau[2] == pytest.approx(model.gravity_torque(q)[2] + bias[2], abs=1e-9)
            assert tau[0] == pytest.approx(bias[0], abs=1e-9)
        est.configure(remove_gravity=True)
        q = q0 + np.array([0, 0, 0.05, 0, 0])
        w = model.base_wrench(q, z, z) + off
        tau = est.update(1.0, q, w).torque
        assert np.allclose(tau, tare_torques(SampleTerms(model, q), w, est.tare_state.wrench))
        assert tau[2] == pytest.approx(model.gravity_torque(q)[2] - model.gravity_torque(q0)[2], abs=1e-9)
        assert tau[0] == pytest.approx(0.0, abs=1e-9)


def test_remove_gravity_leaves_the_dynamic_part():
    model = _model("titan2")
    rng = np.random.default_rng(4)
    q = _random_q(model, rng)
    z = np.zeros(model.nq)
    est = TorqueEstimator(model, EstimatorConfig(mode="static", remove_gravity=True))
    assert np.abs(est.update(0, q, model.base_wrench(q, z, z)).torque).max() < 1e-9
    F = np.array([0.0, 20.0, -10.0])
    tau = est.update(0.01, q, model.base_wrench(q, z, z, external={"tool0": F})).torque
    assert np.allclose(tau, -model.frame_jacobian(q, "tool0")[:3].T @ F, atol=1e-9)


@pytest.mark.parametrize("robot", ROBOTS)
def test_residual_form_equals_the_literal_proximal_load_form(robot):
    """tau_model + A (W - W_model) (what the estimator computes) equals A_i . (W - P_i) with the
    proximal loads summed body by body (eq 2.7 literally), for any measured wrench."""
    model = _model(robot)
    rng = np.random.default_rng(17)
    for _ in range(30):
        q = _random_q(model, rng)
        v, a = rng.normal(size=model.nq), rng.normal(size=model.nq)
        w = rng.normal(size=6) * 50  # any reading, not only consistent ones
        terms = SampleTerms(model, q)
        assert _rel(dynamic_torques(terms, w, v, a), proximal_form_torques(model, q, w, v, a)) < 1e-9
        assert _rel(static_torques(terms, w), proximal_form_torques(model, q, w)) < 1e-9
