"""Library pieces: differentiation filter, calibration, parameter file, configuration,
the stateful estimator's tare and input checks."""
import math

import numpy as np
import pytest

from arm_description import urdf_path
from arm_description.model import ArmModel
from ft_estimator import (Calibration, Differentiator, EstimatorConfig, FilterConfig, TorqueEstimator,
                          load_parameters)
from ft_estimator import batch
from ft_estimator.identified import parse_parameters


@pytest.fixture(scope="module")
def puma():
    return ArmModel.from_urdf(urdf_path("puma550"))


# ------------------------------------------------------------------ differentiation
@pytest.mark.parametrize("method", ["svf", "savgol"])
def test_constant_velocity_and_acceleration_are_reproduced(method):
    d = Differentiator(FilterConfig(method=method), 2)
    dt = 0.008
    for k in range(300):
        t = k * dt
        v, a = d.update(t, [0.3 * t, 0.5 * 1.2 * t * t])
    assert v[0] == pytest.approx(0.3, rel=1e-6) and a[0] == pytest.approx(0.0, abs=1e-6)
    assert a[1] == pytest.approx(1.2, rel=1e-5)
    # savgol (degree 2) is exact for a parabola; the svf velocity lags a ramp by 2 zeta / wn
    lag = 0.0 if method == "savgol" else 2 * 1.0 / (2 * math.pi * 10.0)
    assert v[1] == pytest.approx(1.2 * (t - lag), rel=1e-5)


def test_svf_lag_is_two_zeta_over_wn_and_irregular_steps_are_fine():
    cfg = FilterConfig(cutoff=10.0, damping=1.0)
    d = Differentiator(cfg, 1)
    w = 2.0  # rad/s, far below wn = 62.8 rad/s
    rng = np.random.default_rng(0)
    t, out = 0.0, []
    while t < 10.0:
        t += rng.uniform(0.004, 0.012)  # jittered sample times
        v, _ = d.update(t, [math.sin(w * t)])
        out.append((t, v[0]))
    t_, v_ = np.array(out[200:]).T
    lag = 2 * cfg.damping / (2 * math.pi * cfg.cutoff)
    assert np.abs(v_ - w * np.cos(w * (t_ - lag))).max() < 0.01 * w


def test_filter_restarts_after_a_gap_or_when_time_does_not_advance():
    d = Differentiator(FilterConfig(max_gap=0.1), 1)
    for k in range(50):
        d.update(k * 0.008, [0.5 * k * 0.008])
    assert d.velocity[0] == pytest.approx(0.5, rel=1e-3)
    v, a = d.update(10.0, [3.0])  # 9.6 s gap
    assert v[0] == 0.0 and a[0] == 0.0
    d.update(10.008, [3.01])
    v, _ = d.update(10.008, [3.02])  # same time again: restart
    assert v[0] == 0.0


def test_filter_config_is_validated():
    for bad, text in ((dict(method="kalman"), "not one of"), (dict(cutoff=0.0), "cutoff"),
                      (dict(order=1), "order"), (dict(window=2), "window"), (dict(damping=-1), "damping")):
        with pytest.raises(ValueError, match=text):
            FilterConfig(**bad).validate()


# ------------------------------------------------------------------ calibration and parameter file
def test_calibration_applies_matrix_to_offset_corrected_reading():
    rng = np.random.default_rng(1)
    C, o, w = rng.normal(size=(6, 6)), rng.normal(size=6), rng.normal(size=6)
    cal = Calibration(offset=o, matrix=C.ravel().tolist())
    assert np.allclose(cal.apply(w), C @ (w - o))
    assert Calibration().is_identity and not cal.is_identity
    with pytest.raises(ValueError, match="36 values"):
        Calibration(matrix=[1.0] * 35)
    with pytest.raises(ValueError, match="non-finite"):
        Calibration(offset=[0, 0, math.nan, 0, 0, 0])


