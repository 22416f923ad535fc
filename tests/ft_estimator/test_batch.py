"""ft_estimator.batch: the vectorised estimation equals the per-sample TorqueEstimator to 1e-9 relative
(per joint, against the joint's largest torque in the run) for puma550, titan2 and testarm (skewed axes,
offset joints, COMs off the axes), every mode with and without gravity removal, a sensor offset and a
non-trivial calibration matrix, the first sample as the tare; and its input checks."""
import zlib

import numpy as np
import pytest

from arm_description import urdf_path
from arm_description.model import ArmModel
from ft_estimator import (Calibration, Differentiator, EstimatorConfig, FilterConfig, SampleTerms, TorqueEstimator,
                          dynamic_torques, static_torques, torque_map)
from ft_estimator.batch import (differentiate_svf, dynamic_torques_batch, estimate_batch, estimate_run,
                                static_torques_batch, supported, tare_torques_batch, torque_maps)
from ft_estimator.identified import parse_parameters

ROBOTS = ["puma550", "titan2", "testarm"]
REL = 1e-9


def _model(robot):
    return ArmModel.from_urdf(urdf_path(robot))


def _worst(batch, reference):
    """max over joints of max |batch - reference| / max |reference| (per joint)."""
    reference = np.asarray(reference)
    scale = np.maximum(np.abs(reference).max(axis=0), 1e-300)
    return float((np.abs(np.asarray(batch) - reference).max(axis=0) / scale).max())


def _run(model, rng, N=150, dt=0.004, speed=1.5):
    """A moving arm (sums of sines, up to ~``speed`` rad/s) in random configurations, raw sensor readings:
    the model's base wrench in motion through an inverse calibration, plus noise."""
    n = model.nq
    lo = np.array([max(j.lower, -np.pi) for j in model.joints])
    hi = np.array([min(j.upper, np.pi) for j in model.joints])
    centre = rng.uniform(lo + 0.3 * (hi - lo), hi - 0.3 * (hi - lo))
    amp, w, phase = rng.uniform(0.1, 0.3, n), rng.uniform(2.0, 6.0, n), rng.uniform(0, 2 * np.pi, n)
    amp = np.minimum(amp, speed / w)
    t = np.arange(N) * dt + 0.37
    Q = centre + amp * np.sin(w * t[:, None] + phase)
    V = amp * w * np.cos(w * t[:, None] + phase)
    Acc = -amp * w * w * np.sin(w * t[:, None] + phase)
    wrench = np.array([model.base_wrench(q, v, a) for q, v, a in zip(Q, V, Acc)])
    wrench += rng.normal(size=wrench.shape) * np.r_[2.0, 2.0, 2.0, 0.2, 0.2, 0.2]
    C = np.eye(6) + rng.normal(size=(6, 6)) * 0.03
    offset = rng.normal(size=6) * np.r_[5.0, 5.0, 5.0, 0.5, 0.5, 0.5]
    readings = np.linalg.solve(C, wrench.T).T + offset  # C (reading - offset) = wrench
    return t, Q, V, readings, Calibration(offset=offset, matrix=C)


def _per_sample(model, config, t, Q, readings, calibration, velocity=None):
    est = TorqueEstimator(model, config, calibration=calibration)
    rows = [est.update(t[k], Q[k], readings[k], None if velocity is None else velocity[k]) for k in range(len(t))]
    return est, np.array([e.torque for e in rows]), rows


@pytest.fixture(scope="module", params=ROBOTS)
def robot(request):
    return request.param, _model(request.param)


@pytest.mark.parametrize("mode", ["static", "tare", "dynamic"])
@pytest.mark.parametrize("remove_gravity", [False, True])
def test_batch_equals_per_sample(robot, mode, remove_gravity):
    name, model = robot
    rng = np.random.default_rng(zlib.crc32(f"{name} {mode} {remove_gravity}".encode()))
    t, Q, _, readings, cal = _run(model, rng)
    config = EstimatorConfig(mode=mode, remove_gravity=remove_gravity)
    assert supported(config)
    est, reference, rows = _per_sample(model, config, t, Q, readings, cal)
    result = estimate_batch(model, config, t, Q, readings, calibration=cal)
    assert result.torque.shape == (len(t), model.nq)
    assert _worst(result.torque, reference) < REL
    assert _worst(result.wrench, np.array([e.wrench for e in rows])) < 1e-12
    assert np.allclose(result.tare_wrench, est.tare_state.wrench, rtol=1e-12, atol=1e-12)
    assert _worst(result.tare_torque[None], est.tare_state.torque[None]) < REL
    if mode == "dynamic":
        assert _worst(result.velocity, np.array([e.velocity for e in rows])) < REL
        assert _worst(result.acceleration, np.array([e.acceleration for e in rows])) < REL


