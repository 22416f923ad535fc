"""contact_sensing's pure pieces: the residual's convention against Pinocchio, the chi-square test, the
latch, the reaction and its limits, the virtual wrist sensor, the node's parameter mapping."""
from __future__ import annotations

import numpy as np
import pytest
from scipy.stats import chi2

from arm_description import urdf_path
from arm_description.model import ArmModel
from contact_sensing.config import contact_config, params
from contact_sensing.detection import Detector, DetectorConfig, chi2_6_threshold
from contact_sensing.estimator import ContactConfig, ContactEstimator
from contact_sensing.geometry import ArmGeometry
from contact_sensing.isolation import isolate, line_of_action, wrist_wrench
from contact_sensing.residual import Band, ResidualModel
from ft_estimator.differentiation import FilterConfig


@pytest.fixture(scope="module")
def puma():
    return ArmModel.from_urdf(urdf_path("puma550"))


def test_a_force_on_the_arm_adds_F_and_p_x_F_to_the_base_wrench(puma):
    """The residual's model (module residual): Pinocchio's RNEA with the force as an external force on
    the body, moving arm, against (F, p x F) about the sensor centre."""
    rng = np.random.default_rng(0)
    q, v, a = rng.normal(size=(3, puma.nq))
    F = np.array([3.0, -20.0, 7.0])
    p = puma.frame_placement(q, "tool0").translation
    delta = puma.base_wrench(q, v, a, external={"tool0": F}) - puma.base_wrench(q, v, a)
    assert np.allclose(delta, np.concatenate([F, np.cross(p, F)]), atol=1e-9)


def test_the_line_of_action_passes_through_the_point(puma):
    p, F = np.array([0.3, -0.2, 0.9]), np.array([1.0, 5.0, -2.0])
    p0, u, f = line_of_action(np.concatenate([F, np.cross(p, F)]))
    assert f == pytest.approx(np.linalg.norm(F))
    assert np.linalg.norm(np.cross(p - p0, u)) < 1e-12  # p on the line
    assert abs(p0 @ u) < 1e-12  # p0 the foot of the perpendicular from the centre


@pytest.mark.parametrize("p", [1e-2, 1e-6, 1e-9, 1e-12])
def test_the_threshold_is_the_chi_square_6_quantile(p):
    assert chi2_6_threshold(p) == pytest.approx(chi2.isf(p, 6), rel=1e-9)


def test_the_false_alarm_rate_holds_for_white_noise():
    """D is chi-square 6 when the residual is white within its band: the rate at a loose threshold
    (p = 0.01, where it can be counted) is the nominal one, for the default low pass."""
    rng = np.random.default_rng(1)
    det = Detector(DetectorConfig(false_alarm_rate=0.01, alpha=1.0))
    sigma = np.array([0.5, 0.5, 0.5, 0.05, 0.05, 0.05])
    stats = np.array([det.update(rng.normal(size=6) * sigma, sigma).statistic for _ in range(200000)])
    assert np.mean(stats > det.threshold) == pytest.approx(0.01, rel=0.05)
    det = Detector(DetectorConfig(alpha=0.5))
    stats = np.array([det.update(rng.normal(size=6) * sigma, sigma).statistic for _ in range(200000)])
    assert np.mean(stats) == pytest.approx(6.0, rel=0.02)  # the (2 - alpha) / alpha scaling: E[chi2_6] = 6


def test_detection_latches_and_releases():
    det = Detector(DetectorConfig(alpha=1.0, release_samples=3))
    sigma = np.ones(6)
    assert det.update(np.full(6, 10.0), sigma).onset
    assert det.update(np.zeros(6), sigma).detected and det.update(np.zeros(6), sigma).detected
    assert not det.update(np.zeros(6), sigma).detected  # three quiet samples
    with pytest.raises(ValueError, match="alpha"):
        det.configure(DetectorConfig(alpha=0.0))


