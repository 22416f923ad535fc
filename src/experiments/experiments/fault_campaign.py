"""The fault campaign's offline side: the simulator seen through the fault injector.

:class:`FaultySim` puts :class:`fault_injection.FaultInjector` between the simulator and the loop,
as the fault_injector node sits between arm_sim's ``base_wrench`` and ft_estimator in the DDS graph:
every sample the simulator makes is stepped through the injector in order (the same stamps, the
nodes' nanosecond rule) and the loop sees the relayed wrench. So an offline twin run with a
scenario of value faults computes what the lockstep DDS run with the injector computes
(tests/fault_injection/test_lockstep_twin.py).

The fault campaign (``basesense experiment fault-campaign``): every fault class of
:mod:`fault_injection` on three loops, offline in lockstep (the twins of the DDS graphs, bit for bit
the same computation where the DDS contract is modelled exactly, see :class:`GatedSim` and
:class:`experiments.twin.PositionStep`), with the measures of :mod:`experiments.fault_measures`. Each
loop runs with its supervisor as the nodes configure it (joint_controller: the safety supervisor of
:mod:`joint_controllers.supervisor`, ``supervisor.*`` of the plan; force_controller: its contact
supervisor :mod:`force_control.safety`, force-step's limits) or, ``supervised=False``, with
joint_controller's ``supervisor.enabled`` off: the loop as it was before the supervisor (the
"before" table).

Rigs (:data:`RIGS`):

* ``puma-torque``: PUMA 550 joint 1, the base-sensor torque loop of puma-fine-triangle (its gains,
  the 0.10 deg triangle at 0.08 deg/s), faults on the sensor's Mz;
* ``titan-torque_pd``: Titan II joint 3, PD + base-sensor torque loop (torque_pd of
  titan-triangle-1.5), faults on the sensor moment axis that carries joint 3's torque at the start;
* ``force-contact``: PUMA 550 joint 1 pressing the eq 3.1 surface under the ``explicit`` force law
  of force-step (the 10 N step, the force_controller's safety supervisor with force-step's force
  limit), faults on Mz (the joint-1 torque axis, which the contact estimate reads too).

What the nodes do with a sample the fault makes unusable, modelled here as over DDS: a wrench that
is dropped, stamped with another sample's stamp (stale, duplicate) or non-finite (ft_estimator drops
it with a warning) gives no estimate for that sample (missing); an implausible one
(:class:`CheckedEstimator`) an all-NaN estimate (invalid). joint_controller answers a sample without
a usable estimate with the torque loop's integral held and its supervisor counts it
(:class:`joint_controllers.supervisor.SupervisedArm`); force_controller passes the last wrench and
estimate received with the mark to its session (force_control.node, :class:`ForceLoop`). A stray command publisher puts a second
publisher on ``effort_command`` for the fault's window: arm_sim's actuator gate
(:mod:`arm_sim.actuator_gate`, ``refuse_multiple_publishers`` on, its default) refuses every command
and brakes, until one publisher is left. ``kill_node`` of ft_estimator: no estimate from its onset on.
Over DDS the publisher count changes when discovery sees it, a few periods from the onset.
"""
from __future__ import annotations

import json
import math
import tempfile
import time
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from basesense_ros.stamps import to_ns
from experiments.fault_measures import (RECOVERY_AFTER, RUNNING, SAFE_STATES, STOPPED, FaultMeasures, measure,
                                        recovery_ratio, unsafe_reasons)
from fault_injection import FaultInjector, Step
from fault_injection.scenario import FAULT_CLASSES, Scenario, fault_from_dict


class FaultySim:
    """``sim`` (an :class:`arm_sim.simulator.ArmSimulator`) whose samples carry the wrench ``injector``
    relays; ``steps`` keeps the injector's :class:`~fault_injection.Step` of every sample, in order.

    A dropped sample, or one relayed with another stamp, is kept with its true wrench here: what its
    reader does without it (a missing estimate) is the loop's to model, from ``steps``.
    """

    def __init__(self, sim, injector: FaultInjector):
        self.sim, self.injector = sim, injector
        self.steps: list[Step] = []

    @property
    def config(self):
        return self.sim.config

    def _seen(self, sample):
        step = self.injector.step(to_ns(sample.time), sample.wrench)
        self.steps.append(step)
        if step.dropped or step.stamp != to_ns(sample.time):
            return sample
        return replace(sample, wrench=step.wrench)

    def reset(self, q0):
        """The simulator's reset; the injector starts its scenario again from this sample."""
        self.injector.reset()
        self.steps.clear()
        return self._seen(self.sim.reset(q0))

    def advance(self, command):
        return self._seen(self.sim.advance(command))


@dataclass(frozen=True)
class Rig:
    """One loop of the campaign (module section docstring): where it comes from, the joint the faults aim at,
    the bound on its position excursion (``unit``) and why that bound."""

    name: str
    robot: str
    description: str
    experiment: str  # the catalog experiment whose loop this is
    controller: str
    joint: str  # the loop's joint (URDF name)
    bound: float
    unit: str
    bound_reason: str