def test_dynamic_with_irregular_steps_gaps_and_measured_velocity(robot):
    """Jittered sample times, a gap longer than max_gap (the filter restarts at rest), a repeated
    stamp (restart too), measured velocities, the output joints of a TorqueEstimator."""
    name, model = robot
    rng = np.random.default_rng(7)
    t, Q, V, readings, cal = _run(model, rng, N=200)
    t = t + rng.uniform(-0.001, 0.001, len(t))
    t[120:] += 0.5  # gap
    t[60] = t[59]  # time does not advance
    for cfg in (EstimatorConfig(mode="dynamic", filter=FilterConfig(cutoff=7.0, damping=0.8)),
                EstimatorConfig(mode="dynamic", use_measured_velocity=True, remove_gravity=True)):
        _, reference, _ = _per_sample(model, cfg, t, Q, readings, cal, velocity=V)
        assert _worst(estimate_batch(model, cfg, t, Q, readings, V, cal).torque, reference) < REL
    joints = tuple(reversed(model.joint_names[1:]))
    est = TorqueEstimator(model, EstimatorConfig(mode="dynamic", joints=joints), calibration=cal)
    expected = np.array([est.output(est.update(t[k], Q[k], readings[k])) for k in range(len(t))])
    est.update(t[-1] + 0.01, Q[-1], readings[-1])  # the estimator's own state is not used or changed
    last = est.last
    got = estimate_run(est, t, Q, readings)
    assert got.shape == (len(t), len(joints))
    assert _worst(got, expected) < REL
    assert est.last is last


def test_svf_filter_matches_the_differentiator():
    rng = np.random.default_rng(3)
    t = np.cumsum(rng.uniform(0.004, 0.012, 400))
    t[250:] += 1.0
    Q = np.sin(np.outer(t, [1.0, 2.5, 4.0])) + rng.normal(size=(400, 3)) * 1e-4
    cfg = FilterConfig(cutoff=12.0)
    d = Differentiator(cfg, 3)
    ref = [tuple(x.copy() for x in d.update(tk, qk)) for tk, qk in zip(t, Q)]
    V, A = differentiate_svf(cfg, t, Q)
    assert _worst(V, [r[0] for r in ref]) < REL and _worst(A, [r[1] for r in ref]) < REL
    assert np.all(V[[0, 250]] == 0) and np.all(A[[0, 250]] == 0)


def test_identified_parameters_and_a_payload():
    """Link inertias replaced by a parameter file (calibration from it too) and a point mass added:
    the batch reads the model as it is at call time."""
    doc = {"sensor": {"offset": [1, -2, 3, 0.1, -0.2, 0.3],
                      "calibration_matrix": (np.eye(6) + 0.01 * np.arange(36).reshape(6, 6) / 36).ravel().tolist()},
           "links": {"link_2": {"mass": 3.1, "com": [0.05, -0.02, 0.11], "inertia": [0.03, 0.001, 0, 0.02, 0, 0.01]},
                     "base_ft_sensor": {"mass": 2.0, "com": [0.01, 0.02, 0.03], "inertia": [0.01, 0, 0, 0.01, 0, 0.01]}}}
    params = parse_parameters(doc, "test.yaml")
    model = _model("testarm")
    rng = np.random.default_rng(11)
    t, Q, _, readings, _ = _run(model, rng)
    for mode in ("static", "tare", "dynamic"):
        cfg = EstimatorConfig(mode=mode)
        m = _model("testarm")
        est = TorqueEstimator(m, cfg, parameters=params)
        m.add_point_mass("link_4", 0.7, (0.02, 0.03, 0.05))
        reference = np.array([est.update(t[k], Q[k], readings[k]).torque for k in range(len(t))])
        assert _worst(estimate_run(est, t, Q, readings), reference) < REL


