"""The controllers' safety supervisor: a latched state machine around the joint laws (no ROS here).

A controller never acts on an input it cannot trust and never fails silently (issue 11). The
:class:`Supervisor` is stepped once per control period with what the controller node knows about
the sample it answers; :class:`SupervisedArm` applies its state to an
:class:`~joint_controllers.laws.ArmController`. joint_controller, force_controller (its held joints
and, through :class:`Supervisor` alone, its force task) and the offline twins
(:mod:`experiments.twin`, :mod:`experiments.force_bench`) run this same code, so a twin still equals
its lockstep DDS run.

States (the model is IEC 60204-1: ``degraded`` keeps the arm under control on a law that needs no
torque estimate; ``stopped`` is a category 2 stop -- power on, the position held -- or, with
``stop_mode = zero``, a category 1 stop: held for ``zero_after`` s, then the effort ramped to zero
for the actuators' brakes to take over)::

              estimate fault / saturation (reaction degrade)
    running  -------------------------------------------------->  degraded
       |  ^                                                          |  |
       |  +---- ~/rearm, or rearm_window s of plausible inputs ------+  |
       |  +---- ~/rearm -----------------------------------------+      |
       |                                                         |      | saturation again, tracking,
       +-- stale sample / tracking / joint limit / e-stop ---->  stopped  <-- joint limit, stale, e-stop
           (or any trigger whose reaction is stop)              (latched)

Triggers, checked every period (the reason text of each is given; ``{j}`` is a joint name):

=================  ==================================================================  ===========
trigger            condition                                                           default
=================  ==================================================================  ===========
``estimate``       the torque estimate of the sample is missing (never arrived: the    degrade
                   node's ``estimate_timeout``; a dropped or re-stamped wrench) or
                   invalid (every effort NaN: ft_estimator's mark of an implausible
                   wrench; any non-finite value) for ``estimate_periods`` consecutive
                   samples, or invalid on ``invalid_periods`` (1) of them: an
                   implausible reading is the sensor's, never a transport hiccup, and
                   the reading after it can pass the rate check with the fault in it
                   (a +50 N·m offset step: only its first sample is rejected).
                   Reason: ``"estimate missing for 2 periods (since t = ..)"``
                   / ``"estimate invalid for 1 period ..."``.
``stale_sample``   the sample answered is older than ``max_sample_age`` s (realtime:      stop
                   newer samples have arrived while it waited). Reason:
                   ``"sample answered 0.213 s old > max_sample_age 0.1 s"``.
``saturation``     a joint's command at its effort limit on at least a fraction           degrade,
                   ``saturation_fraction`` of the samples of the last                    stop when
                   ``saturation_time`` s (the limit-cycle detector: a bang-bang cycle    degraded
                   between the limits is saturated on about half its samples, so it is
                   caught within ``saturation_time``; a steady saturation after
                   fraction·time s). Reason: ``"{j} saturated on 17 of the last 50
                   periods (limit cycle?)"``.
``tracking``       a joint's |θ_d − θ| above ``tracking_limit`` rad (off by default: the  stop
                   bound is the task's; the Titan's payload take-up alone sags a joint
                   by more than 0.5 rad). Reason: ``"{j} tracking error 0.61 rad > 0.5 rad"``.
``tracking``       degraded: a torque-law joint's error above ``degraded_tracking`` (2)     stop
(derived)          x the largest it had while running (samples older than
                   ``saturation_time``; at least DEGRADED_TRACKING_MIN): the fallback
                   cannot hold the accuracy the loop had. Acts only once degraded: no
                   fault-free run meets it. Reason: ``"{j} tracking error 0.0021 rad on
                   the fallback law > 2 x its largest while running (0.0003 rad)"``.
``joint_limit``    a joint within ``limit_margin`` rad of a URDF position limit.         stop
                   Reason: ``"{j} at 2.61 rad, within 0.01 rad of its limit 2.62"``.
``actuator``       the actuator driver's safety state (arm_sim's ``safety_state``; a        stop
                   hardware bridge publishes the same) is ``refusing`` or ``stopped``: the
                   commands do not act, the brakes hold the arm (:meth:`Supervisor.actuators`).
                   Reason: ``"actuators not acting: driver refusing (..its reason..)"``.
``emergency_stop`` :meth:`Supervisor.emergency_stop` (the node's ``~/emergency_stop``).   stop
=================  ==================================================================  ===========

Start-up (``waiting``, published as the state ``waiting``, level OK): from a new run (not a re-arm) until
the first sample answered with a usable estimate (or, with no torque law, the first sample). While
waiting, a sample without its estimate is no fault (the estimator may not be discovered yet: no
``estimate`` count) and a stale one no stop (:meth:`Supervisor.stale` does nothing); the nodes never
command either (a stale sample is never commanded; a sample without its estimate only if no newer one
has come -- lockstep's first sample, which the arm waits for at rest -- with the torque integral held,
as every sample without its estimate). An invalid estimate (an implausible wrench) is a fault while
waiting too. From the first usable estimate on every trigger applies.

A reaction is ``degrade``, ``stop`` or ``off`` (the trigger is ignored). ``degrade`` from
``degraded`` is a ``stop`` (a second fault while already on the fallback law). The first reason is
kept while the state holds (later faults are counted, not overwritten), and the state is latched:
it clears only by :meth:`Supervisor.rearm` (the node's ``~/rearm``) or, if ``rearm_window`` > 0,
from ``degraded`` alone after ``rearm_window`` s in which every estimate was valid and no joint
saturated (the documented plausibility window; reason on the way back:
``"re-armed after 1 s of plausible inputs (was: ...)"``).

What each state sends (:class:`SupervisedArm`):

* ``running``: the configured laws; a sample without a usable estimate (before the trigger fires)
  is answered with the torque loops' integral held, as the nodes always did for a missing estimate.
* ``degraded``: the torque loops off -- the torque laws run without τ_est and without integration
  (``torque`` is then exactly its outer loop, eq 2.15 / 2.21, on the same gains; ``torque_tracking``
  its feed-forward F_a(τ_des) − D·θ̇), their integrator reset, and, so the switch makes no bump, the
  integral term the loop had is added on a linear ramp to zero over ``transfer_time`` s. What is
  ramped is the integral's slow part, its low-pass of time constant ``transfer_filter`` (0.25 s) over
  the running samples: a steady integral (friction, model error) is transferred whole and the
  command is continuous; what a fault drove into it in the last periods before it was caught is
  not carried on. Measured on the PUMA torque loop (fault campaign, canonical faults): ramping the
  integral as it was carried the faulty loop's last torque (up to +80 N·m after a noise burst or a
  stray publisher's window) for the 0.1 s ramp and overshot by 0.6-0.7 deg; its slow part, 0.14 deg
  (dropping it at once, a bump, 0.20 deg). The other laws (pd, pid, ...) are unchanged.
* ``stopped``: every joint held at its position when the stop began (θ_d frozen, θ̇_d = 0) on its
  fallback law (``torque`` -> its outer loop, ``torque_tracking`` -> pd on the joint's kp/kd, the
  others their own law, the integral of pid/pi carried over), the torque integral still on its
  ramp; with ``stop_mode = zero`` the command goes linearly to 0 over ``transfer_time`` s once
  ``zero_after`` s have passed.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

from joint_controllers.laws import ArmController, JointConfig, Output

RUNNING, DEGRADED, STOPPED = "running", "degraded", "stopped"
STATES = (RUNNING, DEGRADED, STOPPED)
REACTIONS = ("degrade", "stop", "off")
STOP_MODES = ("hold", "zero")
OK, WARN, ERROR = 0, 1, 2  # diagnostic_msgs/DiagnosticStatus levels
#: what the node knows about the torque estimate of the sample it answers
EST_OK, EST_MISSING, EST_INVALID, EST_UNUSED = "ok", "missing", "invalid", "unused"
TRIGGERS = ("estimate", "stale_sample", "saturation", "tracking", "joint_limit", "actuator", "emergency_stop",
            "force")
#: the actuator driver's safety states (arm_sim's ``safety_state``, a hardware bridge's alike) in which the
#: commands do not act: the safe effort (brakes) is applied whatever is commanded
ACTUATORS_NOT_ACTING = ("refusing", "stopped")
#: rad, the least bound of the degraded_tracking check (a loop that tracked to the encoder's resolution)
DEGRADED_TRACKING_MIN = 1e-4


@dataclass(frozen=True)
class SupervisorConfig:
    """The supervisor's bounds and reactions (module docstring; times in s, angles in rad).

    ``tracking_limit`` and ``limit_margin`` may be one value for every joint or one per joint;
    ``math.inf`` / 0 switch those triggers off.
    """

    enabled: bool = True
    period: float = 0.008  # s, the control period
    estimate_periods: int = 2  # consecutive samples without a usable estimate -> estimate fault
    invalid_periods: int = 1  # of them invalid (an implausible reading, never a transport hiccup) -> estimate fault
    max_sample_age: float = 0.1  # s; 0 = off
    saturation_time: float = 0.4  # s, the window of the limit-cycle detector
    saturation_fraction: float = 1.0 / 3.0  # of its samples at the effort limit -> saturation fault
    tracking_limit: float | tuple[float, ...] = math.inf  # rad, |θ_d − θ|; off by default: a bound is the task's
    limit_margin: float | tuple[float, ...] = 0.01  # rad from a URDF position limit
    on_estimate: str = "degrade"
    on_saturation: str = "degrade"
    on_stale_sample: str = "stop"
    on_tracking: str = "stop"
    on_joint_limit: str = "stop"
    on_actuator: str = "stop"
    stop_mode: str = "hold"
    transfer_time: float = 0.1  # s, ramp of the torque integral (and of a zero stop) to zero
    transfer_filter: float = 0.25  # s, time constant of the low-pass of the torque integral that is transferred
    zero_after: float = 0.5  # s, stop_mode zero: held this long before the effort ramps to zero
    rearm_window: float = 0.0  # s of plausible inputs that re-arm a degraded loop; 0 = ~/rearm only
    degraded_tracking: float = 2.0  # degraded: a torque-loop joint's |θ_d − θ| above this x its largest while running

    def __post_init__(self):
        for key in ("on_estimate", "on_saturation", "on_stale_sample", "on_tracking", "on_joint_limit", "on_actuator"):
            if getattr(self, key) not in REACTIONS:
                raise ValueError(f"supervisor.{key} = '{getattr(self, key)}' is not one of {list(REACTIONS)}")
        if self.stop_mode not in STOP_MODES:
            raise ValueError(f"supervisor.stop_mode = '{self.stop_mode}' is not one of {list(STOP_MODES)}")
        if not (math.isfinite(self.period) and self.period > 0):
            raise ValueError(f"supervisor period = {self.period} s must be > 0")
        for key in ("estimate_periods", "invalid_periods"):
            if int(getattr(self, key)) < 1:
                raise ValueError(f"supervisor.{key} = {getattr(self, key)} must be >= 1")
        if not 0.0 < self.saturation_fraction <= 1.0:
            raise ValueError(f"supervisor.saturation_fraction = {self.saturation_fraction} must be in (0, 1]")
        for key in ("max_sample_age", "saturation_time", "transfer_time", "transfer_filter", "zero_after",
                    "rearm_window", "degraded_tracking"):
            v = getattr(self, key)
            if math.isnan(v) or v < 0:
                raise ValueError(f"supervisor.{key} = {v} s must be >= 0")
        if np.any(np.isnan(np.asarray(self.tracking_limit, float))) or np.any(np.asarray(self.tracking_limit) <= 0):
            raise ValueError(f"supervisor.tracking_limit = {self.tracking_limit} rad must be > 0 (inf = off)")
        if np.any(~np.isfinite(np.asarray(self.limit_margin, float))) or np.any(np.asarray(self.limit_margin) < 0):
            raise ValueError(f"supervisor.limit_margin = {self.limit_margin} rad must be >= 0 and finite")


@dataclass(frozen=True)
class SupervisorStatus:
    """The supervisor's state, its diagnostic ``level`` (0 OK, 2 ERROR), the ``reason`` in words, the
    ``trigger`` (one of TRIGGERS, "" while running), ``since`` (s, sample time of the change) and the
    number of faults seen while not running (``faults``, the first one is the reason)."""

    state: str = RUNNING
    level: int = OK
    reason: str = "ok"
    trigger: str = ""
    since: float = 0.0
    faults: int = 0

    @property
    def torque_loop(self) -> bool:
        """True while the torque loops may use the estimate (state running)."""
        return self.state == RUNNING


@dataclass(frozen=True)
class SampleCheck:
    """What the node knows about one sample before it answers it: ``estimate`` (EST_*), the sample's
    ``age`` (s: the newest sample's stamp minus this one's; 0 in lockstep) and the measured positions."""

    t: float  # s, the sample's time
    estimate: str = EST_UNUSED
    age: float = 0.0
    q: np.ndarray | None = None


class Supervisor:
    """The state machine of the module docstring; :meth:`before` and :meth:`after` once per period.

    ``lower``/``upper`` (rad, per joint) are the position limits of the ``joint_limit`` trigger,
    ``names`` the joint names for the reasons.
    """

    def __init__(self, config: SupervisorConfig, names=(), lower=None, upper=None):
        self.config = config
        #: per joint, whether the degraded_tracking check watches it (set by SupervisedArm: the torque-law joints,
        #: the ones whose law the degraded state changes); None = none
        self.names = list(names)
        n = len(self.names)
        self.watch: np.ndarray | None = None
        self.lower = np.full(n, -np.inf) if lower is None else np.asarray(lower, float)
        self.upper = np.full(n, np.inf) if upper is None else np.asarray(upper, float)
        self.reset()

    def reset(self, t: float = 0.0) -> None:
        """Running, every timer cleared (a new run; a re-arm goes through :meth:`rearm`)."""
        self.status = SupervisorStatus(since=t)
        self.changed = True  # the status changed since the node last published it
        self._bad = 0  # consecutive samples without a usable estimate
        self._invalid = 0  # of them invalid
        self._bad_since: float | None = None
        self._sat: np.ndarray | None = None  # (window, joints) bool ring of the last samples' saturation
        self._sat_i = 0
        self._plausible_since: float | None = None
        self.detections: list[tuple[float, str, str]] = []  # (t, trigger, state entered), every transition
        #: start-up (a new run, a re-arm): no usable estimate has come yet (module docstring, "Start-up")
        self.waiting = True
        self._emax: np.ndarray | None = None  # per joint, the largest |θ_d − θ| while running (degraded_tracking)

    # ------------------------------------------------------------ transitions
    @property
    def state(self) -> str:
        return self.status.state

    def _fault(self, t: float, trigger: str, reaction: str, reason: str) -> None:
        if not self.config.enabled or reaction == "off":
            return
        s = self.status
        target = STOPPED if reaction == "stop" or s.state == DEGRADED else DEGRADED
        if s.state == STOPPED or (s.state == target):
            self.status = replace(s, faults=s.faults + 1)
            return
        keep = f"; after: {s.reason}" if s.state == DEGRADED else ""
        self.status = SupervisorStatus(target, ERROR, reason + keep, trigger, t, s.faults + 1)
        self._sat = None
        self._plausible_since = None
        self.changed = True
        self.detections.append((t, trigger, target))

    def emergency_stop(self, t: float, reason: str = "emergency stop") -> str:
        """Stop and latch (whatever ``enabled`` says); what happened, in words."""
        s = self.status
        if s.state == STOPPED:
            return f"already stopped: {s.reason}"
        self.status = SupervisorStatus(STOPPED, ERROR, f"{reason}; latched until ~/rearm", "emergency_stop", t,
                                       s.faults + 1)
        self.changed = True
        self.detections.append((t, "emergency_stop", STOPPED))
        return f"stopped at t = {t:.3f} s: {'holding position' if self.config.stop_mode == 'hold' else 'zero effort'}"

    def stale(self, t: float, age: float) -> None:
        """The ``stale_sample`` trigger: a sample of time ``t`` is ``age`` s old (> ``max_sample_age``)."""
        c = self.config
        if self.waiting:  # start-up: the first samples wait for the estimator's discovery; never commanded
            return
        self._fault(t, "stale_sample", c.on_stale_sample, f"sample answered {age:.3f} s old > "
                    f"max_sample_age {c.max_sample_age:g} s")

    def actuators(self, t: float, state: str, reason: str = "") -> bool:
        """The ``actuator`` trigger: the actuator driver reports ``state`` (its ``safety_state``: ``waiting``,
        ``running``, ``refusing``, ``stopped``; ``reason`` its message). In ``refusing`` / ``stopped`` the
        commands do not act (the brakes hold the arm), so an integrator of the loop would wind up on an error
        the arm cannot close: the fault (reaction ``on_actuator``, default stop: every joint held where it is,
        the torque loops off, the pid integrals no longer fed an error). Whether the status changed."""
        if state not in ACTUATORS_NOT_ACTING:
            return False
        before = self.status
        self._fault(t, "actuator", self.config.on_actuator, f"actuators not acting: driver {state}"
                    + (f" ({reason})" if reason else ""))
        return self.status is not before

    @property
    def published(self) -> tuple[str, str]:
        """(state, reason) as the nodes publish them: ``waiting`` during start-up, else the status'."""
        if self.waiting and self.status.state == RUNNING:
            return "waiting", "waiting for the first usable torque estimate (start-up: no trigger yet)"
        return self.status.state, self.status.reason

    def rearm(self, t: float) -> tuple[bool, str]:
        """Clear a latched fault: back to running (the caller restarts its laws). (success, what happened)."""
        s = self.status
        if s.state == RUNNING:
            return False, "nothing to re-arm: state running"
        self.reset(t)
        self.waiting = False  # a re-arm is no start-up: the triggers apply at once
        self.status = SupervisorStatus(RUNNING, OK, f"re-armed by ~/rearm (was {s.state}: {s.reason})", "", t, 0)
        return True, f"re-armed ({s.state}: {s.reason} cleared)"

    # ------------------------------------------------------------ per period
    def before(self, check: SampleCheck) -> SupervisorStatus:
        """The input checks of one sample (estimate, age, joint limits), before it is answered; the status
        to answer it with."""
        c, t = self.config, check.t
        if self.waiting and check.estimate in (EST_OK, EST_UNUSED):
            self.waiting = False  # the first usable estimate: the triggers apply from here on
            self.changed = True
        if self.state != RUNNING or (self.waiting and check.estimate == EST_MISSING):
            # the torque loops are off (the estimate is not used), or start-up: the estimator not there yet
            self._bad = self._invalid = 0
        elif check.estimate in (EST_MISSING, EST_INVALID):
            if self._bad == 0:
                self._bad_since = t
            self._bad += 1
            self._invalid += check.estimate == EST_INVALID
            if self._bad >= c.estimate_periods or self._invalid >= c.invalid_periods:
                self._fault(t, "estimate", c.on_estimate, f"estimate {check.estimate} for {self._bad} "
                            f"period{'s' if self._bad > 1 else ''} (since t = {self._bad_since:.3f} s)")
        else:
            self._bad = self._invalid = 0
        if c.max_sample_age > 0 and check.age > c.max_sample_age:
            self.stale(t, check.age)
        margin = np.broadcast_to(np.asarray(c.limit_margin, float), self.lower.shape)
        if check.q is not None and np.any(margin > 0):
            q = np.asarray(check.q, float)
            near = (margin > 0) & ((q < self.lower + margin) | (q > self.upper - margin))
            for i in np.flatnonzero(near):
                lim = self.lower[i] if q[i] < self.lower[i] + margin[i] else self.upper[i]
                self._fault(t, "joint_limit", c.on_joint_limit, f"{self._name(i)} at {q[i]:.4g} rad, within "
                            f"{margin[i]:g} rad of its limit {lim:.4g}")
                break
        if self.state == DEGRADED and c.rearm_window > 0:
            if check.estimate == EST_OK or check.estimate == EST_UNUSED:
                self._plausible_since = t if self._plausible_since is None else self._plausible_since
            else:
                self._plausible_since = None
        return self.status

    def fault(self, t: float, trigger: str, reaction: str, reason: str) -> None:
        """A fault found by another check (e.g. force_control's contact supervisor: trigger ``force``)."""
        self._fault(t, trigger, reaction, reason)

    def after(self, t: float, outputs: list[Output]) -> SupervisorStatus:
        """The output checks of one answered sample (saturation timers, tracking error); a fault found
        here acts from the next sample."""
        return self.check_outputs(t, np.array([o.saturated for o in outputs], dtype=bool),
                                  np.array([o.error for o in outputs], dtype=float))

    def check_outputs(self, t: float, saturated, error) -> SupervisorStatus:
        """:meth:`after` on arrays: per joint whether its command is at its limit and its position error (rad)."""
        c = self.config
        sat = np.asarray(saturated, dtype=bool)
        window = max(1, int(round(c.saturation_time / c.period)))
        if self._sat is None or self._sat.shape != (window, sat.size):
            self._sat, self._sat_i = np.zeros((window, sat.size), dtype=bool), 0
        self._sat[self._sat_i] = sat
        self._sat_i = (self._sat_i + 1) % window
        count = self._sat.sum(axis=0)
        over = count >= c.saturation_fraction * window - 1e-9
        if np.any(over) and np.any(sat):
            i = int(np.flatnonzero(over)[0])
            self._fault(t, "saturation", c.on_saturation, f"{self._name(i)} saturated on {count[i]} of the last "
                        f"{window} periods (limit cycle?)")
        lim = np.broadcast_to(np.asarray(c.tracking_limit, float), sat.shape)
        err = np.abs(np.asarray(error, dtype=float))
        bad = err > lim
        if np.any(bad) and self.state != STOPPED:
            i = int(np.flatnonzero(bad)[0])
            self._fault(t, "tracking", c.on_tracking, f"{self._name(i)} tracking error {err[i]:.3g} rad > "
                        f"{lim[i]:g} rad")
        self._degraded_tracking(t, err)
        if self.state == DEGRADED and c.rearm_window > 0:
            if np.any(sat):
                self._plausible_since = None
            elif self._plausible_since is not None and t - self._plausible_since >= c.rearm_window - 1e-9:
                was = self.status
                self.reset(t)
                self.waiting = False
                self.status = SupervisorStatus(RUNNING, OK, f"re-armed after {c.rearm_window:g} s of plausible "
                                               f"inputs (was: {was.reason})", "", t, 0)
                self.detections.append((t, "rearm_window", RUNNING))
        return self.status

    def _degraded_tracking(self, t: float, err: np.ndarray) -> None:
        """The ``tracking`` trigger's bound derived per controller: on the fallback law a watched joint whose
        error passes ``degraded_tracking`` x the largest it had while running, up to ``saturation_time`` s
        before (at least DEGRADED_TRACKING_MIN),
        stops the loop: the fallback cannot hold the accuracy the loop had (module docstring)."""
        c = self.config
        window = max(1, int(round(c.saturation_time / c.period)))
        if self._emax is None or self._emax.shape != err.shape:
            self._emax = np.zeros_like(err)
            self._recent: list[np.ndarray] = []
        if self.state == RUNNING:
            # the largest error of the samples older than saturation_time: a fault caught within that long of
            # its onset has not raised the bound it is then held to
            self._recent.append(np.where(np.isfinite(err), err, 0.0))
            if len(self._recent) > window:
                np.maximum(self._emax, self._recent.pop(0), out=self._emax)
            return
        if self.state != DEGRADED or c.degraded_tracking <= 0 or self.watch is None:
            return
        bound = np.maximum(c.degraded_tracking * self._emax, DEGRADED_TRACKING_MIN)
        bad = np.asarray(self.watch, bool) & (err > bound)
        if np.any(bad):
            i = int(np.flatnonzero(bad)[0])
            self._fault(t, "tracking", "stop", f"{self._name(i)} tracking error {err[i]:.3g} rad on the fallback "
                        f"law > {c.degraded_tracking:g} x its largest while running ({self._emax[i]:.3g} rad)")

    def _name(self, i: int) -> str:
        return self.names[i] if i < len(self.names) else f"joint {i}"