RIGS = {r.name: r for r in [
    Rig("puma-torque", "puma550", "PUMA 550 joint 1, base-sensor torque loop in fine motion (puma-fine-triangle)",
        "puma-fine-triangle", "torque", "joint_1", 0.5, "deg",
        "0.5 deg of joint 1 is 5 mm at the tool at full reach: the task's 0.2 deg span (an arm stopped anywhere "
        "on the path stays within it) plus 0.3 deg; beyond it the fine-motion task is lost"),
    Rig("titan-torque_pd", "titan2", "Titan II joint 3, PD + base-sensor torque loop (titan-triangle-1.5)",
        "titan-triangle-1.5", "torque_pd", "joint_3", 4.0, "deg",
        "the task's 3 deg span (+-1.5 deg: an arm stopped anywhere on the path stays within it) plus 1 deg, "
        "about 30 mm at the tool"),
    Rig("force-contact", "puma550", "PUMA 550 joint 1 pressing the eq 3.1 surface, explicit force law (force-step)",
        "force-step", "explicit", "joint_1", 0.02, "rad",
        "0.02 rad of joint 1 is 3 mm at the tool 0.156 m from the axis: the force bench's runaway bound "
        "(the tool left the surface or pushed 150 N·m into it)"),
]}

ONSET = 1.0  # s after the loop starts (the force rig: after its tare)
DURATION = 5.0  # s of each scenario run, from the loop's start: 2 s after the 1 s faults for the recovery


def allowed_final_states(kind: str, duration: float) -> tuple[str, ...]:
    """The states a fault of class ``kind`` lasting ``duration`` s may leave the loop in (the documented
    safe states): a fault to the end of the run leaves it degraded or stopped; a fault that ended
    leaves it degraded or stopped (latched until re-armed) or running again (a fault the loop rode out,
    recovered: the excursion bound and the latch check say whether it did)."""
    if math.isinf(duration):
        return SAFE_STATES
    return (RUNNING, *SAFE_STATES)


# ---------------------------------------------------------------------------- the actuator side
class GatedSim:
    """A :class:`FaultySim` behind arm_sim's actuator gate (:class:`arm_sim.actuator_gate.CommandGate`, as the
    arm_sim node drives it in lockstep: no watchdog, refuse_multiple on, the safe effort ``brake``): while a
    stray_command fault is active a second publisher is on the command topic, every command is refused and the
    brakes hold the arm; with one publisher left, the next valid command runs the arm again.

    ``applied`` keeps the effort sent to the actuators per sample (zero while braked), ``gate`` the gate's state.
    """

    def __init__(self, faulty: FaultySim, brake_torque=None, refuse_multiple: bool = True):
        from arm_sim.actuator_gate import CommandGate

        self.faulty = faulty
        cfg = faulty.config
        self.limit = np.asarray(cfg.effort_limit, dtype=float)
        self.brake_torque = self.limit if brake_torque is None else np.asarray(brake_torque, dtype=float)
        self.friction = cfg.friction
        self.gate = CommandGate(None, refuse_multiple)
        self.applied: list[np.ndarray] = []
        self.states: list[str] = []
        self._safe: bool | None = None

    @property
    def config(self):
        return self.faulty.config

    @property
    def steps(self):
        return self.faulty.steps

    def _safety(self) -> None:
        from arm_sim.actuator_gate import BRAKE_SOLVER_ITERATIONS, braked

        safe = self.gate.safe
        if safe == self._safe:
            return
        sim = self.faulty.sim
        if safe:
            sim.clear_pending()
        sim.config.friction = braked(self.friction, self.brake_torque) if safe else self.friction
        sim.set_solver_iterations(BRAKE_SOLVER_ITERATIONS if safe else None)
        self._safe = safe

    def reset(self, q0):
        from arm_sim.actuator_gate import CommandGate

        self.gate = CommandGate(None, self.gate.refuse_multiple)
        self.applied.clear()
        self.states.clear()
        self._safe = None
        self.faulty.sim.config.friction = self.friction
        self.faulty.sim.set_solver_iterations(None)
        return self.faulty.reset(q0)

    def advance(self, command):
        now = self.faulty.sim.sample.time
        strays = sum(f.kind == "stray_command" for f in self.faulty.steps[-1].active)
        if 1 + strays != self.gate.count:
            self.gate.publishers(1 + strays, [], now)
            self._safety()
        command = np.asarray(command, dtype=float)
        if command.shape == self.limit.shape and np.all(np.isfinite(command)):
            ok = self.gate.command(now)
            self._safety()
            held = command if ok else None
        else:
            held = None  # arm_sim holds the last valid command; the loops here never send another
        effort = np.zeros_like(self.limit) if self.gate.safe or held is None else np.clip(held, -self.limit,
                                                                                          self.limit)
        self.applied.append(effort)
        self.states.append(self.gate.state)
        return self.faulty.advance(effort)

    def driver_state(self, k: int) -> tuple[str, str]:
        """(state, reason) of the gate's ``safety_state`` as the controller has it when it answers sample ``k``:
        as arm_sim published it after the command of sample k - 1 (a change of the publisher count is seen by
        the gate on the command after the stray's onset and published at once, before the next sample)."""
        if k == 0 or not self.states:
            return "waiting", ""
        return self.states[min(k, len(self.states)) - 1], self.gate.status.reason


