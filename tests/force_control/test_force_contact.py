"""The end-effector Jacobian against finite differences, and the contact-force estimate (force_control.contact)
against exact wrenches and the simulator's ground truth."""
import math

import numpy as np
import pinocchio as pin
import pytest

from arm_description import urdf_path
from arm_description.model import ArmModel
from force_control.contact import (ContactEstimator, ContactEstimatorConfig, interaction_map,
                                       interaction_wrench)

Q_FORCE = np.array([0.0, 0.0, math.pi / 2, 0.0, 0.0])


@pytest.fixture(scope="module")
def puma():
    return ArmModel.from_urdf(urdf_path("puma550"))


@pytest.mark.parametrize("q", [Q_FORCE, np.array([0.3, -0.4, 0.9, 0.5, -0.7]), np.array([-1.0, 0.8, -1.2, -0.3, 1.1])])
def test_tool_jacobian_matches_finite_differences(puma, q):
    J = puma.frame_jacobian(q, "tool0")
    h = 1e-6
    P0 = puma.frame_placement(q, "tool0")
    for i in range(puma.nq):
        dq = np.zeros(puma.nq)
        dq[i] = h
        Pp, Pm = puma.frame_placement(q + dq, "tool0"), puma.frame_placement(q - dq, "tool0")
        lin = (Pp.translation - Pm.translation) / (2 * h)
        np.testing.assert_allclose(J[:3, i], lin, atol=1e-8)
        # angular velocity in sensor axes: log of the relative rotation
        ang = pin.log3(Pp.rotation @ Pm.rotation.T) / (2 * h)
        np.testing.assert_allclose(J[3:, i], ang, atol=1e-7)
    assert P0.translation.shape == (3,)


def test_force_pose_geometry(puma):
    """theta = (0, 0, 90 deg): forearm folded back, tool0 0.157 m from the joint-1 axis, the joint-1
    motion horizontal and no other joint moving the tool along it."""
    p = puma.frame_placement(Q_FORCE, "tool0").translation
    np.testing.assert_allclose(p, [0.0575, 0.1455, 0.861], atol=2e-3)
    J = puma.frame_jacobian(Q_FORCE, "tool0")[:3]
    d = J[:, 0] / np.linalg.norm(J[:, 0])
    assert abs(d[2]) < 1e-12
    assert np.linalg.norm(J[:, 0]) == pytest.approx(math.hypot(p[0], p[1]), rel=1e-9)
    np.testing.assert_allclose(d @ J[:, 1:], 0.0, atol=1e-12)


def test_interaction_wrench_is_force_and_moment_about_sensor():
    r = np.array([0.1, -0.2, 0.9])
    F = np.array([3.0, -1.0, 2.0])
    np.testing.assert_allclose(interaction_wrench(r, F), np.concatenate([F, np.cross(r, F)]))
    np.testing.assert_allclose(interaction_map(r) @ F, interaction_wrench(r, F))


@pytest.mark.parametrize("solve", ["force", "wrench", "normal"])
def test_model_mode_recovers_force_from_pinocchio_base_wrench(puma, solve):
    """ArmModel.base_wrench with an external force at tool0 is an independent RNEA path (fext)."""
    n = np.array([0.9, -0.3, 0.0])
    n /= np.linalg.norm(n)
    F = 12.5 * n
    est = ContactEstimator(puma, ContactEstimatorConfig(static="model", solve=solve, normal=tuple(n)))
    z = np.zeros(puma.nq)
    w = puma.base_wrench(Q_FORCE, z, z, external={"tool0": F})
    e = est.update(Q_FORCE, w)
    np.testing.assert_allclose(e.force, F, atol=1e-9)
    assert e.normal_force == pytest.approx(12.5, abs=1e-9)
    np.testing.assert_allclose(e.residual, 0.0, atol=1e-9)


def test_tare_modes_and_configuration_change(puma):
    n = np.array([0.93, -0.367, 0.0])
    n /= np.linalg.norm(n)
    z = np.zeros(puma.nq)
    offset = np.array([1.0, -2.0, 3.0, 0.1, -0.2, 0.05])  # sensor offset: absorbed by the tare
    w_tare = puma.base_wrench(Q_FORCE, z, z) + offset
    q1 = Q_FORCE + np.array([2e-3, 0, 0, 0, 0])  # joint 1 moved after the tare
    F = 8.0 * n
    w = puma.base_wrench(q1, z, z, external={"tool0": F}) + offset
    exact = ContactEstimator(puma, ContactEstimatorConfig(static="model_tare", normal=tuple(n)))
    exact.tare(Q_FORCE, w_tare)
    assert exact.update(q1, w).normal_force == pytest.approx(8.0, abs=1e-9)
    plain = ContactEstimator(puma, ContactEstimatorConfig(static="tare", normal=tuple(n)))
    plain.tare(Q_FORCE, w_tare)
    # the plain tare misses the gravity-moment change of the 2 mrad rotation: a small error
    assert abs(plain.update(q1, w).normal_force - 8.0) < 0.2
    with pytest.raises(RuntimeError):
        ContactEstimator(puma, ContactEstimatorConfig(static="tare")).update(q1, w)


def test_weighted_normal_fit_is_least_noisy(puma):
    """With sigma 0.5 N / 0.05 N·m the tall arm's tipping moments dominate the normal fit."""
    n = np.array([0.93, -0.367, 0.0])
    n /= np.linalg.norm(n)
    sigma = np.array([0.5, 0.5, 0.5, 0.05, 0.05, 0.05])
    rng = np.random.default_rng(3)
    z = np.zeros(puma.nq)
    w0 = puma.base_wrench(Q_FORCE, z, z, external={"tool0": 5.0 * n})
    out = {}
    for solve in ("force", "normal"):
        est = ContactEstimator(puma, ContactEstimatorConfig(static="model", solve=solve, normal=tuple(n),
                                                            sigma=tuple(sigma)))
        vals = [est.solve(puma.frame_placement(Q_FORCE, "tool0").translation,
                          w0 + rng.standard_normal(6) * sigma - puma.base_wrench(Q_FORCE, z, z)) @ n
                for _ in range(400)]
        out[solve] = np.std(vals)
    assert out["force"] == pytest.approx(0.5, rel=0.15)
    assert out["normal"] < 0.1


def test_estimate_matches_simulator_ground_truth():
    """In the simulator at rest pressing the surface: base-sensor estimate vs the true contact force."""
    from force_control.cycle import Context, ForceCycle
    from experiments.force_bench import Bench, ForceSetup, run
    from force_control.schedules import StepSchedule

    class Push:  # a constant joint-1 torque above stiction presses the tool into the surface
        def reset(self, model, q0):
            pass

        def __call__(self, c: Context):
            return np.array([8.0]), np.array([8.0])

    bench = Bench(ForceSetup())
    try:
        cycle = ForceCycle(bench.model, Push(), {}, bench.task, bench.effort, bench.period, bench.contact_config())
        r = run(bench, cycle, StepSchedule(0.0), 3.0)
    finally:
        bench.close()
    tail = r.t > 2.0
    assert r.f_true[tail].mean() > 5.0  # in contact, at rest
    np.testing.assert_allclose(r.f_meas[tail], r.f_true[tail], rtol=2e-3, atol=0.02)
    # the torque estimate is the contact torque at rest (eq 2.17 tare mode)
    np.testing.assert_allclose(r.tau_est[tail], bench.geometry.lever * r.f_true[tail], rtol=2e-3, atol=3e-3)
