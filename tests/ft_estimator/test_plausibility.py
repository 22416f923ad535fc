"""ft_estimator.plausibility: every check on wrenches built independently of it (the model's own
base wrench at known torques, Pinocchio's forward dynamics), each check shown to reject what it is
for and to pass the fault-free readings; the faults measured in issue 11 (Fz -1e7 N, Mz 1e6 N·m, a
+50 N·m Mz step on the PUMA) are rejected by the check named."""
import math

import numpy as np
import pinocchio as pin
import pytest

from arm_description import urdf_path
from arm_description.model import ArmModel
from ft_estimator.plausibility import AXES, Monitor, Plausibility, PlausibilityConfig, Verdict

ROBOTS = ("puma550", "titan2", "testarm")
DT = 0.008  # the PUMA's control period


@pytest.fixture(scope="module")
def models():
    return {r: ArmModel.from_urdf(urdf_path(r)) for r in ROBOTS}


def _static(model, q):
    z = np.zeros(model.nq)
    return model.base_wrench(q, z, z)


def _random_motion(model, rng, scale=1.0):
    """q, v and the accelerations Pinocchio's ABA gives for random torques within the effort limits,
    and the base wrench of that motion (ArmModel.base_wrench)."""
    effort = np.array([j.effort for j in model.joints])
    q = rng.uniform(-2, 2, model.nq)
    v = rng.uniform(-0.5, 0.5, model.nq)
    tau = scale * effort * rng.uniform(-1, 1, model.nq)
    a = pin.aba(model.model, model.model.createData(), q, v, tau)
    return q, v, tau, a, model.base_wrench(q, v, a)


@pytest.mark.parametrize("robot", ROBOTS)
def test_base_wrench_affine_is_the_base_wrench_of_the_torques(models, robot):
    model = models[robot]
    rng = np.random.default_rng(3)
    for _ in range(5):
        q, v, tau, _, w = _random_motion(model, rng)
        c, K = model.base_wrench_affine(q, v)
        assert np.allclose(c - K @ tau, w, atol=1e-9 * (1 + np.abs(w).max()))


@pytest.mark.parametrize("robot", ROBOTS)
def test_reach_bounds_every_frame_and_centre_of_mass(models, robot):
    model = models[robot]
    R = model.reach()
    rng = np.random.default_rng(4)
    far = 0.0
    for _ in range(50):
        q = rng.uniform(-math.pi, math.pi, model.nq)
        data = model.model.createData()
        pin.forwardKinematics(model.model, data, q)
        pin.updateFramePlacements(model.model, data)
        s_inv = data.oMf[model.model.getFrameId(model.sensor_frame)].inverse()
        points = [(s_inv * data.oMf[i]).translation for i in range(len(model.model.frames))]
        points += [(s_inv * data.oMi[j]).act(model.model.inertias[j].lever) for j in range(1, model.model.njoints)]
        far = max(far, max(np.linalg.norm(p) for p in points))
    assert far <= R + 1e-12
    assert far > 0.5 * R  # a bound, but not a vacuous one


@pytest.mark.parametrize("robot", ROBOTS)
def test_what_the_arm_can_produce_is_plausible(models, robot):
    """Base wrenches of motions driven by any torques within the effort limits pass every check (the
    torque check in its dynamic form, given the accelerations), static wrenches at rest too."""
    model = models[robot]
    check = Plausibility(model)
    rng = np.random.default_rng(5)
    for _ in range(20):
        q, v, tau, a, w = _random_motion(model, rng)
        result = check.check(0.0, q, w, v, a)
        assert result.ok, result.failed.message
        q0 = rng.uniform(-2, 2, model.nq)
        assert check.check(0.0, q0, _static(model, q0)).ok


def test_verdicts_name_check_axis_value_and_limit(models):
    model = models["puma550"]
    check = Plausibility(model)
    q = np.array([-3.1416, 0.0, -1.5708, 0.0, 0.0])
    w = _static(model, q)
    check.accept(0.0, w)
    result = check.check(DT, q, w)
    assert result.ok and [v.check for v in result.verdicts] == ["range", "rate", "model", "torque"]
    for v in result.verdicts:
        assert isinstance(v, Verdict) and v.ok and v.limit > 0 and abs(v.value) <= v.limit
    assert result.verdicts[0].axis == "force.z" and result.verdicts[0].value == pytest.approx(w[2])
    assert result.verdicts[3].axis in model.joint_names