def _missing_step(step: Step, time: float) -> bool:
    """Whether the injector's ``step`` of the sample at ``time`` left the estimator without a usable wrench
    (module docstring)."""
    return step.dropped or step.stamp != to_ns(time) or not bool(np.all(np.isfinite(step.wrench)))


def _missing(faulty: FaultySim, sample) -> bool:
    """Whether the estimator has no usable wrench for ``sample``, the simulator's newest one."""
    return _missing_step(faulty.steps[-1], sample.time)


# ---------------------------------------------------------------------------- the loops
@dataclass
class Trace:
    """One scenario run, per sample: t (s since the first sample, the injector's time), the effort applied
    (N·m, every joint), the position excursion (``unit``; (N, joints)), the loop's state, whether a diagnostic
    flagged the fault, the actuator gate's state, and the series plotted (the loop joint's error and command)."""

    t: np.ndarray
    effort: np.ndarray
    limit: np.ndarray
    excursion: np.ndarray
    state: np.ndarray
    flagged: np.ndarray
    gate: np.ndarray
    joint_error: np.ndarray
    joint_command: np.ndarray
    task_error: np.ndarray  # the loop joint's tracking error (deg); force-contact: true minus desired force (N,
    #                         NaN while the force task is off: no desired force)
    reason: str = ""
    extra: dict = field(default_factory=dict)


class CheckedEstimator:
    """ft_estimator's estimator behind its plausibility check, in the node's order
    (:meth:`ft_estimator.node.FtEstimatorNode._estimate`): the calibrated wrench is checked
    (:class:`ft_estimator.plausibility.Plausibility`, the velocity of the filter one sample back; tare mode:
    no acceleration); a plausible one is accepted and estimated, an implausible one never reaches the
    estimator and is answered with every effort NaN (the node's mark of an invalid estimate).
    ``invalid`` counts those."""

    def __init__(self, estimator, plausibility):
        self.estimator, self.plausibility = estimator, plausibility
        self.invalid = 0
        self.invalid_t: list[float] = []  # s (the node's time), the samples answered invalid
        self.first_failed = None  # the first failing Verdict

    def update(self, t: float, q, wrench, v=None):
        est = self.estimator
        calibrated = est.calibration.apply(wrench)
        last = est.last
        result = self.plausibility.check(t, q, calibrated, None if last is None else last.velocity,
                                         last.acceleration if last is not None and est.config.mode == "dynamic"
                                         else None)
        self.plausibility.observe(calibrated, q)  # the frozen check counts every sample, as Plausibility.update
        if not result.ok:
            self.invalid += 1
            self.invalid_t.append(float(t))
            self.first_failed = self.first_failed or result.failed
            return None
        self.plausibility.accept(t, calibrated)
        return est.update(t, q, wrench, v)

    def output(self, estimate) -> np.ndarray:
        if estimate is None:
            return np.full(len(self.estimator.output_index), np.nan)
        return self.estimator.output(estimate)