def test_parameter_file_is_read_and_errors_name_the_key(tmp_path):
    path = tmp_path / "identified.yaml"
    path.write_text("sensor:\n  offset: [1, 2, 3, 4, 5, 6]\nlinks:\n  link_2: {mass: 17.0, com: [0, 0.2, 0],"
                    " inertia: [0.1, 0, 0, 0.5, 0, 0.5]}\nfit: {rms: 0.3}\n")
    params = load_parameters(path)
    assert np.allclose(params.calibration.offset, [1, 2, 3, 4, 5, 6])
    assert np.allclose(params.calibration.matrix, np.eye(6))
    assert params.links["link_2"].mass == 17.0
    for doc, text in (({"links": {"link_2": {"mass": 1.0, "com": [0, 0]}}}, r"links.link_2 lacks \['inertia'\]"),
                      ({"links": {"link_2": {"mass": 1.0, "com": [0, 0], "inertia": [0] * 6}}}, "com must have 3"),
                      ({"links": {"link_2": {"mass": -1.0, "com": [0] * 3, "inertia": [0] * 6}}}, "mass must be >= 0"),
                      ({"sensor": {"offset": [0] * 5}}, "offset must have 6")):
        with pytest.raises(ValueError, match=text):
            parse_parameters(doc, "p.yaml")
    unknown = parse_parameters({"links": {"link_9": {"mass": 1.0, "com": [0] * 3, "inertia": [0] * 6}}}, "p.yaml")
    with pytest.raises(ValueError, match="p.yaml: links.link_9: 'link_9' is not a link"):
        unknown.apply(ArmModel.from_urdf(urdf_path("puma550")))
    with pytest.raises(FileNotFoundError):
        load_parameters(tmp_path / "missing.yaml")


def test_set_link_inertia_on_a_merged_link_changes_the_carrying_body(puma):
    model = ArmModel.from_urdf(urdf_path("puma550"))
    before = model.link_masses()[-1]
    model.set_link_inertia("tool0", 1.09, [0, 0, 0.02], [1e-3, 0, 0, 1e-3, 0, 1e-3])  # URDF tool0: 0.09 kg
    assert model.link_masses()[-1] == pytest.approx(before + 1.0)
    assert model.total_mass() == pytest.approx(puma.total_mass() + 1.0)


# ------------------------------------------------------------------ configuration and estimator
def test_config_validation_names_the_problem(puma):
    names = puma.joint_names
    for cfg, text in ((EstimatorConfig(mode="fast"), "mode 'fast' is not one of"),
                      (EstimatorConfig(joints=("joint_1", "elbow")), r"unknown joints \['elbow'\]"),
                      (EstimatorConfig(joints=("joint_1", "joint_1")), "twice"),
                      (EstimatorConfig(stamp_tolerance=-1.0), "stamp_tolerance")):
        with pytest.raises(ValueError, match=text):
            cfg.validate(names)


def test_estimator_rejects_bad_input_without_changing_state(puma):
    est = TorqueEstimator(puma, EstimatorConfig(joints=("joint_3", "joint_1")))
    q = np.array([0.1, 0.2, -1.0, 0.0, 0.3])
    w = puma.base_wrench(q, np.zeros(5), np.zeros(5))
    first = est.update(0.0, q, w)
    assert est.output_names == ["joint_3", "joint_1"]
    assert np.allclose(est.output(first), first.torque[[2, 0]])
    for bad_q, bad_w, text in ((q[:4], w, "joint positions has 4 values, expected 5"),
                               (q, np.r_[w[:5], math.nan], r"wrench holds non-finite values at indices \[5\]")):
        with pytest.raises(ValueError, match=text):
            est.update(0.008, bad_q, bad_w)
    assert est.last is first


