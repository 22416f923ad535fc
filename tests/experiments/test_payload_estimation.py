"""Experiment payload-estimation on the simulator (arm_sim's ArmSimulator, sensor noise 0.5 N / 0.05 N·m,
seeded): at rest mass within 1 % and COM within 5 mm, in motion mass within 5 % (issue 14), PUMA and
Titan II; the committed payload file titan-payload accepts is what the estimation gives."""
from __future__ import annotations

import numpy as np
import pytest
import yaml

from experiments.paths import config_root
from experiments.payload_estimation import LOAD, POSES, motion_estimate, poses, rest_estimate, titan_payload

ROOT = config_root()


@pytest.mark.slow
@pytest.mark.parametrize("robot", ["puma550", "titan2"])
def test_on_the_simulator(robot):
    from arm_description import urdf_path
    from arm_description.model import ArmModel

    Q = poses(ArmModel.from_urdf(urdf_path(robot)), POSES, 1)
    est, _ = rest_estimate(robot, ROOT, 1, Q)
    assert abs(est.mass - LOAD[robot]) / LOAD[robot] < 0.01, est.mass
    assert np.linalg.norm(est.com) < 0.005, est.com  # the simulator's load sits at tool0's origin
    moving, speed = motion_estimate(robot, ROOT, 1)
    assert speed > np.radians(30.0)  # a real motion (peak joint speed)
    assert abs(moving.mass - LOAD[robot]) / LOAD[robot] < 0.05, moving.mass


@pytest.mark.slow
def test_committed_payload_file_is_the_estimate():
    committed = yaml.safe_load((ROOT / "config" / "payloads" / "titan2.yaml").read_text())
    fresh = titan_payload(ROOT, 1)
    assert committed == fresh, "regenerate: python -m experiments.payload_estimation --write-payload ..."
