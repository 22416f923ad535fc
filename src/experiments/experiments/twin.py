"""The one offline closed loop: a simulator and a controller in the nodes' lockstep contract, no DDS.

:func:`closed_loop` is the contract without the transport: sample k -> one command -> the
simulator advances one control period (``ArmSimulator.advance`` applies it after ``command_delay``
periods, as arm_sim does). Every offline run of the rig goes through it: the position twin below
(tuning trials, the catalog's twins), the force bench (:mod:`experiments.force_bench`) and the
simulated identification data (:mod:`experiments.ident_sim`); each supplies its controller as a
callable ``step(k, sample) -> command`` (``None`` ends the run after sample k).

:func:`run` is the position twin, the computation of the graph arm_sim + ft_estimator +
joint_controller: the trajectory is evaluated at the time the joint_controller node sees (the
sample's stamp in whole nanoseconds minus the first one's, :func:`basesense_ros.stamps.to_ns`), the
torque estimate is ft_estimator's own estimator (``tare`` mode with ``remove_gravity``, eqs
2.10-2.11, tared on the first sample, optionally once more ``retare_after`` s later) fed the stamp
time the ft_estimator node feeds it, and the gravity feed-forward is the model's g(q) at the
measured positions for every joint and every controller alike. So a lockstep DDS run and its twin
are the same computation to the last bit (tests/basesense/test_experiment_twin.py).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from basesense_ros.stamps import to_ns
from ft_estimator import EstimatorConfig, TorqueEstimator
from ft_estimator.plausibility import Plausibility
from joint_controllers.laws import ArmController
from joint_controllers.supervisor import (EST_INVALID, EST_MISSING, EST_OK, EST_UNUSED, SampleCheck,
                                          SupervisedArm, Supervisor)
from joint_controllers.trajectories import Trajectory

#: ``step(k, sample) -> command`` (N·m, simulator joint order), or None to end the run after sample k
Step = Callable[[int, object], "np.ndarray | None"]


def closed_loop(sim, sample, step: Step, steps: int):
    """Run ``step`` for at most ``steps`` samples from ``sample`` (the simulator's current one).

    Returns ``(last_sample, answered)``: the simulator's sample after the last command (or the sample
    whose step ended the run, which is then not advanced) and how many samples were answered.
    """
    for k in range(steps):
        command = step(k, sample)
        if command is None:
            return sample, k + 1
        sample = sim.advance(command)
    return sample, steps


def stamp_seconds(t: float) -> float:
    """Sim time ``t`` as the nodes see it: the stamp's whole nanoseconds, in seconds."""
    return to_ns(t) * 1e-9


def tare_estimator(model, retare_after: float = 0.0) -> TorqueEstimator:
    """ft_estimator's estimator as the position experiments run it: ``tare`` mode, ``remove_gravity``."""
    return TorqueEstimator(model, EstimatorConfig(mode="tare", remove_gravity=True, retare_after=retare_after))


@dataclass
class Record:
    """One closed-loop run; arrays are (steps, n) in the simulator's joint order unless noted."""

    t: np.ndarray  # s, sample times
    q: np.ndarray  # rad, encoder positions (what the controller saw)
    q_true: np.ndarray
    qd: np.ndarray  # rad, desired
    command: np.ndarray  # N·m, sent
    tau_des: np.ndarray
    tau_est: np.ndarray
    transmitted: np.ndarray  # N·m, ground truth joint torque
    saturated: np.ndarray  # bool
    state: np.ndarray | None = None  # the supervisor's state per sample (None: run without one)
    detections: tuple = ()  # the supervisor's transitions (t, trigger, state entered)
    implausible: int = 0  # samples whose wrench ft_estimator's plausibility checks rejected

    @property
    def error(self) -> np.ndarray:
        """rad, desired − true position (the thesis' tracking error; encoder error is ``qd - q``)."""
        return self.qd - self.q_true

    def stats_deg(self, joint: int, since: float = 0.0) -> tuple[float, float]:
        """RMS and max |error| of ``joint`` in degrees over t >= since."""
        sel = self.t >= since
        e = np.degrees(self.error[sel, joint])
        return float(np.sqrt(np.mean(e**2))), float(np.max(np.abs(e)))


