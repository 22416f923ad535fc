"""Mass parameter identification (thesis 4.2) on the simulator: exact without noise, below the
noise level with averaging (Table 4.2), honest standard deviations, clear errors."""
import numpy as np
import pytest

from identification.data import Dataset, DataError
from identification.lsq import RankDeficientError
from identification.mass import group_stops, identify_mass, line_poses, thesis_poses, validate_mass
from experiments.ident_sim import make_sim, rest_stops

NOISE_FREE = {"sensor.noise_sigma": [0.0] * 6, "encoder_resolution": None}


def _sim(robot, **kw):
    ov = {"sensor.noise_sigma": [0.0] * 6}
    ov.update(kw)
    if robot == "puma550":
        return make_sim(None, robot=robot, **ov)
    return make_sim(None, robot=robot, **ov)


def _box(model, margin=0.1):
    lo = np.array([max(j.lower, -np.pi) for j in model.joints])
    hi = np.array([min(j.upper, np.pi) for j in model.joints])
    m = margin * (hi - lo)
    return lo + m, hi - m


@pytest.mark.parametrize("robot", ["puma550", "titan2", "testarm"])
def test_noise_free_recovers_the_grouped_truth(robot):
    """Sensor noise and encoder quantization off: base parameters = truth through the same grouping."""
    sim, cfg, model = _sim(robot, encoder_resolution=[0.0] * (5 if robot == "puma550" else
                                                              {"titan2": 6, "testarm": 4}[robot]))
    if robot == "puma550":
        poses, info = thesis_poses(model, 50)
    else:
        poses, info = line_poses(model, *_box(model), 60)
    result = identify_mass(model, group_stops(rest_stops(sim, poses, 5)))
    truth = result.truth()
    assert np.abs(result.values - truth).max() <= 1e-6 * np.abs(truth).max()
    assert np.all(np.abs(result.values - truth) <= 1e-6 * np.maximum(np.abs(truth), 1e-3))
    assert info["condition_number"] < 50
    sim.close()


def _noisy_run(seed):
    sim, cfg, model = make_sim(None, robot="puma550", **{"sensor.noise_sigma": [0, 0, 0, 0.5, 0.5, 0.5],
                                                        "encoder_resolution": [1.0123e-4] * 5, "seed": seed})
    poses, _ = thesis_poses(model, 50)
    result = identify_mass(model, group_stops(rest_stops(sim, poses, 150)))
    # validation: 50 other stops inside the same box
    vposes, _ = thesis_poses(model, 50, seed=7)
    vposes = vposes + np.random.default_rng(seed).uniform(-0.05, 0.05, vposes.shape) * [1, 1, 1, 0, 0]
    val = validate_mass(result, group_stops(rest_stops(sim, vposes, 150)))
    sim.close()
    return result, val


@pytest.mark.parametrize("seed", [1, 2])
def test_noise_averaged_below_the_sensor_noise(seed):
    """Moment noise 0.5 N·m, 150 samples per stop: validation residual RMS far below 0.5 N·m
    (thesis Table 4.2: 0.040 / 0.037 N·m) and every error within 3 standard deviations."""
    result, val = _noisy_run(seed)
    for axis in ("mx", "my"):
        assert val["rms_error"][axis] < 0.08, val["rms_error"]
        assert val["max_error"][axis] < 0.25, val["max_error"]
    truth = result.truth()
    z = (result.values - truth) / result.std
    assert np.all(np.abs(z) < 3.0), np.round(z, 2)
    # the single-sample noise the fit infers is the sensor's
    assert result.lsq.sigma[3] == pytest.approx(0.5, rel=0.15)
    print(f"seed {seed}: validation RMS Mx {val['rms_error']['mx']:.4f} My {val['rms_error']['my']:.4f}, "
          f"max Mx {val['max_error']['mx']:.4f} My {val['max_error']['my']:.4f} N·m; max |err|/std {np.abs(z).max():.2f}")


