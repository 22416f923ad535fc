"""The experiment catalog runs what the gains were tuned for: for every experiment of
experiments.tuning, each `basesense experiment` that loads its gains file runs arm_sim with the
tuning's simulator overrides, offers every tuned candidate with the law, outer loop and gains the
tuning gave it, and (the first experiment using the file) runs the tuning's own motion for the
tuning's comparison length."""
from dataclasses import fields
from pathlib import Path

import numpy as np
import pytest

from experiments.catalog import CATALOG
from basesense_ros.param_spec import flatten
from joint_controllers.config import base_params, trajectory_spec
from experiments.paths import config_root
from experiments.tuning import EXPERIMENTS, load_gains, sections

ROOT = config_root()

def _case(tuning_name: str, name: str):
    missing = not (ROOT / CATALOG[name].gains_file).exists()
    return pytest.param(tuning_name, name, marks=pytest.mark.xfail(
        missing, strict=True, reason=f"{CATALOG[name].gains_file} not committed yet (tuning still running)"))


CASES = [_case(t, c) for t, e in EXPERIMENTS.items() for c in e.used_by]


@pytest.mark.parametrize("tuning_name,name", CASES)
def test_catalog_matches_the_tuning(tuning_name, name):
    tuned, exp = EXPERIMENTS[tuning_name], CATALOG[name]
    assert exp.robot == tuned.robot
    assert Path(exp.gains_file).stem == tuned.stem, "the catalog loads the file this tuning writes"
    assert (exp.sim_file or f"config/{exp.robot}.yaml") == tuned.sim_params, "the arm_sim file the gains were tuned on"
    for key, value in tuned.sim_overrides:
        assert exp.sim.get(key) == value, f"{name}: arm_sim {key} differs from the tuning's"
    where = sections(tuned)
    for cand in tuned.candidates:
        assert cand.name in exp.controllers, f"{name} does not run the tuned candidate {cand.name}"
        plan = exp.plan(cand.name, exp.robot, 1, ROOT)
        # the node's parameter values (defaults + the plan; the twin and DDS runs validate them)
        values = {p.name: p.default for p in base_params()} | flatten(plan.params["joint_controller"])
        gains_doc = flatten(load_gains(str(ROOT / exp.gains_file), where[cand.name]))
        for joint in tuned.joints:
            assert values[f"controller.{joint}"] == cand.law
            if cand.law == "torque":
                assert values[f"outer_loop.{joint}"] == cand.outer
            if cand.gain:  # the gain of this candidate's section, not another candidate's
                key = f"gains.{joint}.{cand.gain}"
                assert values[key] == gains_doc[key] and values[key] > 0.0
            for key, value in cand.fixed:
                assert values[f"gains.{joint}.{key}"] == value
        for key, value in tuned.sim_overrides:
            assert plan.params["arm_sim"][key] == value
    if name == tuned.used_by[0]:
        assert exp.duration == pytest.approx(tuned.eval_duration)
        spec = trajectory_spec(values)
        for f in fields(spec):
            a, b = getattr(spec, f.name), getattr(tuned.motion, f.name)
            if f.name in ("amplitude", "speed", "frequency", "offset"):
                assert np.allclose(a, b, rtol=1e-5), (f.name, a, b)
            elif isinstance(b, float):
                assert a == pytest.approx(b, rel=1e-5), f.name
            else:
                assert a == b, f.name
