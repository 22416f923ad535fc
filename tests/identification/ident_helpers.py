"""Helpers of the identification tests: models and (slow) simulator experiments, cached."""
from __future__ import annotations

import numpy as np

from arm_description import urdf_path
from arm_description.model import ArmModel

_CACHE: dict = {}


def model_of(robot: str) -> ArmModel:
    return ArmModel.from_urdf(urdf_path(robot))


def inertial_data(friction: bool):
    """The thesis inertial experiment on the simulator (cached per friction setting)."""
    key = ("inertial", friction)
    if key not in _CACHE:
        from experiments.ident_thesis import inertial_experiment

        _CACHE[key] = inertial_experiment(friction=friction)
    return _CACHE[key]


def rel(a, b) -> float:
    a, b = np.asarray(a, float), np.asarray(b, float)
    return float(np.abs(a - b).max() / max(np.abs(b).max(), 1e-300))