def test_realised_links_reproduce_static_torques_and_readings():
    """Truth != URDF (a 2 kg payload, a sensor offset): the realised links reproduce the base
    readings and the static torques of joints 1-3 on other poses (1e-6); the wrist, held during
    the experiment, is reported as not determined (and is not reproduced)."""
    from identification.realize import apply_links

    offset = np.array([1.5, -2.0, 30.0, 0.7, -0.4, 0.2])
    sim, cfg, model = make_sim(None, robot="puma550", **{"sensor.noise_sigma": [0.0] * 6, "sensor.offset": list(offset),
                                                        "encoder_resolution": [0.0] * 5,
                                                        "payload.mass": 2.0, "payload.attached": True})
    poses, _ = thesis_poses(model, 50)
    result = identify_mass(model, group_stops(rest_stops(sim, poses, 5)))
    assert result.determined["static_torque"] == {"joint_1": True, "joint_2": True, "joint_3": True,
                                                  "joint_4": False, "joint_5": False}
    doc = result.to_dict()
    from arm_description import urdf_path
    from arm_description.model import ArmModel

    loaded = ArmModel.from_urdf(urdf_path("puma550"))
    apply_links(loaded, doc["links"])
    truth = ArmModel.from_urdf(urdf_path("puma550"))
    truth.add_point_mass("payload", 2.0)
    rng = np.random.default_rng(4)
    other = np.column_stack([rng.uniform(-4.7, -1.6, 20), rng.uniform(-0.6, 1.5, 20), rng.uniform(-1.6, 0, 20),
                             np.zeros(20), np.zeros(20)])
    o = np.asarray(doc["sensor"]["offset"])
    wrist = []
    for q in other:
        t_true, t_real = truth.gravity_torque(q), loaded.gravity_torque(q)
        assert np.abs(t_real[:3] - t_true[:3]).max() <= 1e-6 * np.abs(t_true[:3]).max()
        wrist.append(np.abs(t_real[3:] - t_true[3:]).max())
        reading = sim.world.step_static(q).base_wrench + offset
        pred = loaded.base_wrench(q, np.zeros(5), np.zeros(5)) + o
        assert np.abs(pred - reading).max() <= 1e-6 * np.abs(reading).max()
    assert max(wrist) > 1e-3  # not determined: the wrist torques come from the prior
    for c in doc["consistency"].values():
        assert c["mass_positive"] and c["inertia_positive_definite"] and c["triangle_inequalities"]
    sim.close()


def test_clear_errors(puma):
    sim, cfg, model = make_sim(None, robot="puma550", **{"sensor.noise_sigma": [0.0] * 6})
    poses, _ = thesis_poses(model, 50)
    ds = rest_stops(sim, poses[:3], 5)
    with pytest.raises(DataError, match="too few poses: 3 stops for [0-9]+ base parameters"):
        identify_mass(model, group_stops(ds))
    # joints 1-3 move, but joints 2 and 3 only together (q3 = -q2): not every group is excited
    q = np.zeros((20, 5))
    q[:, 0] = np.linspace(-4, -2, 20)
    q[:, 1] = np.tile([0.2, 0.9], 10)
    q[:, 2] = -q[:, 1]
    with pytest.raises(RankDeficientError, match="determine only"):
        identify_mass(model, group_stops(rest_stops(sim, q, 5)))
    still = Dataset(np.arange(10) * 0.008, model.joint_names, np.zeros((10, 5)), np.zeros((10, 6)))
    with pytest.raises(DataError, match="same pose"):
        identify_mass(model, group_stops(still))
    moving = Dataset(np.arange(10) * 0.008, model.joint_names, np.outer(np.arange(10), np.ones(5)) * 0.01,
                     np.zeros((10, 6)))
    with pytest.raises(DataError, match="no stop found"):
        group_stops(moving)
    sim.close()


@pytest.mark.slow
def test_driven_stops_with_physics():
    """The arm driven along the lines by a computed-torque servo, stopped, settled and held (full
    physics, eq 2.12 friction, quantized encoders, moment noise 0.5 N·m): the stops are found in
    the time series and the parameters predict other stops at the Table 4.2 level. The servo hunts
    by an encoder count while holding, so a small dynamic wrench remains (not noise: it does not
    average out), hence a looser bound than the 3-sigma test at rest."""
    from experiments.ident_sim import drive_stops

    sim, cfg, model = make_sim(None, robot="puma550", **{"sensor.noise_sigma": [0, 0, 0, 0.5, 0.5, 0.5],
                                                        "encoder_resolution": [1.0123e-4] * 5, "seed": 4})
    poses, _ = thesis_poses(model, 50)
    ds = drive_stops(sim, model, poses, 150, move_time=0.6, settle_time=1.0)
    stops = group_stops(ds, min_samples=50, settle=20)
    assert len(stops) == 50
    result = identify_mass(model, stops)
    truth = result.truth()
    err = np.abs(result.values - truth)
    vposes, _ = thesis_poses(model, 50, seed=7)
    val = validate_mass(result, group_stops(rest_stops(sim, vposes, 150)))
    print(f"driven stops: max |error| {err.max():.4g} (largest parameter {np.abs(truth).max():.4g}), "
          f"max |error|/std {np.abs(err / result.std).max():.2f}; validation RMS Mx "
          f"{val['rms_error']['mx']:.4f} My {val['rms_error']['my']:.4f} N·m")
    assert err.max() < 0.01 * np.abs(truth).max()
    assert val["rms_error"]["mx"] < 0.15 and val["rms_error"]["my"] < 0.15
    sim.close()