def fallback_config(config: JointConfig) -> JointConfig:
    """The law a joint is held on while stopped: ``torque`` -> its outer loop (pd / p, same gains),
    ``torque_tracking`` -> pd on the joint's kp/kd, the others unchanged."""
    if config.law == "torque":
        return replace(config, law=config.outer)
    if config.law == "torque_tracking":
        return replace(config, law="pd")
    return config


@dataclass
class _Off:
    """The torque loops' integral terms when they were switched off (N·m per joint) and when (s)."""

    integral: np.ndarray
    t: float
    hold_q: np.ndarray | None = None
    hold_t: float = 0.0
    hold: ArmController | None = field(default=None, repr=False)


class SupervisedArm:
    """An :class:`ArmController` under a :class:`Supervisor` (module docstring: what each state sends).

    ``update`` answers one sample: the input checks, the command the state asks for, the output
    checks. The node and the offline twins call it the same way, so they stay the same computation.
    """

    def __init__(self, controller: ArmController, supervisor: Supervisor):
        self.controller = controller
        self.supervisor = supervisor
        supervisor.watch = np.array(controller.needs_estimate, dtype=bool)
        self._off: _Off | None = None
        self._last_state = supervisor.state
        self._slow: np.ndarray | None = None  # the torque integrals' low-pass (transfer_filter), while running

    @property
    def needs_estimate(self) -> bool:
        """Whether the sample's torque estimate is to be waited for: a torque law runs and the state is
        running (or degraded with a ``rearm_window``, which watches the estimate)."""
        s = self.supervisor
        return any(self.controller.needs_estimate) and (
            s.state == RUNNING or (s.state == DEGRADED and s.config.rearm_window > 0))

    def reset(self, t: float = 0.0) -> None:
        """A new run: the controller and the supervisor reset, running."""
        self.controller.reset()
        self.supervisor.reset(t)
        self._off = None
        self._slow = None

    def rearm(self, t: float) -> tuple[bool, str]:
        """:meth:`Supervisor.rearm`; on success the laws restart from a fresh state (integral zero)."""
        ok, text = self.supervisor.rearm(t)
        if ok:
            self.controller.reset()
            self._off = None
            self._slow = None
        return ok, text

    def _track(self, integral: np.ndarray) -> None:
        tau = self.supervisor.config.transfer_filter
        if tau <= 0 or self._slow is None or self._slow.shape != integral.shape:
            self._slow = integral.copy()
            return
        self._slow += (1.0 - math.exp(-self.supervisor.config.period / tau)) * (integral - self._slow)

    def _ramp(self, t: float, start: float) -> float:
        T = self.supervisor.config.transfer_time
        r = 0.0 if T <= 0 else 1.0 - (t - start) / T
        return r if r > 1e-9 else 0.0  # the stamps' rounding must not leave a residue

    def update(self, check: SampleCheck, q, v, qd, qd_dot, tau_est=None, tau_ff=None, tau_ref=None
               ) -> tuple[list[Output], SupervisorStatus]:
        """One sample: ``check`` (its time, estimate status, age; ``check.q`` is set to ``q``), then the laws
        as the state says (``tau_est`` is used only when running and the estimate is EST_OK)."""
        sup, ctl = self.supervisor, self.controller
        t = check.t
        check = replace(check, q=np.asarray(q, float))
        status = sup.before(check)
        n = len(ctl.joints)
        torque = np.array(ctl.needs_estimate, dtype=bool)
        sup.watch = torque  # the laws may change on line
        if status.state != RUNNING and self._off is None:  # torque loops off: what is transferred of the integral
            now = np.array([j.state.integral if torque[i] else 0.0 for i, j in enumerate(ctl.joints)])
            self._off = _Off(now if self._slow is None else self._slow.copy(), t)
            for i, j in enumerate(ctl.joints):
                if torque[i]:
                    j.state.integral = 0.0
        if status.state == RUNNING:
            self._off = None
            usable = check.estimate in (EST_OK, EST_UNUSED)
            outs = ctl.update(q, v, qd, qd_dot, tau_est=tau_est if usable else None, tau_ff=tau_ff,
                              tau_ref=tau_ref, hold_integral=not usable)
            self._track(np.array([o.integral if torque[i] else 0.0 for i, o in enumerate(outs)]))
        else:
            off = self._off
            ramp = self._ramp(t, off.t) * off.integral
            if status.state == DEGRADED:
                for i, j in enumerate(ctl.joints):
                    if torque[i]:
                        j.state.integral = 0.0
                outs = ctl.update(q, v, qd, qd_dot, tau_est=None, tau_ff=tau_ff, tau_ref=tau_ref,
                                  hold_integral=True)
            else:
                if off.hold is None:  # entering the stop: freeze the desired position here
                    off.hold = ArmController([fallback_config(c) for c in ctl.configs])
                    for h, j in zip(off.hold.joints, ctl.joints):
                        if h.config.law == j.config.law and h.config.law in ("pid", "pi"):
                            h.state.integral = j.state.integral
                    off.hold_q, off.hold_t = np.asarray(q, float).copy(), t
                zeros = np.zeros(n)
                outs = off.hold.update(q, v, off.hold_q, zeros, tau_ff=tau_ff)
            outs = [self._shift(o, ramp[i], ctl.configs[i].effort_limit) for i, o in enumerate(outs)]
            if status.state == STOPPED and sup.config.stop_mode == "zero":
                scale = self._ramp(max(t, off.hold_t + sup.config.zero_after), off.hold_t + sup.config.zero_after)
                outs = [replace(o, command=o.command * scale) for o in outs]
        sup.after(t, outs)
        return outs, sup.status

    @staticmethod
    def _shift(o: Output, extra: float, limit: float) -> Output:
        """``o`` with ``extra`` N·m (the integral on its ramp) added, saturated again."""
        if extra == 0.0:
            return o
        unsat = o.unsaturated + extra
        command = max(-limit, min(limit, unsat))
        return replace(o, command=command, unsaturated=unsat, saturated=command != unsat)