@pytest.mark.parametrize("axis, value", [(2, -1e7), (5, 1e6)])
def test_range_rejects_the_issue_faults(models, axis, value):
    model = models["puma550"]
    check = Plausibility(model)
    q = np.zeros(model.nq)
    w = _static(model, q)
    w[axis] = value
    bad = check.check(0.0, q, w).failed
    assert bad.check == "range" and bad.axis == AXES[axis] and bad.value == value
    assert bad.limit < abs(value) and "beyond its limit" in bad.message


def test_range_default_is_a_multiple_of_the_static_load_and_explicit_limits_apply(models):
    model = models["titan2"]
    check = Plausibility(model)
    load = (model.total_mass() + model.link_masses().sum()) * 9.81
    assert check.range[:3] == pytest.approx([4 * load] * 3)
    assert check.range[3:] == pytest.approx([4 * load * model.reach()] * 3)
    q = np.array([0.0, -0.3, -1.2, 0.0, 0.0, 0.0])
    w = _static(model, q)
    assert check.check(0.0, q, w).ok
    # a sensor rated 500 N on Fz under the Titan (755 N of weight): saturated
    check.with_config(range=(2000.0, 2000.0, 500.0, 1000.0, 1000.0, 1000.0))
    bad = check.check(0.0, q, w).failed
    assert (bad.check, bad.axis, bad.limit) == ("range", "force.z", 500.0)
    check.with_config(range=(0.0, 0.0, 500.0, 0.0, 0.0, 0.0))  # 0: that axis' default
    assert check.range[2] == 500.0 and check.range[0] == pytest.approx(4 * load)


def test_rate_rejects_a_50_Nm_mz_step_on_the_puma_but_not_a_reading_that_returns(models):
    model = models["puma550"]
    check = Plausibility(model)
    q = np.array([-3.1416, 0.0, -1.5708, 0.0, 0.0])
    w = _static(model, q)
    assert check.update(0.0, q, w).ok
    step = w + np.array([0, 0, 0, 0, 0, 50.0])
    bad = check.update(DT, q, step).failed
    assert bad.check == "rate" and bad.axis == "torque.z"
    assert bad.value == pytest.approx(50.0 / DT) and bad.limit < 50.0 / DT
    # the rejected reading is not the reference: back at w one period later is plausible
    assert check.update(2 * DT, q, w).ok
    # a smaller change (20 N·m, half the arm's own 39 N·m per period) passes
    assert check.update(3 * DT, q, w + np.array([0, 0, 0, 0, 0, 20.0])).ok


def test_rate_reference_is_the_last_plausible_sample(models):
    """A sustained offset: rejected at its onset, measured against the last plausible sample after
    that (so it passes once enough time separates them); reset() forgets the reference."""
    model = models["puma550"]
    check = Plausibility(model)
    q = np.array([-3.1416, 0.0, -1.5708, 0.0, 0.0])
    w = _static(model, q)
    check.update(0.0, q, w)
    offset = w + np.array([0, 0, 0, 0, 0, 50.0])
    assert check.update(DT, q, offset).failed.check == "rate"
    assert check.update(2 * DT, q, offset).ok  # 50 N·m over 16 ms: within the arm's 4.9 kN·m/s
    check.reset()
    assert all(v.check != "rate" for v in check.check(3 * DT, q, w + 1e3).verdicts)


def test_rate_with_explicit_limits_and_equal_stamps(models):
    model = models["puma550"]
    check = Plausibility(model, PlausibilityConfig(rate=(100.0,) * 3 + (10.0,) * 3))
    q = np.zeros(model.nq)
    w = _static(model, q)
    check.update(0.0, q, w)
    bad = check.check(0.01, q, w + np.array([0, 0, 0, 0.2, 0, 0])).failed  # 20 N·m/s > 10
    assert (bad.check, bad.axis, bad.limit) == ("rate", "torque.x", 10.0)
    assert check.check(0.01, q, w + np.array([0.5, 0, 0, 0, 0, 0])).ok  # 50 N/s < 100
    # time did not advance: no rate verdict
    assert all(v.check != "rate" for v in check.check(0.0, q, w + 1.0).verdicts)