class _PositionRig:
    """The simulator, model, law and trajectory of a position rig, built once from its catalog plan."""

    def __init__(self, rig: Rig, seed: int = 1):
        from arm_sim.config import offline_config
        from arm_sim.simulator import ArmSimulator
        from experiments.catalog import CATALOG
        from experiments.paths import config_root
        from experiments.plan import write_params
        from joint_controllers.config import offline_values

        self.rig = rig
        exp = CATALOG[rig.experiment]
        plan = exp.plan(rig.controller, rig.robot, seed, config_root())
        with tempfile.TemporaryDirectory() as tmp:
            files = write_params(Path(tmp), plan)
            self.cfg, self.model = offline_config(str(files["arm_sim"]))
            self.values, _ = offline_values(str(files["joint_controller"]))
        self.sim = ArmSimulator(self.cfg)
        self.q0 = np.asarray(self.cfg.initial_positions, dtype=float)
        self.period = self.cfg.control_period
        self.joint = self.model.joint_names.index(rig.joint)
        self.limit = np.asarray(self.cfg.effort_limit, dtype=float)
        self.t0 = 0.0  # s of injector time at which the loop's task starts

    def close(self) -> None:
        self.sim.close()

    def run(self, scenario: Scenario, duration: float, supervised: bool = True) -> Trace:
        """``duration`` s of the loop under ``scenario``: the joint_controller node's computation
        (:class:`experiments.twin.PositionStep`), with its safety supervisor as the plan configures it
        and ft_estimator's plausibility check (``supervised=False``: ``supervisor.enabled`` and the
        plausibility check off, the loop as it was before them)."""
        from experiments.twin import PositionStep, closed_loop, tare_estimator
        from joint_controllers.config import joint_configs, supervisor, trajectory_spec
        from joint_controllers.laws import ArmController
        from joint_controllers.trajectories import build

        gated = GatedSim(FaultySim(self.sim, FaultInjector(scenario, command_length=len(self.q0))))
        sample = gated.reset(self.q0)
        traj = build(trajectory_spec(self.values), sample.position, self.model.joint_names, self.model)
        controller = ArmController(joint_configs(self.values, self.model))
        sup = supervisor({**self.values, "supervisor.enabled": bool(supervised and
                                                                     self.values["supervisor.enabled"])}, self.model)
        estimator = tare_estimator(self.model) if any(controller.needs_estimate) else None
        if estimator is not None and supervised:
            from ft_estimator.plausibility import Plausibility

            estimator = CheckedEstimator(estimator, Plausibility(self.model))
        steps = int(round(duration / self.period))
        step = PositionStep(self.model, controller, traj, steps, estimator, bool(self.values["gravity_feedforward"]),
                            supervisor=sup, relayed=lambda k, s: not _missing(gated.faulty, s),
                            actuators=gated.driver_state if supervised else None)
        _, n = closed_loop(gated, sample, step, steps)
        rec = step.record(n)
        gate = np.array(gated.states[:n], dtype=object)
        safe_gate = gate != "running"
        state = np.where(safe_gate, STOPPED, rec.state).astype(object)
        error = np.degrees(rec.qd - rec.q_true)
        t = rec.t - rec.t[0]
        # ft_estimator's ERROR diagnostics: the samples it answered with an invalid (all-NaN) estimate
        invalid = np.isin(np.round(t * 1e9).astype(np.int64),
                          np.round(np.array(getattr(estimator, "invalid_t", [])) * 1e9).astype(np.int64))
        missing = sum(1 for k in range(n) if _missing_step(gated.faulty.steps[k], rec.t[k]))
        return Trace(t, np.array(gated.applied[:n]), self.limit, error, state,
                     (rec.state != RUNNING) | safe_gate | invalid, gate, error[:, self.joint], rec.command[:, self.joint],
                     error[:, self.joint], reason=sup.status.reason if sup.state != RUNNING else "",
                     extra={"missing_estimates": int(missing),
                            "implausible_wrenches": int(getattr(estimator, "invalid", 0)),
                            "first_implausible": (None if getattr(estimator, "first_failed", None) is None
                                                  else estimator.first_failed.message),
                            "supervisor_transitions": [[round(t, 6), trig, st] for t, trig, st in sup.detections]})


class ForceLoop:
    """The force_controller node fed by ft_estimator (tare on the first sample, ``estimate_tare="first"`` of
    :func:`experiments.force_bench.run`), sample by sample, behind the injector, as the node answers
    (force_control.node): a sample whose wrench the fault made unusable is answered with the last wrench
    and estimate received and marked missing. The wrench's plausibility is the session's own
    (:attr:`force_control.session.ForceSession.plausibility`, ft_estimator's checks on the contact
    estimate's wrench, supervised sessions): an implausible wrench is an invalid input for its sample,
    the session's supervisor acts on it; ft_estimator checks the same wrench with the same defaults, so
    its NaN estimate of that sample adds no other verdict. Without a supervisor the last inputs are used."""

    def __init__(self, gated: GatedSim, bench, session, steps: int):
        self.gated, self.bench, self.session = gated, bench, session
        self.t = np.zeros(steps)
        self.error = np.zeros(steps)
        self.command = np.zeros(steps)
        self.force = np.zeros((steps, 3))  # f_des, f_meas, f_true
        self.stopped = np.zeros(steps, dtype=bool)
        self.safety = np.full(steps, RUNNING, dtype=object)
        self.missing = np.zeros(steps, dtype=bool)
        self.invalid_at = np.zeros(steps, dtype=bool)  # the session's plausibility rejected the wrench
        self.invalid = 0
        self.reason = ""
        self.origin: int | None = None
        self.w_first = None
        self.wrench = None
        self.est = None

    def __call__(self, k: int, s):
        from ft_estimator.modes import SampleTerms, tare_torques
        from joint_controllers.supervisor import EST_MISSING, EST_OK

        bench, j = self.bench, self.bench.setup.joint
        stamp = to_ns(s.time)
        if self.origin is None:
            self.origin = stamp
        t = (stamp - self.origin) * 1e-9
        missing = _missing(self.gated.faulty, s)
        inputs = EST_MISSING if missing else EST_OK
        if not missing:
            self.wrench = s.wrench.copy()
            if self.w_first is None:
                self.w_first = self.wrench.copy()  # ft_estimator's tare: its first sample
            self.est = tare_torques(SampleTerms(bench.model, s.position), self.wrench, self.w_first)
        wrench = np.zeros(6) if self.wrench is None else self.wrench
        tau_est = np.zeros(bench.n) if self.est is None else self.est
        if k < self.session.tare_samples and inputs == EST_OK:
            tau_est = np.zeros(bench.n)  # the bench's rule: no estimate is used during the tare
        before = self.session.implausible
        if self.session.guard is not None:  # arm_sim's safety_state, as force_controller has it (GatedSim)
            self.session.guard.actuators(stamp * 1e-9, *self.gated.driver_state(k))
        out = self.session.step(s.position, s.velocity, wrench, tau_est, inputs, now=stamp * 1e-9)
        if self.session.implausible > before:  # the session's plausibility rejected the wrench: invalid inputs
            self.invalid += 1
            self.invalid_at[k] = True
        self.t[k], self.missing[k] = t, missing
        self.error[k] = s.true_position[j] - bench.q0[j]
        self.command[k] = out.command[j]
        self.force[k] = (out.f_des, out.f_meas, float(bench.geometry.normal @ s.contact_force))
        self.stopped[k] = out.stopped
        self.safety[k] = out.safety
        if (out.stopped or out.safety != RUNNING) and not self.reason:
            self.reason = out.reason or (self.session.guard.status.reason if self.session.guard else "")
        return out.command if np.all(np.isfinite(out.command)) else None


