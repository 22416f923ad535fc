"""Servo-valve model of a hydraulic joint actuator (the Titan II, thesis chapter 2.5).

The commanded torque passes a dead band (valve overlap: commands smaller than ``dead_band`` produce
no flow), then a first-order lag of time constant ``time_constant`` (valve spool and fluid
compliance). Values are documented in config/titan2.yaml.

``preload``: at a reset the valve already delivers the torque that holds the arm at rest (its gravity
torque), and the commands waiting out the computation delay are the ones that produce it: the arm
starts held by a running controller, as on a real arm whose control is on before a motion starts.
Without it the valve starts from zero torque and an arm heavier than its joints' stiction sags under
gravity for the first valve time constants (config/titan2_calibrated.yaml uses it; see there).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass
class ServoValve:
    """Dead band then first-order lag between the commanded and the actuator torque, per joint."""
    dead_band: np.ndarray  # N·m, per joint
    time_constant: np.ndarray  # s, per joint (0 = no lag)
    preload: bool = False  # start each run holding the arm at rest (module docstring)
    torque: np.ndarray = field(init=False)  # N·m, the actuator torque now

    def __post_init__(self):
        self.dead_band = np.asarray(self.dead_band, dtype=float)
        self.time_constant = np.asarray(self.time_constant, dtype=float)
        self.torque = np.zeros_like(self.dead_band)

    def reset(self, holding: np.ndarray | None = None) -> None:
        """Zero torque, or ``holding`` (N·m, the torque that holds the arm at rest) with ``preload``."""
        self.torque[:] = 0.0 if holding is None or not self.preload else holding

    def command_for(self, torque: np.ndarray) -> np.ndarray:
        """The command whose steady output is ``torque``: the dead band added on its side."""
        torque = np.asarray(torque, dtype=float)
        return torque + np.sign(torque) * self.dead_band

    def _alpha(self, dt: float) -> np.ndarray:
        """The lag's exact one-step gain 1 - exp(-dt / tc) (1 where tc = 0), kept while dt and the
        time constants stay the same (they are set per run, the step is taken 1000 times a second)."""
        key = (dt, self.time_constant.tobytes())
        if getattr(self, "_alpha_key", None) != key:
            tc = self.time_constant
            self._alpha_value = np.where(tc > 0, 1.0 - np.exp(-dt / np.where(tc > 0, tc, 1.0)), 1.0)
            self._alpha_key = key
        return self._alpha_value

    def step(self, command: np.ndarray, dt: float) -> np.ndarray:
        """Advance by dt under ``command``; returns the actuator torque for this step."""
        past_band = np.sign(command) * np.maximum(np.abs(command) - self.dead_band, 0.0)
        self.torque = self.torque + self._alpha(dt) * (past_band - self.torque)
        return self.torque