def test_model_check_rejects_a_force_the_arm_cannot_explain(models):
    """2 kN sideways on the PUMA: inside the sensor's default range, beyond what the arm's torques
    (about 0.7 kN on Fx here) and the payload allowance (its 35 kg) can put on the sensor."""
    model = models["puma550"]
    check = Plausibility(model)
    q = np.array([-3.1416, 0.0, -1.5708, 0.0, 0.0])
    w = _static(model, q) + np.array([2000.0, 0, 0, 0, 0, 0])
    result = check.check(0.0, q, w)
    assert result.verdicts[0].ok  # range
    bad = result.failed
    c, _ = model.base_wrench_affine(q)  # the residual is taken about the envelope's centre (tau = 0)
    assert (bad.check, bad.axis) == ("model", "force.x") and bad.value == pytest.approx(w[0] - c[0])
    assert 1900 < bad.value and bad.limit < 1500
    # the payload allowance: the arm's moving mass unless declared; its weight on every force axis,
    # its moment at the reach on every moment axis
    before = bad.limit
    check.with_config(payload_mass=2.0)
    assert check.payload_mass == 2.0
    bad2 = check.check(0.0, q, w).failed
    # less allowance, and a smaller default range (it holds the payload) with its 2 % tolerance
    assert before - bad2.limit == pytest.approx((model.link_masses().sum() - 2.0) * 9.81 * (1 + 0.02 * 4))
    assert np.allclose(check.payload_allowance(), 2.0 * 9.81 * np.array([1, 1, 1] + [model.reach()] * 3))


def test_torque_check_rejects_a_torque_the_actuators_cannot_transmit(models):
    """200 N·m on the PUMA's Mz is joint 1's torque (its effort limit 97.6 N·m): rejected by the
    torque check, though inside the range and the model check's payload moment."""
    model = models["puma550"]
    check = Plausibility(model)
    q = np.array([-3.1416, 0.0, -1.5708, 0.0, 0.0])
    w = _static(model, q) + np.array([0, 0, 0, 0, 0, 200.0])
    result = check.check(0.0, q, w)
    bad = result.failed
    assert (bad.check, bad.axis) == ("torque", "joint_1")
    assert abs(bad.value) == pytest.approx(200.0, rel=1e-6) and bad.limit == pytest.approx(97.6 * 1.25)
    check.with_config(torque=False)
    assert check.check(0.0, q, w).ok


def test_disabled_and_non_finite_and_invalid_configuration(models):
    model = models["testarm"]
    q = np.zeros(model.nq)
    check = Plausibility(model, PlausibilityConfig(enabled=False))
    assert check.check(0.0, q, np.full(6, 1e9)).ok and check.check(0.0, q, np.full(6, 1e9)).verdicts == ()
    check.with_config(enabled=True)
    bad = check.check(0.0, q, np.array([0, 0, math.nan, 0, 0, 0])).failed
    assert (bad.check, bad.axis) == ("finite", "force.z")
    for cfg, reason in [(dict(range=(1.0,) * 5), "needs 6 values"), (dict(rate=(-1.0,) * 6), "finite and >= 0"),
                        (dict(slew_time=0.0), "slew_time"), (dict(payload_mass=-1.0), "payload_mass")]:
        with pytest.raises(ValueError, match=reason):
            PlausibilityConfig(**cfg).validate()


def test_monitor_latches_until_the_window_of_plausible_samples(models):
    model = models["puma550"]
    q = np.array([-3.1416, 0.0, -1.5708, 0.0, 0.0])
    w = _static(model, q)
    bad = w + np.array([0, 0, -1e7, 0, 0, 0])
    mon = Monitor(Plausibility(model), window=0.05)
    live = lambda k: w + np.full(6, 1e-3 * (k % 2))  # noqa: E731  a live sensor's reading moves (frozen check)
    assert mon.update(0.0, q, w).ok and not mon.faulted and not mon.changed
    assert not mon.update(DT, q, bad).ok and mon.faulted and mon.changed
    assert (mon.fault.check, mon.invalid) == ("range", 1)
    faulted = []
    for k in range(2, 12):
        assert mon.update(k * DT, q, live(k)).ok
        faulted.append(mon.faulted)
    # plausible from 2 DT on: still ERROR until 2 DT + 0.05 s (k = 9, 56 ms), OK from then on
    assert faulted == [True] * 7 + [False] * 3
    assert mon.update(12 * DT, q, bad).ok is False and mon.invalid == 2 and mon.plausible_for is None
    mon.update(13 * DT, q, w)
    assert mon.plausible_for == 0.0 and mon.faulted
    mon.window = 0.0
    mon.update(14 * DT, q, w)
    assert not mon.faulted and mon.changed