def test_building_blocks_equal_the_per_sample_functions(robot):
    _, model = robot
    rng = np.random.default_rng(5)
    n, N = model.nq, 40
    Q = rng.uniform(-2, 2, (N, n))
    V, Acc = rng.normal(size=(N, n)), rng.normal(size=(N, n)) * 5
    W = rng.normal(size=(N, 6)) * 10
    A = torque_maps(model, Q)
    assert A.shape == (N, n, 6)
    assert np.abs(A - np.array([torque_map(model, q) for q in Q])).max() < 1e-12
    assert _worst(static_torques_batch(model, Q, W),
                  [static_torques(SampleTerms(model, q), w) for q, w in zip(Q, W)]) < REL
    assert _worst(dynamic_torques_batch(model, Q, V, Acc, W),
                  [dynamic_torques(SampleTerms(model, q), w, v, a) for q, v, a, w in zip(Q, V, Acc, W)]) < REL
    tare_w, tare_tau = W[0], rng.normal(size=n)
    assert _worst(tare_torques_batch(model, Q, W, tare_w, tare_tau),
                  [torque_map(model, q) @ (w - tare_w) + tare_tau for q, w in zip(Q, W)]) < REL
    # long runs go through several chunks and scan blocks
    t = np.arange(20000) * 0.001
    Ql = np.sin(np.outer(t, np.linspace(0.5, 2.0, n)))
    cfg = FilterConfig()
    d = Differentiator(cfg, n)
    ref = np.array([d.update(tk, qk)[1].copy() for tk, qk in zip(t[:3000], Ql[:3000])])
    assert _worst(differentiate_svf(cfg, t, Ql)[1][:3000], ref) < REL
    assert static_torques_batch(model, Ql, np.zeros((20000, 6))).shape == (20000, n)


def test_shape_and_length_errors_are_clear_value_errors():
    model = _model("puma550")
    n = model.nq
    cfg = EstimatorConfig(mode="static")
    t, Q, W = np.arange(5) * 0.01, np.zeros((5, n)), np.zeros((5, 6))
    cases = [
        ((t, np.zeros((5, n + 1)), W), r"joint positions has shape \(5, 6\), expected \(N, 5\)"),
        ((t, Q[0], W), r"joint positions has shape \(5,\), expected \(N, 5\)"),
        ((t, Q, np.zeros((5, 3))), r"sensor readings has shape \(5, 3\), expected \(N, 6\)"),
        ((t[:4], Q, W), r"inputs differ in length \(samples\): times 4, positions 5, readings 5"),
        ((t, Q, W[:3]), r"positions 5, readings 3"),
        ((t[:0], Q[:0], W[:0]), r"no samples"),
        ((t, Q, np.where(np.arange(5)[:, None] == 3, np.nan, W)), r"sensor readings holds non-finite values in sample\(s\) \[3\]"),
        ((np.full(5, np.inf), Q, W), r"times holds non-finite values in sample\(s\) \[0, 1, 2, 3, 4\]"),
        ((t, [["a"] * n] * 5, W), r"joint positions must be numbers"),
    ]
    for args, message in cases:
        with pytest.raises(ValueError, match=message):
            estimate_batch(model, cfg, *args)
    with pytest.raises(ValueError, match=r"joint velocities has shape \(5, 4\), expected \(N, 5\)"):
        estimate_batch(model, EstimatorConfig(mode="dynamic", use_measured_velocity=True), t, Q, W, np.zeros((5, 4)))
    savgol = EstimatorConfig(mode="dynamic", filter=FilterConfig(method="savgol"))
    assert not supported(savgol)
    with pytest.raises(ValueError, match="does not support mode 'dynamic' with filter 'savgol'"):
        estimate_batch(model, savgol, t, Q, W)
    with pytest.raises(ValueError, match=r"tare wrench has shape \(5,\), expected \(6\)"):
        tare_torques_batch(model, Q, W, np.zeros(5))
    with pytest.raises(ValueError, match=r"positions 5, wrench 4"):
        static_torques_batch(model, Q, W[:4])


def test_gravity_of_the_fixed_model_differs_from_the_sensor_axes():
    """A tilted sensor: RNEA (g(q), M a + C v + g) sees the world's gravity, base_wrench the sensor-axes
    one; the batch keeps the two apart exactly as the per-sample path does."""
    import pinocchio as pin

    model = _model("testarm")
    model.model.gravity = pin.Motion(np.array([1.5, -0.7, -9.6, 0.0, 0.0, 0.0]))
    rng = np.random.default_rng(13)
    t, Q, _, readings, cal = _run(model, rng, N=80)
    for mode in ("static", "tare", "dynamic"):
        for remove in (False, True):
            cfg = EstimatorConfig(mode=mode, remove_gravity=remove)
            _, reference, _ = _per_sample(model, cfg, t, Q, readings, cal)
            assert _worst(estimate_batch(model, cfg, t, Q, readings, calibration=cal).torque, reference) < REL
