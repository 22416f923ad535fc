"""What the force_controller node does with one sample, no ROS: the tare phase, the F_des schedule,
one :class:`~force_control.cycle.ForceCycle` period on the task joints and the hold of the
other joints. The node (:mod:`force_control.node`) only pairs the topics and publishes.

The offline bench (:func:`experiments.force_bench.run`) runs this same session sample by sample, so
a lockstep run over DDS and an offline run of the same law are the same computation:

- samples k = 0 .. P−1 (P = round(tare_time / T)): the *tare phase*. The task joints get their
  feed-forward (gravity) torque only, the other joints PD + gravity feed-forward on their hold
  positions. The wrench and the positions of samples P/2+1 .. P are averaged (the tare: the arm at
  rest touching the surface with zero force; thesis ch. 2.2.3 and "beginning in contact", ch. 3.4.2).
- sample P: ``ForceCycle.start(mean q, mean wrench)`` (tares the contact estimate of eq 3.3,
  linearises the implicit setpoint of eqs 3.9-3.12), then from sample P on, with task time
  t = (k − P)·T: f_des = schedule(t), ``ForceCycle.step`` (contact estimate -> force law of eqs
  3.6-3.8 / implicit / explicit -> safety supervisor), the other joints still held.

The torque estimate tau_est is the caller's (over DDS: ft_estimator's ``estimated_joint_torque`` in
``tare`` mode with ``remove_gravity``, eqs 2.10-2.11, tared on its first sample).

Schedules of f_des (N, from the end of the tare): :mod:`force_control.schedules`, e.g.
:class:`~force_control.schedules.StaircaseSchedule` (the resolution ladders of
:mod:`experiments.force_measures`, one per size, back to back in one run).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from force_control.contact import ContactEstimatorConfig
from force_control.cycle import ForceCycle
from force_control.laws import ForceTask
from force_control.safety import SafetyLimits
from joint_controllers.laws import Gains, JointConfig, JointController


class TareWindow:
    """The tare of the force task (thesis ch. 2.2.3, "beginning in contact" ch. 3.4.2): the mean
    wrench and joint positions over samples P/2+1 .. P of a tare phase of P samples (the second half,
    after the start transient; a real tare averages the sensor)."""

    def __init__(self, tare_samples: int):
        self.tare_samples = int(tare_samples)
        self.wrenches: list[np.ndarray] = []
        self.positions: list[np.ndarray] = []

    def add(self, k: int, q, wrench) -> None:
        """Offer sample k (0-based) of the session; kept when it lies in the averaging window."""
        if self.tare_samples // 2 < k <= self.tare_samples:
            self.wrenches.append(np.array(wrench, dtype=float))
            self.positions.append(np.array(q, dtype=float))

    @property
    def wrench(self) -> np.ndarray:
        """N, N·m: the mean wrench of the window."""
        return np.mean(self.wrenches, axis=0)

    @property
    def position(self) -> np.ndarray:
        """rad: the mean joint positions of the window."""
        return np.mean(self.positions, axis=0)


@dataclass(frozen=True)
class SessionConfig:
    """Everything one force task needs (the force_controller node builds it from its parameters,
    :func:`force_control.config.session_config`); forces N, torques N·m, positions rad, times s."""

    law: str  # a name of force_control.cycle.FORCE_LAWS
    gains: dict  # the law's gains (force_control.cycle.make_law keys)
    task: ForceTask
    effort_limits: tuple[float, ...]  # N·m, all n joints (URDF order)
    period: float  # s
    schedule: object  # f_des(t) with .rate(t)
    hold_gains: tuple[tuple[float, float], ...]  # (kp, kd) of every joint (the task joints' are unused)
    hold_positions: tuple[float, ...] | None = None  # rad; None = the first sample's positions
    tare_time: float = 1.0  # s
    contact: ContactEstimatorConfig | None = None
    limits: SafetyLimits | None = None
    k_env: float | None = None  # N/m, implicit laws' stiffness estimate
    outer: tuple[float, float] | None = None  # (kp, kd) default of the implicit laws
    gravity_feedforward: bool = True

    def __post_init__(self):
        if self.tare_time < 2 * self.period:
            raise ValueError(f"tare_time must be at least two control periods, got {self.tare_time} s")


@dataclass(frozen=True)
class SessionOutput:
    """What one sample gives: the command of every joint and the state of the force task."""

    command: np.ndarray  # N·m, all n joints (URDF order)
    phase: str  # "tare" or "force"
    t: float  # s since the end of the tare (negative during the tare)
    f_des: float  # N (NaN during the tare)
    f_meas: float  # N, base-sensor contact estimate along the normal (NaN during the tare)
    tau_des: np.ndarray  # N·m, task joints (NaN during the tare)
    stopped: bool
    reason: str
    limited: np.ndarray  # bool, task joints


class ForceSession:
    """Per-sample force task (module docstring). ``step`` once per joint_states sample.

    ``cycle``: a ready :class:`~force_control.cycle.ForceCycle` to run instead of the one
    ``config.law`` / ``config.gains`` describe (a custom law under test)."""

    def __init__(self, model, config: SessionConfig, cycle: ForceCycle | None = None):
        self.model = model
        self.config = config
        n = model.nq
        if len(config.effort_limits) != n or len(config.hold_gains) != n:
            raise ValueError(f"effort_limits and hold_gains need {n} values (one per joint)")
        if config.hold_positions is not None and len(config.hold_positions) != n:
            raise ValueError(f"hold_positions needs {n} values, got {len(config.hold_positions)}")
        self.task_joints = list(config.task.joints)
        self.cycle = cycle if cycle is not None else ForceCycle(
            model, config.law, config.gains, config.task, config.effort_limits, config.period,
            contact=config.contact, limits=config.limits, k_env=config.k_env, outer=config.outer)
        self.tare_samples = int(round(config.tare_time / config.period))
        self.holds = {j: JointController(JointConfig("pd", Gains(kp=kp, kd=kd), config.period,
                                                     float(config.effort_limits[j]), name=model.joint_names[j]))
                      for j, (kp, kd) in enumerate(config.hold_gains) if j not in self.task_joints}
        self.reset()

    def reset(self) -> None:
        """Back to the first sample (a time-source restart): tare again."""
        self.k = 0
        self.hold_at = None if self.config.hold_positions is None else np.asarray(self.config.hold_positions, float)
        self.tare = TareWindow(self.tare_samples)
        for hc in self.holds.values():
            hc.reset()
        self.started = False

    @property
    def schedule(self):
        """The current desired-force schedule f_des(t) (with ``.rate(t)``)."""
        return self.config.schedule

    def set_schedule(self, schedule) -> None:
        """Change f_des(t) from the next sample (the task time keeps running)."""
        self.config = _replace(self.config, schedule=schedule)

    def set_limits(self, limits: SafetyLimits | None) -> None:
        """New safety limits from the next sample (the supervisor's stop state is kept)."""
        self.config = _replace(self.config, limits=limits)
        if limits is None:
            self.cycle.supervisor = None
        elif self.cycle.supervisor is None:
            from force_control.safety import ContactSupervisor
            self.cycle.supervisor = ContactSupervisor(limits)
        else:
            self.cycle.supervisor.limits = limits

    def step(self, q, qdot, wrench, tau_est) -> SessionOutput:
        """One sample: positions q (rad) and velocities qdot (rad/s), all joints in URDF order; the raw
        base wrench (N, N·m, sensor frame) for the contact estimate; tau_est (N·m, all joints) the
        base-sensor torque estimate (ft_estimator tare mode with remove_gravity)."""
        q = np.asarray(q, dtype=float)
        qdot = np.asarray(qdot, dtype=float)
        wrench = np.asarray(wrench, dtype=float)
        n = q.size
        if self.hold_at is None:
            self.hold_at = q.copy()
        g = self.model.gravity_torque(q) if self.config.gravity_feedforward else np.zeros(n)
        k, pre = self.k, self.tare_samples
        self.k += 1
        self.tare.add(k, q, wrench)
        u = np.zeros(n)
        for i, hc in self.holds.items():
            u[i] = hc.update(q[i], qdot[i], self.hold_at[i], 0.0, tau_ff=g[i]).command
        nt = len(self.task_joints)
        if k < pre:
            u[self.task_joints] = g[self.task_joints]
            return SessionOutput(u, "tare", (k - pre) * self.config.period, math.nan, math.nan,
                                 np.full(nt, math.nan), False, "", np.zeros(nt, dtype=bool))
        if k == pre:
            self.cycle.start(self.tare.position, self.tare.wrench)
            self.started = True
        t = (k - pre) * self.config.period
        f_des = float(self.schedule(t))
        out = self.cycle.step(t, q, qdot, wrench, np.asarray(tau_est, dtype=float), f_des, g,
                              float(self.schedule.rate(t)))
        u[self.task_joints] = out.command
        return SessionOutput(u, "force", t, f_des, out.f_meas, out.tau_des, out.stopped, out.reason, out.limited)


def _replace(config: SessionConfig, **changes) -> SessionConfig:
    from dataclasses import replace
    return replace(config, **changes)


__all__ = ["SessionConfig", "SessionOutput", "ForceSession"]
