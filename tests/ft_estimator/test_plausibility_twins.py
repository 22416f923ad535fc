"""The default plausibility limits never reject a fault-free sample of the catalog's runs: the offline
twins (experiments.twin_catalog, the computation of the lockstep DDS runs) of puma-fine-triangle, a
Titan circle and titan-payload (the 210 N payload, not declared to the checker: the default
allowance covers it), with the sensor noise of the issue's runs (0.5 N / 0.05 N·m). Each sample goes
through Plausibility.update as the node does (the rate reference moves with the plausible samples).
The largest value/limit ratio per check is reported, and a fault on the same samples is caught."""
import numpy as np
import pytest

from arm_description import urdf_path
from arm_description.model import ArmModel
from ft_estimator.plausibility import Plausibility

NOISE = {"sensor.noise_sigma": [0.5, 0.5, 0.5, 0.05, 0.05, 0.05]}
RUNS = [  # (experiment, controller, robot, duration s: titan-payload measures from 10 s)
    ("puma-fine-triangle", "torque", "puma550", 3.0),
    ("titan-circle", "torque_pd", "titan2", 3.0),
    ("titan-payload", "torque_pd_payload", "titan2", 10.5),
]


@pytest.mark.slow
@pytest.mark.parametrize("name, controller, robot, duration", RUNS)
def test_default_limits_pass_every_fault_free_sample(name, controller, robot, duration):
    from experiments.twin_catalog import offline

    check = Plausibility(ArmModel.from_urdf(urdf_path(robot)))
    worst, rejected, samples = {}, [], []

    def observe(k, sample):
        result = check.update(sample.time, sample.position, sample.wrench)
        for v in result.verdicts:
            worst[v.check] = max(worst.get(v.check, 0.0), abs(v.value) / v.limit)
        if not result.ok:
            rejected.append((k, result.failed.message))
        samples.append((sample.time, sample.position.copy(), sample.wrench.copy()))

    offline(name, controller, duration=duration, sim=NOISE, observe=observe)
    print(name, controller, {k: round(v, 3) for k, v in worst.items()})
    assert len(samples) == int(round(duration / (0.008 if robot == "puma550" else 0.007)))
    assert not rejected, rejected[:5]
    assert set(worst) == {"range", "rate", "model", "torque", "frozen"}
    assert worst["frozen"] == pytest.approx(1.0 / (check.frozen_samples - 1)), "a noisy reading never repeats"

    # the same samples with the faults: a 50 N·m step on Mz at the middle is rejected by
    # the rate check on the PUMA; Fz -1e7 N by the range check on every arm
    fresh = Plausibility(check.model)
    mid = len(samples) // 2
    for k, (t, q, w) in enumerate(samples[:mid]):
        assert fresh.update(t, q, w).ok
    t, q, w = samples[mid]
    if robot == "puma550":
        assert fresh.check(t, q, w + np.array([0, 0, 0, 0, 0, 50.0])).failed.check == "rate"
    bad = fresh.check(t, q, w + np.array([0, 0, -1e7, 0, 0, 0])).failed
    assert (bad.check, bad.axis) == ("range", "force.z")


@pytest.mark.slow
def test_the_twin_mirrors_the_node_an_out_of_range_wrench_is_an_invalid_estimate(tmp_path):
    """puma-fine-triangle's torque loop offline with the injector's out-of-range scenario (Fz -1e7 N,
    Mz 1e6 N·m, moved to 0.4-0.6 s): every faulty sample is rejected by the range check (an all-NaN
    estimate, as the node publishes), none other is, and the joint_controller's supervisor sees an
    invalid estimate (its estimate fault) instead of a -1e6 N·m torque."""
    import tempfile
    from pathlib import Path

    import yaml
    from arm_sim.config import offline_config
    from arm_sim.simulator import ArmSimulator
    from experiments import twin
    from experiments.catalog import CATALOG
    from experiments.fault_campaign import FaultySim
    from experiments.paths import config_root
    from experiments.plan import write_params
    from fault_injection import FaultInjector, load_scenario
    from joint_controllers.config import joint_configs, offline_values, supervisor, trajectory_spec
    from joint_controllers.laws import ArmController
    from joint_controllers.trajectories import build

    doc = yaml.safe_load((config_root() / "config" / "faults" / "out_of_range.yaml").read_text())
    for fault in doc["faults"]:
        fault.update(onset=0.4, duration=0.2)
    scenario = tmp_path / "scenario.yaml"
    scenario.write_text(yaml.safe_dump(doc))
    plan = CATALOG["puma-fine-triangle"].plan("torque", "puma550", 1, config_root())
    with tempfile.TemporaryDirectory() as tmp:
        files = write_params(Path(tmp), plan)
        cfg, model = offline_config(str(files["arm_sim"]))
        values, _ = offline_values(str(files["joint_controller"]))
    sim = FaultySim(ArmSimulator(cfg), FaultInjector(load_scenario(scenario)))
    traj = build(trajectory_spec(values), sim.sim.reset(cfg.initial_positions).position, model.joint_names, model)
    rec = twin.run(sim, model, ArmController(joint_configs(values, model)), traj, 1.0,
                   gravity_ff=bool(values["gravity_feedforward"]), supervisor=supervisor(values, model),
                   plausibility=True)
    faulty = np.array([bool(s.active) for s in sim.steps[:len(rec.t)]])
    assert 20 <= faulty.sum() <= 30  # 0.2 s of 8 ms samples
    invalid = np.all(np.isnan(rec.tau_est), axis=1)
    assert rec.implausible == faulty.sum() and np.array_equal(invalid, faulty)
    assert np.isfinite(rec.command).all() and np.abs(rec.tau_est[~invalid]).max() < 200
    assert rec.detections and "estimate" in rec.detections[0][1], rec.detections
