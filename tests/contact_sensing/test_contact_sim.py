"""The contact estimator on arm_sim's physics (PyBullet), not the kinematic twin: the PUMA held by a PD
loop with gravity feed-forward, the issue's sensor noise, a scripted 25 N push on the upper arm
(arm_sim ``contacts_file``) that the loop resists. The estimator (identified parameters and band of
experiments.contact_twin.rig) detects it within 3 periods, on link_2, at the true point, with the true
force, and nothing before it."""
from __future__ import annotations

import numpy as np

from arm_sim.config import offline_config
from arm_sim.simulator import ArmSimulator
from contact_sensing.estimator import ContactConfig, ContactEstimator
from contact_sensing.residual import ResidualModel
from experiments import contact_twin as ct

Q0 = [-3.1416, 0.3, -1.2, 0.0, 0.0]
POINT = [-0.3, 0.265, 0.07]  # link_2 frame: on the top face of its collision box, 0.3 m from the shoulder
FORCE = [0.0, 5.0, -24.5]
START = 1.0  # s


def test_a_push_on_the_simulated_arm_is_detected_isolated_and_identified(tmp_path):
    contacts = tmp_path / "push.yaml"
    contacts.write_text(f"contacts:\n  - {{link: link_2, point: {POINT}, force: {FORCE}, start: {START},"
                        " duration: 0.6}\n")
    cfg, model = offline_config("config/puma550.yaml", contacts_file=str(contacts), initial_positions=Q0,
                                command_delay=0, seed=4, **{"sensor.noise_sigma": list(ct.NOISE)})
    sim = ArmSimulator(cfg)
    r = ct.rig("puma550")
    est = ContactEstimator(ResidualModel(r.ident, r.band, r.filter, r.calibration, tare=ct.TARE,
                                         matched=r.matched), r.geometry,
                           ContactConfig(reaction="none", guard=ct.guard(r)))
    q0 = np.array(Q0)
    s = sim.sample
    states, truths = [], []
    try:
        for _ in range(int(1.5 / cfg.control_period)):
            state = est.update(s.time, s.position, s.wrench)
            states.append(state)
            truths.append(s.external)
            q, v = s.position, s.velocity
            s = sim.advance(model.gravity_torque(q) + 400.0 * (q0 - q) - 40.0 * v)
    finally:
        sim.close()
    onset = next(k for k, x in enumerate(truths) if x)
    assert not any(x.detected for x in states[:onset]), "false alarm before the push"
    first = next(k for k, x in enumerate(states) if x.detected)
    assert first - onset <= 3, (onset, first)
    late = onset + 50  # 0.4 s into the push: the loop's response to it has settled out of the window
    judged = states[late]
    (truth,) = truths[late]
    iso = judged.isolation
    assert iso.link == "link_2" and not iso.ambiguous
    assert np.linalg.norm(iso.point - truth.point) < 0.02, (iso.point, truth.point)
    assert np.linalg.norm(iso.force - truth.force) <= 0.05 * np.linalg.norm(truth.force) + 0.5, iso.force