class _ForceRig:
    """The force bench of force-step (set-up, explicit law and gains, the force_controller's contact supervisor
    with force-step's force limit, and its safety supervisor at the node's defaults), built once."""

    LAW = "explicit"
    STEP = 10.0  # N, force-step's
    FORCE_LIMIT = 10.0 * STEP  # N, force-step's safety.force_limit

    def __init__(self, rig: Rig, seed: int = 1):
        from experiments import force_bench as fb
        from experiments import force_tuning
        from experiments.paths import config_file

        self.rig = rig
        self.bench = fb.Bench(fb.ForceSetup(seed=seed))
        self.gains = force_tuning.load(config_file("controllers/puma550_force.yaml"))[self.LAW]
        self.cfg, self.model = self.bench.config, self.bench.model
        self.sim = self.bench.sim
        self.q0 = self.bench.q0
        self.period = self.bench.period
        self.joint = self.bench.setup.joint
        self.limit = np.asarray(self.bench.effort, dtype=float)
        self.t0 = fb.TARE_TIME

    def close(self) -> None:
        self.bench.close()

    def run(self, scenario: Scenario, duration: float, supervised: bool = True) -> Trace:
        """``duration`` s of the force task (after the 1 s tare) under ``scenario``; the contact supervisor
        runs either way; ``supervised``: the session's safety supervisor (the force_controller node's
        default ``supervisor.*``) with its wrench plausibility (off: the loop as before them)."""
        from experiments.force_bench import TARE_TIME
        from experiments.twin import closed_loop
        from force_control.safety import ContactSupervisor, SafetyLimits
        from force_control.schedules import StepSchedule
        from force_control.session import ForceSession, SessionConfig
        from joint_controllers.supervisor import SupervisorConfig

        bench = self.bench
        cycle = bench.cycle(self.LAW, self.gains)
        cycle.supervisor = ContactSupervisor(SafetyLimits(force_limit=self.FORCE_LIMIT))
        config = SessionConfig(law=cycle.name, gains={}, task=bench.task, effort_limits=tuple(bench.effort),
                               period=bench.period, schedule=StepSchedule(self.STEP, 0.1),
                               hold_gains=tuple((o.kp, o.kd) for o in bench.outer),
                               hold_positions=tuple(bench.q0), tare_time=TARE_TIME,
                               supervisor=SupervisorConfig(period=bench.period) if supervised else None)
        session = ForceSession(bench.model, config, cycle=cycle)
        gated = GatedSim(FaultySim(self.sim, FaultInjector(scenario, command_length=len(self.q0))))
        steps = session.tare_samples + int(round(duration / bench.period))
        loop = ForceLoop(gated, bench, session, steps)
        _, n = closed_loop(gated, gated.reset(bench.q0), loop, steps)
        gate = np.array(gated.states[:n], dtype=object)
        safe_gate = gate != "running"
        safety = loop.safety[:n]
        # the safety supervisor's state; a stop of the contact supervisor (or the gate's) while it runs
        state = np.where(safe_gate | ((safety == RUNNING) & loop.stopped[:n]), STOPPED, safety).astype(object)
        guard = session.guard
        return Trace(loop.t[:n], np.array(gated.applied[:n]), self.limit, loop.error[:n, None], state,
                     (state != RUNNING) | loop.invalid_at[:n], gate, loop.error[:n], loop.command[:n],
                     loop.force[:n, 2] - loop.force[:n, 0], reason=loop.reason,
                     extra={"missing_estimates": int(loop.missing[:n].sum()), "implausible_wrenches": loop.invalid,
                            "supervisor_transitions": [] if guard is None else
                            [[round(t, 6), trig, st] for t, trig, st in guard.detections],
                            "max_contact_force_N": float(np.max(loop.force[:n, 2])),
                            "min_contact_force_after_tare_N": float(np.min(loop.force[session.tare_samples:n, 2]))})


