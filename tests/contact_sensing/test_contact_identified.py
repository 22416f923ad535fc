"""The identified parameters contact sensing's twin runs on (experiments.contact_ident): the committed
files are what ``basesense identify inertial`` makes of the simulator's excitation run, and they are
identified, not the URDF's (true) values."""
from __future__ import annotations

import numpy as np
import pytest
import yaml

from arm_description import urdf_path
from arm_description.model import ArmModel
from experiments import contact_ident as ci
from experiments import contact_twin as ct


def _wrench_errors(robot):
    """RMS over random states of (identified prediction + identified offset) - true base wrench, and
    the largest relative difference of the identified links' masses from the URDF's."""
    true, ident, calibration = ct.models(robot)
    rng = np.random.default_rng(0)
    q0 = np.array(ct.ROBOTS[robot]["q0"])
    err = []
    for _ in range(100):
        q, v, a = q0 + rng.uniform(-0.6, 0.6, q0.size), rng.uniform(-1, 1, q0.size), rng.uniform(-3, 3, q0.size)
        err.append(ident.base_wrench(q, v, a) + calibration.offset - true.base_wrench(q, v, a))
    return np.sqrt(np.mean(np.square(err), axis=0))


@pytest.mark.parametrize("robot", ["puma550", "titan2"])
def test_committed_parameters_are_identified_not_true(robot):
    doc = yaml.safe_load(ci.parameters_path(robot).read_text())
    assert doc["kind"] == "inertial" and doc["robot"]["name"] == robot
    assert sorted(doc["data"]["moving_joints"]) == sorted(ArmModel.from_urdf(urdf_path(robot)).joint_names)
    rms = _wrench_errors(robot)
    # not the truth: a real fit on noisy, quantized data leaves an error on every force axis ...
    assert np.all(rms[:3] > 1e-4), rms
    # ... of the size the band's model term covers (PUMA: 0.1 N / N·m; Titan, 1.5e-3 rad encoders on a
    # 60 kg arm: 3 N, 3 N·m; the twin's fitted bands are 0.36-0.38 N·m and 1.3-17 N / N·m)
    bound = {"puma550": 0.1, "titan2": 3.0}[robot]
    assert np.all(rms <= bound), rms


@pytest.mark.slow
def test_puma_parameters_are_reproduced_by_the_identification(tmp_path):
    """The identification run again (about 28 s): the committed PUMA file's base parameters."""
    ci.identify("puma550", tmp_path / "p.yaml")
    fresh = yaml.safe_load((tmp_path / "p.yaml").read_text())
    committed = yaml.safe_load(ci.parameters_path("puma550").read_text())
    a = np.array([p["value"] for p in fresh["base_parameters"]])
    b = np.array([p["value"] for p in committed["base_parameters"]])
    assert [p["name"] for p in fresh["base_parameters"]] == [p["name"] for p in committed["base_parameters"]]
    assert np.abs(a - b).max() <= 1e-6 * np.abs(b).max()