def _estimator(model, config):
    band = Band(np.array([0.5, 0.5, 0.5, 0.05, 0.05, 0.05]), np.zeros(6))
    return ContactEstimator(ResidualModel(model, band, FilterConfig(), tare=0), ArmGeometry(model), config)


def _point_on(geometry, link, q):
    shape = next(s for s in geometry.shapes if s.link == link)
    Rb, pb = geometry.body_frames(q)
    return pb[shape.body - 1] + Rb[shape.body - 1] @ shape.origin, shape


@pytest.mark.parametrize("reaction, force, stops", [("stop", 30.0, True), ("limit", 30.0, False),
                                                    ("limit", 80.0, True), ("none", 80.0, False)])
def test_the_reaction_and_the_per_link_limit(puma, reaction, force, stops):
    """A contact on link_2 (limit 50 N): ``stop`` on the onset sample, ``limit`` only above 50 N,
    latched once, ``none`` never."""
    config = ContactConfig(reaction=reaction, limits={"link_2": 50.0}, baseline=0)
    est = _estimator(puma, config)
    q = np.array([-3.1416, 0.0, -1.5708, 0.0, 0.0])
    zero = np.zeros(5)
    rest = puma.base_wrench(q, zero, zero)
    centre, _ = _point_on(est.geometry, "link_2", q)
    top = centre + np.array([0.0, 0.0, 0.07])  # the box's top face (0.14 m high, axes aligned here)
    F = np.array([0.0, 0.0, -force])
    for k in range(5):
        est.update(0.008 * k, q, rest)
    stop_samples = []
    for k in range(5, 15):
        s = est.update(0.008 * k, q, rest + np.concatenate([F, np.cross(top, F)]))
        if s.stop:
            stop_samples.append(k)
    assert s.detected and s.isolation.link == "link_2"
    assert np.linalg.norm(s.isolation.point - top) < 0.005
    assert s.peak_force == pytest.approx(force, abs=2.0)
    assert stop_samples == ([5] if stops else [])
    assert est.stop_requested == stops


def test_the_virtual_wrist_sensor_reads_a_wrench_on_the_end_effector(puma):
    """Any wrench at tool0 (not only a force) is recovered in tool axes by the wrist-sensor transform,
    and a point force on the tool is isolated on the end effector."""
    rng = np.random.default_rng(5)
    q = np.array([-3.0, 0.3, -1.2, 0.4, 0.5])
    X = puma.frame_placement(q, "tool0")
    R, p = np.asarray(X.rotation), np.asarray(X.translation)
    f_tool, m_tool = rng.normal(size=3) * 10, rng.normal(size=3)
    F, M = R @ f_tool, R @ m_tool + np.cross(p, R @ f_tool)
    assert np.allclose(wrist_wrench(puma, q, np.concatenate([F, M])), np.concatenate([f_tool, m_tool]))
    geometry = ArmGeometry(puma)
    local = np.array([0.03, 0.0, 0.03])  # on the tool cylinder's side (radius 0.03 m, 0 < z < 0.06 m)
    side = p + R @ local
    push = -R[:, 0] * 25.0  # radially inwards
    iso = isolate(geometry, q, np.concatenate([push, np.cross(side, push)]))
    assert iso.link == "tool0" and not iso.ambiguous and np.linalg.norm(iso.point - side) < 1e-9
    f_local = np.array([-25.0, 0.0, 0.0])
    assert np.allclose(iso.wrist_wrench, np.concatenate([f_local, np.cross(local, f_local)]), atol=1e-9)


def test_the_node_parameters_map_to_the_configuration():
    values = {p.name: p.default for p in params()}
    config = contact_config({**values, "limits.links": ["link_2", "tool0"], "limits.force": [65.0, 140.0],
                             "reaction": "limit"})
    assert config.limit("link_2") == 65.0 and config.limit("link_3") == values["limits.default"]
    with pytest.raises(ValueError, match="limits.links has 2 links but limits.force 1"):
        contact_config({**values, "limits.links": ["link_2", "tool0"], "limits.force": [65.0]})
    assert all(p.description for p in params())