class PositionStep:
    """One sample of the joint_controller node fed by the ft_estimator node (see :func:`run`),
    recording what the controller saw and sent next to the ground truth."""

    FIELDS = ("q", "q_true", "qd", "command", "tau_des", "tau_est", "transmitted")

    def __init__(self, model, controller: ArmController, trajectory: Trajectory, steps: int,
                 estimator: TorqueEstimator | None, gravity_ff: bool, abort=None,
                 supervisor: Supervisor | None = None, relayed=None, plausibility: Plausibility | None = None,
                 actuators=None):
        self.model, self.controller, self.trajectory = model, controller, trajectory
        self.estimator, self.gravity_ff, self.abort = estimator, gravity_ff, abort
        self.arm = None if supervisor is None else SupervisedArm(controller, supervisor)
        self.relayed = relayed  # relayed(k, sample) -> False: sample k's wrench never reached the estimator
        #: actuators(k) -> (state, reason): the actuator driver's safety state as the node has it when it answers
        #: sample k (arm_sim's ``safety_state``), None: not modelled
        self.actuators = actuators
        self.states = np.empty(steps, dtype=object)
        self.plausibility = plausibility
        self.implausible = 0  # samples whose wrench the checks rejected
        n = len(controller.joints)
        self.rec = {k: np.zeros((steps, n)) for k in self.FIELDS}
        self.saturated = np.zeros((steps, n), dtype=bool)
        self.t = np.zeros(steps)
        self.zeros = np.zeros(n)
        self.origin: int | None = None  # ns, the first sample's stamp (the nodes' time origin)

    def __call__(self, k: int, sample) -> np.ndarray | None:
        stamp = to_ns(sample.time)
        if self.origin is None:
            self.origin = stamp
        t_node = (stamp - self.origin) * 1e-9
        sp = self.trajectory.sample(t_node)
        est = None
        status = EST_UNUSED
        hold = False
        if self.estimator is not None:
            if self.relayed is None or self.relayed(k, sample):
                if self.plausibility is not None and not self.plausibility.update(
                        t_node, sample.position, self.estimator.calibration.apply(sample.wrench)).ok:
                    # the ft_estimator node answers with every effort NaN and does not feed its estimator
                    self.implausible += 1
                    est = np.full(len(self.controller.joints), np.nan)
                    status, hold = EST_INVALID, True
                else:
                    est = self.estimator.output(self.estimator.update(t_node, sample.position, sample.wrench))
                    used = np.array(self.controller.needs_estimate)
                    status = EST_OK if np.all(np.isfinite(est[used])) else EST_INVALID
            else:  # the estimator never saw this sample's wrench: no estimate for it
                status = EST_MISSING
        ff = self.model.gravity_torque(sample.position) if self.gravity_ff else self.zeros
        if self.arm is None:  # the bare laws: a missing or invalid estimate is not used, the integral held
            bad = hold or status in (EST_MISSING, EST_INVALID)
            outs = self.controller.update(sample.position, sample.velocity, sp.position, sp.velocity,
                                          tau_est=None if bad else est, tau_ff=ff, tau_ref=sp.torque,
                                          hold_integral=bad)
        else:  # what the joint_controller node does with the sample (its stamp time, its estimate's status)
            if self.actuators is not None:
                self.arm.supervisor.actuators(stamp * 1e-9, *self.actuators(k))
            if not self.arm.needs_estimate:
                status = EST_UNUSED
            outs, sup = self.arm.update(SampleCheck(stamp * 1e-9, status), sample.position, sample.velocity,
                                        sp.position, sp.velocity, tau_est=est, tau_ff=ff, tau_ref=sp.torque)
            self.states[k] = sup.state
        command = np.array([o.command for o in outs])
        rec = self.rec
        self.t[k] = sample.time
        rec["q"][k], rec["q_true"][k], rec["qd"][k] = sample.position, sample.true_position, sp.position
        rec["command"][k], rec["tau_des"][k] = command, [o.tau_des for o in outs]
        rec["tau_est"][k] = np.nan if est is None else est
        rec["transmitted"][k] = sample.transmitted
        self.saturated[k] = [o.saturated for o in outs]
        if not np.all(np.isfinite(command)):
            return None
        if self.abort is not None and self.abort(k, sample, outs):
            return None
        return command

    def record(self, answered: int) -> Record:
        """The Record of the first ``answered`` samples."""
        sup = None if self.arm is None else self.arm.supervisor
        return Record(self.t[:answered], *(self.rec[k][:answered] for k in self.FIELDS), self.saturated[:answered],
                      None if sup is None else self.states[:answered], () if sup is None else tuple(sup.detections),
                      self.implausible)


def run(sim, model, controller: ArmController, trajectory: Trajectory, duration: float,
        estimator: TorqueEstimator | None = None, gravity_ff: bool = True, q0=None, abort=None,
        retare_after: float = 0.0, supervisor: Supervisor | None = None,
        plausibility: "bool | Plausibility" = False) -> Record:
    """``duration`` s of the position twin from rest at ``q0`` (default: the sim's initial positions).

    ``estimator``: the torque estimate of the laws that use one (default :func:`tare_estimator`,
    what the DDS experiments run); ``retare_after`` (s, 0 = never) is its parameter of that name.
    ``plausibility``: check each wrench as the ft_estimator node does (calibrated wrench, at rest), True
    with its default limits (:mod:`ft_estimator.plausibility`), or a given
    :class:`~ft_estimator.plausibility.Plausibility` (or its ``Monitor``): a rejected sample is not fed to the estimator and the
    controller answers it without an estimate (``Record.implausible`` counts them).
    ``abort(k, sample, outputs)`` may return True to stop early (e.g. a diverging trial).
    ``supervisor``: the joint_controller node's safety supervisor
    (:func:`joint_controllers.config.supervisor`), stepped as the node steps it; None runs the bare laws
    (tuning trials). A ``sim`` that relays the wrench through a fault injector
    (:class:`experiments.fault_campaign.FaultySim`) tells which samples' wrench ft_estimator never gets
    (dropped, re-stamped, or non-finite, which the ft_estimator node drops as malformed): their estimate
    is missing, as over DDS.
    """
    cfg = sim.config
    sample = sim.reset(cfg.initial_positions if q0 is None else q0)
    controller.reset()
    if estimator is None and any(controller.needs_estimate):
        estimator = tare_estimator(model, retare_after)
    steps = int(round(duration / cfg.control_period))
    relayed = None
    if hasattr(sim, "injector"):  # a FaultySim: steps[k] is what the injector did with sample k
        def relayed(k: int, sample) -> bool:
            st = sim.steps[k]
            return not st.dropped and st.stamp == to_ns(sample.time) and bool(np.all(np.isfinite(st.wrench)))
    if supervisor is not None:
        supervisor.reset(0.0)
    check = plausibility if hasattr(plausibility, "update") else (
        Plausibility(model) if plausibility and estimator is not None else None)
    if check is not None:
        check.reset()
    step = PositionStep(model, controller, trajectory, steps, estimator, gravity_ff, abort, supervisor, relayed,
                        check)
    _, answered = closed_loop(sim, sample, step, steps)
    return step.record(answered)
