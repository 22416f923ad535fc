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
    assert set(worst) == {"range", "rate", "model", "torque"}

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
