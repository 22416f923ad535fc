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

The controllers' safety supervisor (:mod:`joint_controllers.supervisor`, ``SessionConfig.supervisor``)
guards every sample, the tare phase included: the torque estimate and the base wrench of the sample
(``missing`` when they never came, ``invalid`` when ft_estimator marked the estimate NaN or the wrench
fails ft_estimator's plausibility checks, :mod:`ft_estimator.plausibility`), the sample's age, the joints' limits, the effort
saturation of every joint and the held joints' position error. The force task has no law that keeps a
force without its sensors, so both ``degraded`` and ``stopped`` take the task joints off the force law:
``stop_mode = hold`` holds them where the stop began (PD on their hold gains + gravity feed-forward,
IEC 60204-1 category 2), ``zero`` holds them ``zero_after`` s and then ramps their effort to zero (category
1). The other joints keep their hold. A stop of the contact supervisor (:mod:`force_control.safety`:
force limit, contact lost, no contact) is reported through it too (trigger ``force``), so every stop is
on the node's ``~/safety_state``; the task joints then get that supervisor's own stop action
(``safety.stop_action``: feed-forward only or the last command).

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
from ft_estimator.plausibility import Plausibility, PlausibilityConfig
from joint_controllers.supervisor import (EST_INVALID, EST_OK, EST_UNUSED, RUNNING, SampleCheck, Supervisor,
                                          SupervisorConfig)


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
    supervisor: SupervisorConfig | None = None  # the safety supervisor (module docstring); None = none
    #: the contact estimate's wrench plausibility (ft_estimator's checks, :mod:`ft_estimator.plausibility`;
    #: None = their defaults); supervised sessions only
    plausibility: PlausibilityConfig | None = None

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
    safety: str = RUNNING  # the safety supervisor's state after this sample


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
        #: the task joints' hold while the force task is off (degraded / stopped)
        self.stop_holds = {j: JointController(JointConfig("pd", Gains(kp=kp, kd=kd), config.period,
                                                          float(config.effort_limits[j]), name=model.joint_names[j]))
                           for j, (kp, kd) in enumerate(config.hold_gains) if j in self.task_joints}
        self.guard = None if config.supervisor is None else Supervisor(
            config.supervisor, model.joint_names, [j.lower for j in model.joints], [j.upper for j in model.joints])
        #: the contact estimate's wrench plausibility, ft_estimator's checks (:mod:`ft_estimator.plausibility`)
        #: with ``config.plausibility`` (None: their defaults): an implausible wrench is invalid, never used
        #: by the force law nor the tare. Supervised sessions only (the unsupervised laws take the caller's
        #: inputs). :meth:`set_plausibility` changes its limits.
        self.plausibility = None if self.guard is None else Plausibility(model, config.plausibility)
        self.reset()

    def reset(self) -> None:
        """Back to the first sample (a time-source restart): tare again."""
        self.k = 0
        self.hold_at = None if self.config.hold_positions is None else np.asarray(self.config.hold_positions, float)
        self.tare = TareWindow(self.tare_samples)
        for hc in self.holds.values():
            hc.reset()
        self.started = False
        self._last_task: np.ndarray | None = None  # N·m, the task joints' last force-law command
        self._stop_at: np.ndarray | None = None  # rad, where the task joints are held while off
        self._stop_t = 0.0
        if self.guard is not None:
            self.guard.reset()
        if self.plausibility is not None:
            self.plausibility.reset()
        self.implausible = 0  #: wrenches the plausibility checks rejected since the start (or reset)
        self.implausible_verdict = None  #: the failed verdict of the last one (ft_estimator.plausibility.Verdict)

    @property
    def needs_inputs(self) -> bool:
        """Whether a sample waits for its wrench and estimate: not while the force task is off."""
        return self.guard is None or self.guard.state == RUNNING

    @property
    def schedule(self):
        """The current desired-force schedule f_des(t) (with ``.rate(t)``)."""
        return self.config.schedule

    def set_schedule(self, schedule) -> None:
        """Change f_des(t) from the next sample (the task time keeps running)."""
        self.config = _replace(self.config, schedule=schedule)

    def set_plausibility(self, config: PlausibilityConfig) -> None:
        """New plausibility limits from the next sample (validated: ValueError with the reason); the rate
        reference and the frozen check's count are kept."""
        if self.plausibility is not None:
            self.plausibility.configure(config)
        self.config = _replace(self.config, plausibility=config)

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

    def step(self, q, qdot, wrench, tau_est, inputs: str = EST_OK, now: float | None = None,
             age: float = 0.0) -> SessionOutput:
        """One sample: positions q (rad) and velocities qdot (rad/s), all joints in URDF order; the raw
        base wrench (N, N·m, sensor frame) for the contact estimate; tau_est (N·m, all joints) the
        base-sensor torque estimate (ft_estimator tare mode with remove_gravity). For the supervisor:
        ``inputs`` the state of this sample's wrench and estimate (EST_OK, EST_MISSING: one never came,
        EST_INVALID: marked invalid), ``now`` its time (s; default the session time k·T) and ``age`` (s)."""
        q = np.asarray(q, dtype=float)
        qdot = np.asarray(qdot, dtype=float)
        wrench = np.asarray(wrench, dtype=float)
        n = q.size
        if self.hold_at is None:
            self.hold_at = q.copy()
        g = self.model.gravity_torque(q) if self.config.gravity_feedforward else np.zeros(n)
        k, pre = self.k, self.tare_samples
        now = k * self.config.period if now is None else now
        if inputs == EST_OK and self.plausibility is not None:
            result = self.plausibility.update(now, q, wrench)
            if not result.ok:
                inputs = EST_INVALID
                self.implausible += 1
                self.implausible_verdict = result.failed
        if self.guard is not None:
            st = self.guard.before(SampleCheck(now, inputs if self.needs_inputs else EST_UNUSED, age, q))
            if st.state != RUNNING and not (st.trigger == "force" and self.cycle.supervisor is not None
                                            and self.cycle.supervisor.stopped):
                return self._off(k, q, qdot, g, now)
            # a stop of the contact supervisor: its own stop action (force_control.safety) goes on
        elif inputs != EST_OK:  # unsupervised: the last good inputs are the caller's to give
            inputs = EST_OK
        self.k += 1
        if inputs == EST_OK:  # a bad wrench never enters the tare
            self.tare.add(k, q, wrench)
        u = np.zeros(n)
        for i, hc in self.holds.items():
            u[i] = hc.update(q[i], qdot[i], self.hold_at[i], 0.0, tau_ff=g[i]).command
        nt = len(self.task_joints)
        if k < pre:
            u[self.task_joints] = g[self.task_joints]
            return self._checked(SessionOutput(u, "tare", (k - pre) * self.config.period, math.nan, math.nan,
                                               np.full(nt, math.nan), False, "", np.zeros(nt, dtype=bool)), q, now)
        if k == pre:
            self.cycle.start(self.tare.position, self.tare.wrench)
            self.started = True
        t = (k - pre) * self.config.period
        f_des = float(self.schedule(t))
        if inputs != EST_OK:  # not used: the force law waits one sample (its state as it was)
            u[self.task_joints] = g[self.task_joints] if self._last_task is None else self._last_task
            return self._checked(SessionOutput(u, "force", t, f_des, math.nan, np.full(nt, math.nan), False, "",
                                               np.zeros(nt, dtype=bool)), q, now)
        out = self.cycle.step(t, q, qdot, wrench, np.asarray(tau_est, dtype=float), f_des, g,
                              float(self.schedule.rate(t)))
        u[self.task_joints] = out.command
        self._last_task = np.array(out.command, dtype=float)
        if out.stopped and self.guard is not None:
            self.guard.fault(now, "force", "stop", f"force task stopped: {out.reason}")
        return self._checked(SessionOutput(u, "force", t, f_des, out.f_meas, out.tau_des, out.stopped, out.reason,
                                           out.limited), q, now)

    def _checked(self, out: SessionOutput, q, now: float) -> SessionOutput:
        """The supervisor's output checks (saturation of every joint, the held joints' error)."""
        if self.guard is None:
            return out
        lim = np.asarray(self.config.effort_limits, dtype=float)
        sat = np.abs(out.command) >= lim * (1 - 1e-9)
        err = np.zeros(q.size)
        held = list(self.holds)
        err[held] = self.hold_at[held] - q[held]
        st = self.guard.check_outputs(now, sat, err)
        return replace(out, safety=st.state)

    def _off(self, k: int, q, qdot, g, now: float) -> SessionOutput:
        """The force task off (degraded or stopped): task joints held where this began (or a zero stop),
        the others held as always."""
        self.k += 1
        cfg = self.guard.config
        if self._stop_at is None:
            self._stop_at, self._stop_t = q.copy(), now
            for hc in self.stop_holds.values():
                hc.reset()
        u = np.zeros(q.size)
        for i, hc in self.holds.items():
            u[i] = hc.update(q[i], qdot[i], self.hold_at[i], 0.0, tau_ff=g[i]).command
        for i, hc in self.stop_holds.items():
            u[i] = hc.update(q[i], qdot[i], self._stop_at[i], 0.0, tau_ff=g[i]).command
        if cfg.stop_mode == "zero" and now >= self._stop_t + cfg.zero_after:
            r = 1.0 - (now - self._stop_t - cfg.zero_after) / cfg.transfer_time if cfg.transfer_time > 0 else 0.0
            u[self.task_joints] *= r if r > 1e-9 else 0.0
        nt = len(self.task_joints)
        pre = self.tare_samples
        phase = "force" if k >= pre else "tare"
        st = self.guard.status
        out = SessionOutput(u, phase, (k - pre) * self.config.period, math.nan, math.nan, np.full(nt, math.nan),
                            True, st.reason, np.zeros(nt, dtype=bool))
        return self._checked(out, q, now)


def replace(out, **changes):
    from dataclasses import replace as _r
    return _r(out, **changes)


def _replace(config: SessionConfig, **changes) -> SessionConfig:
    from dataclasses import replace
    return replace(config, **changes)


__all__ = ["SessionConfig", "SessionOutput", "ForceSession"]
