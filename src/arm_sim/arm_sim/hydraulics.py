"""Servo-valve model of a hydraulic joint actuator (the Titan II, thesis chapter 2.5).

The commanded torque passes a dead band (valve overlap: commands smaller than ``dead_band`` produce
no flow), then a first-order lag of time constant ``time_constant`` (valve spool and fluid
compliance). Values are documented in config/titan2.yaml.

``flow_pressure_damping`` (B_v, N·m·s/rad per joint, default 0 = off): the servovalve's pressure-flow
characteristic, linearised about the valve's null (Merritt 1967, ch. 5-6: load flow
Q_L = K_q x_v - K_c P_L; a motor of displacement D_m turning at qdot takes Q_L = D_m qdot + (V/4 beta) dP_L/dt).
With the torque D_m P_L this is, per joint,

    T d(tau)/dt = u_db - B_v qdot - tau,        B_v = D_m^2 / K_c,

u_db the command past the dead band (the stall torque the spool opening asks for), T the lag's time
constant (fluid compliance). The actuator torque falls with the joint's velocity: at a steady speed the
valve delivers u_db - B_v qdot, a damping that acts through the valve (so it is measured by a base sensor,
like the joint's friction, but lagged like the valve's torque). B_v = 0 is the lagged torque source of
before, digit for digit.
The velocity is the joint's at the start of each physics step (explicit): the loop it closes through the
lag, s^2 + s/T + B_v/(T I) = 0 for a joint of inertia I, must stay well inside the physics rate
(sqrt(B_v/(T I)) * dt << 1; the Titan's joint 3, I = 18.9 kg·m², B_v = 4000 N·m·s/rad, T = 30 ms, dt = 1 ms:
0.08), so B_v on a light wrist joint of the Titan needs a finer physics step.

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
    flow_pressure_damping: np.ndarray | None = None  # N·m·s/rad, B_v per joint (module docstring); None = 0
    torque: np.ndarray = field(init=False)  # N·m, the actuator torque now

    def __post_init__(self):
        self.dead_band = np.asarray(self.dead_band, dtype=float)
        self.time_constant = np.asarray(self.time_constant, dtype=float)
        self.torque = np.zeros_like(self.dead_band)
        b = np.zeros_like(self.dead_band) if self.flow_pressure_damping is None else self.flow_pressure_damping
        self.flow_pressure_damping = np.broadcast_to(np.asarray(b, dtype=float), self.dead_band.shape).copy()

    @property
    def damped(self) -> bool:
        """Whether the pressure-flow damping is on for any joint (the step then needs the joint velocity)."""
        return bool(np.any(self.flow_pressure_damping))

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

    def step(self, command: np.ndarray, dt: float, velocity: np.ndarray | None = None) -> np.ndarray:
        """Advance by dt under ``command``; returns the actuator torque for this step. ``velocity`` (rad/s,
        the joints' at the start of the step) enters only with ``flow_pressure_damping`` (module docstring)."""
        past_band = np.sign(command) * np.maximum(np.abs(command) - self.dead_band, 0.0)
        if velocity is not None and self.damped:
            past_band = past_band - self.flow_pressure_damping * velocity
        self.torque = self.torque + self._alpha(dt) * (past_band - self.torque)
        return self.torque
