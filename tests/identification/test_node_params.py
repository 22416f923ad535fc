"""The identification node's parameters (pure, no ROS): the joint box and axes checks, with the reason."""
from __future__ import annotations

import numpy as np
import pytest


def test_joint_box_checks(puma):
    from identification.node_params import SetupError, joint_box
    from identification.pipeline import OptionError, parse_axes

    values = {"mass.joints": ["joint_1", "joint_2"], "mass.held_joints": ["joint_4"],
              "mass.lower": [-1.0, -0.5], "mass.upper": [1.0, 0.5], "mass.held_positions": [0.2]}
    idx, lo, hi, held = joint_box(puma, "mass", values)
    assert idx == [0, 1] and held == {3: 0.2} and np.allclose(lo, [-1, -0.5]) and np.allclose(hi, [1, 0.5])
    bad = [({"mass.upper": [1.0, 3.0]}, "mass.upper[1] = 3 rad (171.89 deg) for joint_2 is outside its URDF limits"),
           ({"mass.lower": [1.0, -0.5]}, "mass.lower[0] = 1 must be below mass.upper[0] = 1"),
           ({"mass.lower": [-1.0]}, "one value per mass.joints"),
           ({"mass.held_joints": ["wrist"]}, "mass.held_joints: unknown joint(s) ['wrist']"),
           ({"mass.joints": ["joint_1", "joint_1"]}, "names a joint twice"),
           ({"mass.held_positions": [5.0]}, "mass.held_positions[0] = 5 rad")]
    for change, reason in bad:
        with pytest.raises(SetupError) as err:
            joint_box(puma, "mass", {**values, **change})
        assert reason in str(err.value)
    assert parse_axes("all") is None and parse_axes("moments") == ("mx", "my")
    assert parse_axes("MX, fz") == ("mx", "fz")
    with pytest.raises(OptionError, match="mass.axes"):
        parse_axes("mx,zz", "mass.axes")
