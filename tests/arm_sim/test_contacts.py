"""arm_sim's external contacts on any link (arm_sim.contacts): a scripted force reaches the base sensor
as (F, p x F) and moves the arm as PyBullet applies it, an obstacle pushes a link out of itself, bad
files are refused with the field; with no contacts file nothing changes (tests/arm_sim/test_physics.py
is the oracle of that path)."""
from __future__ import annotations

import numpy as np
import pytest

from arm_sim.config import offline_config
from arm_sim.contacts import load_contacts
from arm_sim.simulator import ArmSimulator

HOLD = {"initial_positions": [-3.1416, 0.0, -1.5708, 0.0, 0.0], "command_delay": 0}


def _run(tmp_path, text, steps=40, **overrides):
    path = tmp_path / "contacts.yaml"
    path.write_text(text)
    cfg, model = offline_config("config/puma550.yaml", contacts_file=str(path), **{**HOLD, **overrides})
    sim = ArmSimulator(cfg)
    samples = [sim.sample]
    for _ in range(steps):
        q = samples[-1].true_position
        samples.append(sim.advance(model.gravity_torque(q)))
    sim.close()
    return samples, model


def test_a_scripted_force_is_in_the_base_wrench_and_in_the_ground_truth(tmp_path):
    samples, model = _run(tmp_path, "contacts:\n  - {link: link_3, point: [0.0, -0.1, -0.3], force: [0, 0, -30],"
                                    " start: 0.1, duration: 10}\n")
    free, _ = _run(tmp_path, "contacts: []\n")
    k = 30  # 0.24 s: the contact acts since 0.1 s
    s = samples[k]
    (c,) = s.external
    X = model.frame_placement(s.true_position, "link_3")
    # the point of the state at the start of the period's last physics step (1 ms before the sample)
    assert np.allclose(c.point, X.translation + X.rotation @ np.array([0.0, -0.1, -0.3]), atol=2e-3)
    # the sensor sees the arm's own wrench for its motion plus the contact's (F, p x F)
    own = model.base_wrench(s.true_position, s.true_velocity, s.true_acceleration)
    expected = own + np.concatenate([c.force, np.cross(c.point, c.force)])
    assert np.allclose(s.true_wrench, expected, atol=0.05 * 30), (s.true_wrench - expected)
    # ... and the push moves the arm (gravity compensation alone holds it without the contact)
    assert np.abs(samples[k].true_position - free[k].true_position).max() > 1e-4
    assert samples[5].external == ()  # before the start


def test_an_obstacle_pushes_the_link_out(tmp_path):
    cfg, model = offline_config("config/puma550.yaml", **HOLD)
    q = np.array(HOLD["initial_positions"])
    X = model.frame_placement(q, "link_2")
    top = X.translation + X.rotation @ np.array([-0.215, 0.265, 0.0]) + np.array([0, 0, 0.07])
    centre = top + np.array([0.0, 0.0, 0.04])  # a 5 cm sphere 1 cm into the top face of the upper arm
    samples, _ = _run(tmp_path, f"obstacles:\n  - {{centre: {centre.tolist()}, radius: 0.05, stiffness: 20000,"
                                " damping: 0}\n", steps=2)
    (c,) = samples[1].external
    assert c.link == "link_2" and c.force[2] < 0
    assert np.linalg.norm(c.force) == pytest.approx(20000 * 0.01, rel=0.05)


@pytest.mark.parametrize("text, match", [
    ("contacts:\n  - {link: link_9, point: [0, 0, 0], force: [0, 0, 1]}\n", r"contacts\[0\].link: 'link_9' is not"),
    ("contacts:\n  - {link: link_2, point: [0, 0], force: [0, 0, 1]}\n", r"contacts\[0\].point: expected 3"),
    ("obstacles:\n  - {centre: [0, 0, 1], radius: -1}\n", r"obstacles\[0\].radius: must be >= 0|must be > 0"),
    ("walls: []\n", "unknown keys"),
])
def test_a_bad_contacts_file_is_refused_with_the_field(tmp_path, text, match):
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    with pytest.raises(ValueError, match=match):
        load_contacts(path, ["link_1", "link_2"])
