"""The compliant reaction on the simulator (arm_sim's ArmSimulator, full physics): the PUMA's joint 1
swings its arm into a placed obstacle under the joint_controller's PD laws (their default gains,
gravity feed-forward) while the contact estimator watches the base sensor (the twin's identified
parameters and band, the issue's sensor noise). On detection the controller gets the parameters the
contact_estimator node sets over SetParameters (``contact_sensing.config.compliant_parameters``,
applied as the joint_controller node applies a parameter change: ``joint_configs`` then
``configure``): zero stiffness, gravity compensation. Without a reaction the PD law keeps pushing
its arm into the obstacle; compliant, the contact force peaks and dies out."""
from __future__ import annotations

import numpy as np
import pytest

from arm_sim.config import offline_config
from arm_sim.simulator import ArmSimulator
from contact_sensing.config import compliant_parameters
from contact_sensing.estimator import ContactConfig, ContactEstimator
from contact_sensing.residual import ResidualModel
from experiments import contact_twin as ct
from experiments.contact_twin import smootherstep
from joint_controllers.config import base_params, joint_configs, robot_params
from joint_controllers.laws import ArmController

Q0 = [-3.1416, 0.0, -1.5708, 0.0, 0.0]
SWING = 0.35  # rad of joint 1 over 1.5 s (peak 23 deg/s), smooth start
DURATION = 3.0


RADIUS = 0.2  # m: a wall-like obstacle the arm cannot slide past


def _obstacle(model) -> list:
    """The centre of a sphere whose surface tool0 meets head-on after 0.2 rad of the swing (the centre
    on the tool's direction of motion there, z x p for joint 1 about z)."""
    q = np.array(Q0)
    q[0] += 0.2
    p = np.asarray(model.frame_placement(q, "tool0").translation, float)
    tangent = np.cross([0.0, 0.0, 1.0], p)
    tangent /= np.linalg.norm(tangent)
    return [float(x) for x in p + RADIUS * tangent]


def _run(tmp_path, reaction: str) -> dict:
    _, model = offline_config("config/puma550.yaml")
    contacts = tmp_path / f"obstacle_{reaction}.yaml"
    contacts.write_text(f"obstacles:\n  - {{centre: {_obstacle(model)}, radius: {RADIUS}, stiffness: 20000, damping: 50}}\n")
    cfg, model = offline_config("config/puma550.yaml", contacts_file=str(contacts), initial_positions=Q0, seed=4,
                                **{"sensor.noise_sigma": list(ct.NOISE)})
    sim = ArmSimulator(cfg)
    r = ct.rig("puma550")
    est = ContactEstimator(ResidualModel(r.ident, r.band, r.filter, r.calibration, tare=ct.TARE, matched=r.matched),
                           r.geometry, ContactConfig(reaction=reaction, guard=ct.guard(r)))
    values = {p.name: p.default for p in base_params() + robot_params(model, cfg.control_period, cfg.command_delay)}
    controller = ArmController(joint_configs(values, model))
    q0 = np.array(Q0)
    T = cfg.control_period
    s = sim.sample
    force, detected, reacted = [], None, None
    try:
        for k in range(int(DURATION / T)):
            state = est.update(s.time, s.position, s.wrench)
            if state.detected and detected is None:
                detected = k
            if state.stop:  # the node's SetParameters on the controller, as its _on_change applies it
                reacted = k
                values.update(compliant_parameters(model.joint_names, 0.0))
                for i, c in enumerate(joint_configs(values, model)):
                    controller.configure(i, c)
            x = (s.time - 0.3) / 1.5
            qd, qd_dot = q0.copy(), np.zeros(5)
            qd[0] += SWING * smootherstep(x)
            qd_dot[0] = SWING * 30.0 * x * x * (1 - x) ** 2 / 1.5 if 0 < x < 1 else 0.0
            out = controller.update(s.position, s.velocity, qd, qd_dot, tau_ff=model.gravity_torque(s.position))
            force.append(sum(float(np.linalg.norm(c.force)) for c in s.external))
            s = sim.advance(np.array([o.command for o in out]))
    finally:
        sim.close()
    force = np.array(force)
    touch = int(np.flatnonzero(force > 0)[0]) if np.any(force > 0) else None
    return {"force": force, "touch": touch, "detected": detected, "reacted": reacted, "T": T}


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("reaction")
    return {reaction: _run(tmp, reaction) for reaction in ("none", "compliant")}


@pytest.mark.slow
def test_compliant_reaction_yields_to_the_obstacle(runs):
    none, comp = runs["none"], runs["compliant"]
    assert none["touch"] is not None and comp["touch"] == none["touch"], "the arm reaches the obstacle"
    assert comp["detected"] is not None and comp["detected"] >= comp["touch"], "no alarm before the contact"
    assert comp["reacted"] == comp["detected"], "the reaction on the detecting sample"
    latency = comp["detected"] - comp["touch"]
    peak_none, peak_comp = none["force"].max(), comp["force"].max()
    final_none, final_comp = none["force"][-1], comp["force"][-1]
    last = int(np.flatnonzero(comp["force"] > 0)[-1])
    released = (last - comp["detected"]) * comp["T"]
    print(f"obstacle: detected {latency} periods after the first touch; peak contact force {peak_comp:.1f} N "
          f"compliant vs {peak_none:.1f} N without reaction; compliant, the contact ends {released:.3f} s after the "
          f"detection; at the end {final_comp:.1f} N vs {final_none:.1f} N")
    assert latency <= 3
    # the impact's peak is the arm's momentum against the obstacle's spring (it comes 2 periods after the
    # touch, before any command can act): the reaction lowers it only a little ...
    assert peak_comp <= peak_none
    # ... but without it the PD law keeps pushing toward its desired position; compliant, the push
    # stops and the arm is let go within a fraction of a second (the obstacle's rebound)
    assert final_comp < 1.0 < final_none
    assert released < 0.25