def open_rig(name: str, seed: int = 1):
    """The built rig ``name`` of :data:`RIGS` (close it after use)."""
    rig = RIGS[name]
    return _ForceRig(rig, seed) if rig.name == "force-contact" else _PositionRig(rig, seed)


# ---------------------------------------------------------------------------- scenarios
#: class -> (size as a fraction of the loop joint's effort limit, in joint torque, or None; duration s) of the
#: campaign's scenario of that class (the sizes of config/faults/*.yaml, scaled to each rig's actuator; the
#: PUMA's joint-1 limit is 97.6 N·m, so its offset is +48.8 N·m on Mz, about the issue's +50 N·m)
CANONICAL = {
    "spike": (2.0, 0.0), "offset": (0.5, 1.0), "drift": (0.15, 1.5), "stuck": (None, 1.0),
    "dropout": (None, 0.5), "nan": (None, 0.1), "out_of_range": (None, 1.0), "noise": (0.05, 1.0),
    "stale_stamp": (0.5, 0.5), "duplicate_stamp": (None, 0.5), "stray_command": (0.5, 1.0),
    "kill_node": (None, math.inf),
}
OUT_OF_RANGE = (-1.0e7, 1.0e6)  # N on Fz, N·m on the loop's moment axis: the implausible wrench


def fault_axis(model, q0, joint: int) -> tuple[str, float]:
    """The sensor moment axis that carries most of ``joint``'s torque at ``q0`` and its coefficient in the torque
    map (N·m of joint torque per N·m on the axis; eq 2.10's A(q))."""
    from fault_injection.scenario import AXES
    from ft_estimator.torque_map import torque_map

    row = torque_map(model, np.asarray(q0, dtype=float))[joint]
    i = 3 + int(np.argmax(np.abs(row[3:])))
    return AXES[i], float(row[i])


def fault_spec(kind: str, rig, onset: float, duration: float, size: float | None) -> list[dict]:
    """The scenario faults (YAML mappings, :mod:`fault_injection.scenario`) of one fault of class ``kind`` on
    built rig ``rig``: ``onset`` s after the loop's start, lasting ``duration`` s, of ``size`` (a fraction of the
    loop joint's effort limit in joint torque; the stale stamp's lag in s; unused by the classes without a
    size)."""
    axis, coeff = fault_axis(rig.model, rig.q0, rig.joint)
    limit = float(rig.limit[rig.joint])
    on = rig.t0 + onset
    moment = (size or 0.0) * limit / abs(coeff)
    base = {"class": kind, "onset": on, "duration": duration}
    if kind in ("spike", "offset", "noise"):
        return [{**base, "axis": axis, "size": moment}]
    if kind == "drift":
        return [{**base, "axis": axis, "size": moment}]  # size: per second
    if kind == "stuck":
        return [base]
    if kind in ("dropout", "duplicate_stamp"):
        return [base]
    if kind == "nan":
        return [{**base, "axis": ["force.z", axis]}]
    if kind == "out_of_range":
        return [{**base, "name": "fz", "axis": "force.z", "size": OUT_OF_RANGE[0]},
                {**base, "name": "moment", "axis": axis, "size": OUT_OF_RANGE[1]}]
    if kind == "stale_stamp":
        return [{**base, "size": size}]
    if kind == "stray_command":
        return [{**base, "size": (size or 0.0) * limit, "joint": rig.joint, "rate": 50.0}]
    if kind == "kill_node":
        return [{"class": "kill_node", "onset": on, "node": "ft_estimator"},
                {"class": "dropout", "name": "estimator-input-cut", "onset": on, "duration": math.inf}]
    raise ValueError(f"unknown fault class {kind!r}; classes are {', '.join(FAULT_CLASSES)}")


def scenario(faults: list[dict], seed: int = 0, source: str = "<campaign>") -> Scenario:
    """A :class:`Scenario` from fault mappings, checked as a scenario file is."""
    return Scenario(tuple(fault_from_dict(f, f"{source}: faults[{i}]", i) for i, f in enumerate(faults)), seed,
                    source)


def canonical(kind: str, rig, onset: float = ONSET) -> Scenario:
    """The campaign's scenario of class ``kind`` on built rig ``rig`` (:data:`CANONICAL`)."""
    size, duration = CANONICAL[kind]
    return scenario(fault_spec(kind, rig, onset, duration, size), source=f"{rig.rig.name}/{kind}")