def test_tare_on_request_and_live_reconfiguration(puma):
    est = TorqueEstimator(puma, EstimatorConfig(mode="tare", remove_gravity=True))
    assert est.tare() is None  # nothing yet: tares on the next sample
    q = np.array([0.1, 0.2, -1.0, 0.0, 0.3])
    z = np.zeros(5)
    w0 = puma.base_wrench(q, z, z)
    assert np.abs(est.update(0.0, q, w0).torque).max() < 1e-12
    w1 = w0 + np.array([0, 0, -10.0, 0, 0, 0])  # a weight appears
    assert np.abs(est.update(0.008, q, w1).torque).max() > 0.1
    tare = est.tare()  # re-tare on the latest sample
    assert np.allclose(tare.wrench, w1)
    assert np.abs(est.update(0.016, q, w1).torque).max() < 1e-12
    est.configure(mode="static", remove_gravity=False)
    assert est.update(0.024, q, w0).torque == pytest.approx(puma.gravity_torque(q), abs=1e-9)
    with pytest.raises(ValueError, match="mode 'x'"):
        est.configure(mode="x")
    assert est.config.mode == "static"
    est.configure(filter=FilterConfig(method="savgol"))
    assert est.differentiator.config.method == "savgol"


def test_retare_after_tares_once_more_on_the_first_sample_that_late(puma):
    """retare_after = 0.05 s: the tare is the first sample and again the first sample >= 0.05 s after
    it (not the one before, not later ones); a reset re-arms it from the next first sample."""
    est = TorqueEstimator(puma, EstimatorConfig(mode="tare", remove_gravity=True, retare_after=0.05))
    q = np.array([0.1, 0.2, -1.0, 0.0, 0.3])
    z = np.zeros(5)
    w0 = puma.base_wrench(q, z, z)
    heavier = lambda k: w0 + np.array([0, 0, -1.0 * k, 0, 0, 0])  # noqa: E731  a weight growing per sample
    times = 1.0 + 0.008 * np.arange(12)  # the first sample at 1.0 s: the delay counts from it
    tares = []
    for k, t in enumerate(times):
        est.update(t, q, heavier(k))
        tares.append(est.tare_state.time)
    # 1.0 + 0.05 = 1.05: the first sample at or after it is 1.056 (k = 7)
    assert tares == [1.0] * 7 + [pytest.approx(1.056)] * 5
    assert not batch.supported(est.config)  # basesense estimate then runs per sample
    assert np.allclose(est.tare_state.wrench, heavier(7))
    est.reset()
    est.update(5.0, q, w0)
    est.update(5.048, q, w0)
    assert est.tare_state.time == 5.0
    est.update(5.056, q, w0)
    assert est.tare_state.time == pytest.approx(5.056)
    for bad in (-0.1, float("inf"), float("nan")):
        with pytest.raises(ValueError, match="retare_after must be a finite time >= 0 s"):
            TorqueEstimator(puma, EstimatorConfig(mode="tare", retare_after=bad))


@pytest.mark.parametrize("name", ["ft_estimator.yaml", "ft_estimator_titan2.yaml"])
def test_config_files_set_only_known_parameters_with_valid_values(name):
    import yaml
    from arm_sim.config import flatten
    from ft_estimator.node import base_params, estimator_config, joint_params
    from ft_estimator.plausibility import Plausibility, plausibility_config, plausibility_params

    root = __import__("pathlib").Path(__file__).resolve().parents[2]
    doc = yaml.safe_load((root / "config" / name).read_text())
    values = flatten(doc["ft_estimator"]["ros__parameters"])
    model = ArmModel.from_urdf(urdf_path(values["robot"]))
    specs = {p.name: p for p in base_params() + joint_params(model.joint_names) + plausibility_params(model)}
    assert set(values) <= set(specs), set(values) - set(specs)
    for key, value in values.items():
        assert type(value) is type(specs[key].default), key  # ROS types: 12.0, not 12
        assert specs[key].validate(value) is None, key
    full = {k: p.default for k, p in specs.items()} | values
    estimator_config(full).validate(model.joint_names)
    Plausibility(model, plausibility_config(full))  # validates