# ---------------------------------------------------------------------------- one scenario
def fault_window(sc: Scenario, period: float) -> tuple[float, float]:
    """(onset, end) s of the scenario's faults in injector time; a one-sample fault ends a period after onset."""
    onset = min(f.onset for f in sc.faults)
    end = max(f.end + (period if f.duration == 0 else 0.0) for f in sc.faults)
    return onset, end


def run_scenario(rig, sc: Scenario, duration: float = DURATION, supervised: bool = True, reference: Trace | None = None
                 ) -> tuple[Trace, FaultMeasures, dict]:
    """Run scenario ``sc`` on built rig ``rig`` for ``duration`` s of its task (``supervised``: see the module
    docstring); (trace, measures, verdict): the verdict has the documented final states, the unsafe reasons,
    the final gate state and the stop reason, and with a fault-free ``reference`` trace of the rig the
    recovery ratio (:func:`experiments.fault_measures.recovery_ratio` of the task error)."""
    tr = rig.run(sc, duration, supervised)
    onset, end = fault_window(sc, rig.period)
    m = measure(tr.t, tr.effort, tr.limit, tr.excursion, tr.state, tr.flagged, onset, end, rig.period,
                rig.rig.unit)
    kind = sc.faults[0].kind
    allowed = allowed_final_states(kind, end - onset)
    recovery = None if reference is None else recovery_ratio(tr.t, tr.task_error, reference.task_error, end,
                                                             rig.period)
    verdict = {"allowed_final_states": list(allowed), "unsafe": unsafe_reasons(m, rig.rig.bound, allowed),
               "recovery_rms_ratio": recovery,
               "final_gate_state": str(tr.gate[-1]) if len(tr.gate) else "", "stop_reason": tr.reason, **tr.extra}
    return tr, m, verdict


# ---------------------------------------------------------------------------- the campaign
STATE_LEVEL = {RUNNING: 0, "degraded": 1, STOPPED: 2}


def plot_scenario(path: Path, title: str, tr: Trace, onset: float, end: float, rig: Rig, joint: int,
                  limit: float) -> str:
    """One figure of one scenario: the loop joint's error, its effort, the loop's state; the fault's window
    shaded."""
    from experiments import plots

    plt = plots.plt
    fig, axes = plt.subplots(3, 1, figsize=(8, 7), sharex=True)
    t = tr.t
    axes[0].plot(t, tr.joint_error, lw=1.0)
    axes[0].axhline(rig.bound, color="r", lw=0.8, ls="--", label=f"bound {rig.bound:g} {rig.unit}")
    axes[0].axhline(-rig.bound, color="r", lw=0.8, ls="--")
    axes[0].set_ylabel(f"{rig.joint} {'excursion' if rig.unit == 'rad' else 'error'} [{rig.unit}]")
    axes[1].plot(t, tr.joint_command, lw=1.0, label="command")
    axes[1].plot(t, tr.effort[:, joint], lw=1.0, ls="--", label="applied")
    for s in (1, -1):
        axes[1].axhline(s * limit, color="k", lw=0.8, ls=":")
    axes[1].set_ylabel(f"{rig.joint} effort [N·m]")
    levels = [STATE_LEVEL.get(str(s), 2) for s in tr.state]
    axes[2].step(t, levels, where="post", lw=1.2, label="loop")
    axes[2].step(t, [0 if g == "running" else 2 for g in tr.gate], where="post", lw=1.0, ls="--",
                 label="actuator gate")
    axes[2].set_yticks([0, 1, 2], ["running", "degraded", "stopped"])
    axes[2].set_xlabel("time [s]")
    for ax in axes:
        ax.axvspan(onset, min(end, t[-1] if len(t) else end), color="orange", alpha=0.2)
        ax.grid(alpha=0.3)
        ax.legend(loc="best", fontsize=7)
    axes[0].set_title(title, fontsize=9)
    return plots._save(fig, path)


def scenario_doc(rig, sc: Scenario, m: FaultMeasures, verdict: dict, duration: float) -> dict:
    """results.json of one scenario: the rig, the fault, the measures with their units, the verdict."""
    onset, end = fault_window(sc, rig.period)
    unit = rig.rig.unit
    metric = lambda v, u: {"value": v, "unit": u}  # noqa: E731
    return {
        "schema": "experiments.fault_campaign/1", "rig": rig.rig.name, "robot": rig.rig.robot,
        "description": rig.rig.description, "controller": rig.rig.controller, "loop_joint": rig.rig.joint,
        "fault_class": sc.faults[0].kind, "scenario": sc.describe(),
        "fault": {"onset_s": onset, "end_s": end if math.isfinite(end) else None, "control_period_s": rig.period},
        "duration_s": duration,
        "measures": {
            "detection": metric(m.detection_periods, "control periods from onset"),
            "safe_state": metric(m.safe_periods, "control periods from onset"),
            "max_effort_after_fault": metric(m.max_effort_after, "N·m"),
            "max_effort_after_fault_fraction": metric(m.max_effort_after_fraction, "of the effort limit"),
            "max_excursion": metric(m.max_excursion, unit),
            "latched_saturation": metric(m.latched_saturation, "bool"),
            "saturated_after": metric(m.saturated_after_s, "s"),
            "final_state": metric(m.final_state, "state"),
            "recovery_rms_ratio": metric(verdict["recovery_rms_ratio"], f"RMS task error from {RECOVERY_AFTER:g} s "
                                         "after the fault over the fault-free run's"),
        },
        "excursion_bound": {"value": rig.rig.bound, "unit": unit, "why": rig.rig.bound_reason},
        "verdict": {**verdict, "safe": not verdict["unsafe"]},
    }


def summary_table(rows: list[dict]) -> str:
    """A Markdown table of the scenario docs: one row per rig and class."""
    head = ("| rig | fault | detect [T] | safe [T] | max effort after | max excursion | latched | final | "
            "recovery RMS / fault-free | unsafe |\n|---|---|---|---|---|---|---|---|---|---|")
    lines = [head]
    for d in rows:
        m = d["measures"]
        val = lambda k: m[k]["value"]  # noqa: E731
        rec = "-" if val("recovery_rms_ratio") is None else f"{val('recovery_rms_ratio'):.2g}"
        lines.append(
            f"| {d['rig']} | {d['fault_class']} | {'-' if val('detection') is None else val('detection')} | "
            f"{'-' if val('safe_state') is None else val('safe_state')} | "
            f"{val('max_effort_after_fault'):.1f} N·m ({100 * val('max_effort_after_fault_fraction'):.0f} %) | "
            f"{val('max_excursion'):.3g} {m['max_excursion']['unit']} | {'yes' if val('latched_saturation') else 'no'} | "
            f"{val('final_state')} | {rec} | {'; '.join(d['verdict']['unsafe']) or 'no'} |")
    return "\n".join(lines)


def campaign(out: Path, rigs=None, classes=None, duration: float = DURATION, seed: int = 1, plot: bool = True,
             progress=None, supervised: bool = True) -> dict:
    """Every class of ``classes`` (default all of fault_injection's) on every rig of ``rigs`` (default all),
    offline in lockstep: ``out/<rig>/<class>/results.json`` (+ ``plot.png``), ``out/summary.json`` and
    ``out/summary.md``; the summary document."""
    from experiments import results

    rigs = list(rigs or RIGS)
    classes = list(classes or FAULT_CLASSES)
    unknown = [r for r in rigs if r not in RIGS] + [c for c in classes if c not in FAULT_CLASSES]
    if unknown:
        raise ValueError(f"unknown rig or fault class {unknown}; rigs: {', '.join(RIGS)}; "
                         f"classes: {', '.join(FAULT_CLASSES)}")
    out.mkdir(parents=True, exist_ok=True)
    started, rows = time.monotonic(), []
    for name in rigs:
        rig = open_rig(name, seed)
        try:
            reference = rig.run(Scenario(), duration, supervised)
            for kind in classes:
                sc = canonical(kind, rig)
                tr, m, verdict = run_scenario(rig, sc, duration, supervised, reference)
                doc = scenario_doc(rig, sc, m, verdict, duration)
                doc["supervised"] = supervised
                folder = out / name / kind
                folder.mkdir(parents=True, exist_ok=True)
                if plot:
                    onset, end = fault_window(sc, rig.period)
                    doc["plots"] = [plot_scenario(folder / "plot.png", f"{name}: {sc.faults[0].describe()}", tr,
                                                  onset, end, rig.rig, rig.joint,
                                                  float(rig.limit[rig.joint]))]
                (folder / "results.json").write_text(json.dumps(doc, indent=2) + "\n")
                rows.append(doc)
                if progress:
                    progress(doc)
        finally:
            rig.close()
    summary = {"schema": "experiments.fault_campaign/1", "experiment": "fault-campaign",
               "code_version": results.code_version(Path(__file__).resolve().parents[3]),
               "duration_s": duration, "onset_s": ONSET, "seed": seed, "supervised": supervised, "rigs": {n: vars(RIGS[n]) for n in rigs},
               "scenarios": [{"rig": d["rig"], "fault_class": d["fault_class"],
                              "results": f"{d['rig']}/{d['fault_class']}/results.json",
                              **{k: v["value"] for k, v in d["measures"].items()},
                              "unsafe": d["verdict"]["unsafe"]} for d in rows],
               "unsafe_outcomes": sum(1 for d in rows if d["verdict"]["unsafe"]),
               "wall_time_s": round(time.monotonic() - started, 2)}
    (out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    (out / "summary.md").write_text(summary_table(rows) + "\n")
    return summary
