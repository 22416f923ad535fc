"""force_controller node: force control of one joint with base-sensor torque feedback (thesis ch. 3),
over DDS. A thin wrapper of :class:`force_control.session.ForceSession` (tare phase, F_des
schedule, one :class:`~force_control.cycle.ForceCycle` period: contact estimate of eq 3.3,
force law of eqs 3.6-3.8 / 3.9-3.12 / explicit, safety supervisor; the other joints held by PD +
gravity feed-forward).

Subscribes ``joint_states`` (sensor_msgs/JointState: position, velocity; empty velocity = backward
difference), ``base_wrench`` (geometry_msgs/WrenchStamped, the raw base wrench, for the contact force
estimate) and ``estimated_joint_torque`` (sensor_msgs/JointState effort: ft_estimator in ``tare``
mode with ``remove_gravity``, eqs 2.10-2.11; header.stamp = the sample's stamp). Publishes
``effort_command`` (std_msgs/Float64MultiArray in ``joint_order``) and ``force_state``.

LOCKSTEP CONTRACT (:mod:`basesense_ros.lockstep`, shared with joint_controller): exactly one command
per joint_states sample, never two for the same stamp. A sample is answered once its base_wrench and
its estimate with the same stamp have arrived too (in any order). Safety net: a sample still missing
one of them after ``estimate_timeout`` s (wall clock) is answered with the last ones used (with a
warning, counted in diagnostics); the late message is then ignored. Time going back (arm_sim
~/reset) restarts the session (new tare) with the current parameters. A repeated stamp is dropped.
Malformed messages (missing joints, short fields, non-finite values) are dropped with a throttled
warning; the node keeps going.

``force_state`` (std_msgs/Float64MultiArray): layout.dim[0].label = the field names comma-separated,
``STATE_FIELDS``: stamp (s), phase (0 tare, 1 force), t (s since the end of the tare), f_des (N),
f_meas (N, base-sensor contact estimate along the surface normal), command (N·m, task joint), tau_des
(N·m), tau_est (N·m, the task joint's estimate used), q (rad, task joint encoder), stopped (1 after a
safety stop), limited (1 when the command was clipped at safety.torque_limit).

SAFETY SUPERVISOR (:mod:`joint_controllers.supervisor` inside the session, README "Controller safety
supervisor"): an estimate whose efforts are NaN (ft_estimator's mark of an implausible wrench) is an
invalid input for its stamp, answered (the force law not stepped on it), not dropped; a sample
answered without its wrench or estimate (timeout) counts as missing. Once the force task is off
(degraded / stopped: the task joint held) samples no longer wait for their inputs; a sample older than
``supervisor.max_sample_age`` (realtime) is never commanded. The actuator driver's ``safety_state`` (arm_sim's topic; a hardware
bridge publishes the same) ``refusing`` or ``stopped`` stops the task (trigger ``actuator``): the commands do
not act, the brakes hold the arm. ``~/emergency_stop`` and ``~/rearm``
(std_srvs/Trigger; a re-arm starts the force task again with a new tare), the state on
``~/safety_state`` (diagnostic_msgs/DiagnosticStatus, transient local; values state, reason, since,
trigger, faults, stop_mode, as joint_controller's) and in the diagnostics at ERROR until reset.

Parameters: :mod:`force_control.config` (``basesense param describe`` shows ranges and
units). ``force.*``, ``safety.*``, ``supervisor.*``, ``plausibility.*`` (the contact estimate's wrench
checks, ft_estimator's parameters and defaults), ``gravity_feedforward`` and ``estimate_timeout`` act
from the next sample; the law, gains, task, contact and hold parameters are checked when set (an invalid
combination is refused with the reason) and take effect at the next start of the force task (the
next time-source restart), so a running contact is never switched to another law mid-push.
"""
from __future__ import annotations

import math
import sys
import time
from dataclasses import replace

import numpy as np
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import WrenchStamped
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray, MultiArrayDimension
from std_srvs.srv import Trigger

from basesense_ros import messages as m
from basesense_ros.lockstep import Lockstep
from basesense_ros.robot import load_model
from basesense_ros.params import ParamSet
from basesense_ros.qos import loop_qos
from basesense_ros.spin import main as spin_main
from force_control import config as fc
from force_control.session import ForceSession
from ft_estimator.plausibility import plausibility_config
from joint_controllers.config import supervisor_config
from joint_controllers.supervisor import EST_INVALID, EST_MISSING, EST_OK, RUNNING, Supervisor

STATE_FIELDS = ("stamp", "phase", "t", "f_des", "f_meas", "command", "tau_des", "tau_est", "q", "stopped", "limited")
JOINT_STATES, WRENCH, ESTIMATE = "joint_states", "base_wrench", "estimated_joint_torque"


def parse_joint_states(msg: JointState, names: list[str]) -> tuple[np.ndarray, np.ndarray | None]:
    """(q, v or None) of ``names``; ValueError naming the problem."""
    q = m.select(msg, "position", names)
    v = None if len(msg.velocity) == 0 else m.select(msg, "velocity", names)
    for what, x in (("position", q), ("velocity", v)):
        if x is not None and not np.all(np.isfinite(x)):
            raise ValueError(f"joint_states.{what} holds non-finite values {x.tolist()}")
    return q, v


def parse_wrench(msg: WrenchStamped) -> np.ndarray:
    """The wrench of ``msg`` as (force, torque) [N, N·m]; ValueError if not finite."""
    w = m.wrench_array(msg)
    if not np.all(np.isfinite(w)):
        raise ValueError(f"base_wrench holds non-finite values {w.tolist()}")
    return w


def parse_estimate(msg: JointState, names: list[str]) -> np.ndarray:
    """The estimated torques of ``names`` [N·m] (NaN: marked invalid); ValueError naming the problem."""
    return m.select(msg, "effort", names)  # non-finite: an invalid estimate, answered and never used


class ForceControllerNode(Node):
    """The ``force_controller`` node (see the module docstring): a
    :class:`~force_control.session.ForceSession` stepped once per joint_states sample, once its
    base_wrench and estimate are in (:class:`Lockstep`)."""

    def __init__(self, **kwargs):
        super().__init__("force_controller", **kwargs)
        self.params = ParamSet(self, fc.base_params(), self._on_change)
        self.model = load_model(self.params.values)
        self.params.add(fc.robot_params(self.model))
        self.names = self.model.joint_names
        self.order = list(self.params["joint_order"])
        self.to_order = np.array([self.names.index(n) for n in self.order])
        self.joint = self.names.index(self.params["task.joint"])
        self._rule_cache: dict = {}
        self._check(self.params.values)  # a bad start-up combination: exit 2 with the reason
        self.session: ForceSession | None = None
        self.last_stamp = None  # ns of the last sample answered
        self.last_wrench = None
        self.last_est = None
        self.lockstep = Lockstep([WRENCH, ESTIMATE])
        self.answered = 0
        self.dropped = 0
        self.timeouts = 0
        self.stop_reason = ""
        self.newest_ns = None
        self.stale_skipped = 0
        #: the supervisor between sessions (before the first sample, after a failed start): e-stop only
        self.idle_guard = Supervisor(supervisor_config(self.params.values), self.names)
        qos = loop_qos()
        self.pub_cmd = self.create_publisher(Float64MultiArray, "effort_command", qos)
        self.pub_state = self.create_publisher(Float64MultiArray, "force_state", qos)
        self.pub_diag = self.create_publisher(DiagnosticArray, "diagnostics", 10)
        self.pub_safety = self.create_publisher(DiagnosticStatus, "~/safety_state", QoSProfile(
            depth=1, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL))
        self.create_service(Trigger, "~/emergency_stop", self._srv_emergency_stop)
        self.create_service(Trigger, "~/rearm", self._srv_rearm)
        # the actuator driver's safety state (arm_sim's, a hardware bridge's): refusing / stopped = the commands
        # do not act; transient local: the current state at once
        self.driver_state = ""
        self.create_subscription(DiagnosticStatus, "safety_state", self._on_driver_state, QoSProfile(
            depth=10, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL))
        self.create_subscription(JointState, JOINT_STATES, self._on_joint_states, qos)
        self.create_subscription(WrenchStamped, WRENCH, self._on_wrench, qos)
        self.create_subscription(JointState, ESTIMATE, self._on_estimate, qos)
        self.create_timer(1.0, self._publish_diagnostics)
        self.create_timer(0.05, self._check_timeouts)
        self.get_logger().info(f"force_controller: {self.params['robot']} {self.params['task.joint']} law "
                               f"{self.params['law']} gains {fc.law_gains(self.params.values)}, schedule "
                               f"{self.params['force.schedule']}, period {self.params['control_period'] * 1e3:g} ms")
        self.pub_safety.publish(self._safety_status())

    # ------------------------------------------------------------ parameters
    def _probe_q(self, values: dict) -> np.ndarray:
        """The configuration a parameter change is checked at: the running task's first sample (its
        hold positions, so the outer-loop rule is not recomputed), else hold.positions."""
        session = getattr(self, "session", None)
        if session is not None and session.hold_at is not None:
            return session.hold_at
        return np.asarray(values["hold.positions"], dtype=float)

    def _rule(self, values: dict, q) -> tuple:
        key = tuple(np.round(np.asarray(q, dtype=float), 12))
        if key not in self._rule_cache:
            self._rule_cache = {key: fc.hold_gains(self.model, q, values["control_period"], values["command_delay"])}
        return self._rule_cache[key]

    def _check(self, values: dict) -> None:
        """Build a session from ``values`` at a probe configuration: ValueError with the reason."""
        q = self._probe_q(values)
        q_hold = q if values["hold.at_first_sample"] else np.asarray(values["hold.positions"], float)
        ForceSession(self.model, fc.session_config(values, self.model, q, self._rule(values, q_hold)))

    def _on_change(self, changes: dict) -> None:
        if not hasattr(self, "session"):
            return
        values = {**self.params.values, **changes}
        self._check(values)
        live = {k: v for k, v in changes.items() if k.startswith(fc.LIVE)}
        if self.session is not None and live:
            self.session.set_schedule(fc.schedule(values))
            self.session.set_limits(fc.safety(values))
            self.session.set_plausibility(plausibility_config(values))
            self.session.config = replace(self.session.config, gravity_feedforward=values["gravity_feedforward"])
            if self.session.guard is not None:
                self.session.guard.config = supervisor_config(values)
        later = sorted(set(changes) - set(live))
        if later and self.session is not None:
            self.get_logger().info(f"{later} take effect at the next start of the force task")

    # ------------------------------------------------------------ input
    def _warn(self, text: str) -> None:
        self.dropped += 1
        self.get_logger().warn(text, throttle_duration_sec=1.0)

    def _on_joint_states(self, msg: JointState) -> None:
        stamp = m.stamp_ns(msg.header.stamp)
        try:
            q, v = parse_joint_states(msg, self.names)
        except ValueError as err:
            self._warn(f"dropped joint_states at {stamp * 1e-9:.6f} s: {err}")
            return
        self._offer(JOINT_STATES, stamp, (q, v))

    def _on_wrench(self, msg: WrenchStamped) -> None:
        stamp = m.stamp_ns(msg.header.stamp)
        try:
            w = parse_wrench(msg)
        except ValueError as err:
            self._warn(f"dropped base_wrench at {stamp * 1e-9:.6f} s: {err}")
            return
        self._offer(WRENCH, stamp, w)

    def _on_estimate(self, msg: JointState) -> None:
        stamp = m.stamp_ns(msg.header.stamp)
        try:
            tau = parse_estimate(msg, self.names)
        except ValueError as err:
            self._warn(f"dropped estimated_joint_torque at {stamp * 1e-9:.6f} s: {err}")
            return
        self._offer(ESTIMATE, stamp, tau)

    def _offer(self, topic: str, stamp: int, payload) -> None:
        """Offer one message to the lockstep answering; warn, restart and answer as it says."""
        step = self.lockstep.offer(topic, stamp, payload, time.monotonic())
        if step.warning:
            self._warn(step.warning)
        if step.restarted:
            self.get_logger().info(f"{topic} time went back to {stamp * 1e-9:.6f} s: restarting the force task")
            self._restart()
            self.newest_ns = None
        if topic == JOINT_STATES and not step.warning:
            self.newest_ns = stamp if self.newest_ns is None else max(self.newest_ns, stamp)
        if step.lost:
            self.get_logger().warn(f"{len(step.lost)} joint_states samples never answered (a later one had its "
                                   "inputs first)", throttle_duration_sec=1.0)
        for a in step.answers:
            self._answer(a)
        self._release()

    def _on_driver_state(self, msg: DiagnosticStatus) -> None:
        self.driver_state, since, reason = m.actuator_state(msg, self._now())
        if self.guard.actuators(since, self.driver_state, reason):
            self._safety_changed()
            self._release()

    @property
    def guard(self) -> Supervisor:
        """The running session's supervisor (or the idle one)."""
        s = self.session
        return s.guard if s is not None and s.guard is not None else self.idle_guard

    def _release(self) -> None:
        """Once the force task is off, samples no longer wait for their wrench and estimate; in realtime a
        sample waiting longer than max_sample_age behind the newest stops the task."""
        limit = self.guard.config.max_sample_age
        oldest = self.lockstep.oldest_waiting
        if limit > 0 and oldest is not None and self.newest_ns is not None and \
                (self.newest_ns - oldest) * 1e-9 > limit:
            self.guard.stale(oldest * 1e-9, (self.newest_ns - oldest) * 1e-9)
        need = [] if (self.session is not None and not self.session.needs_inputs) else [WRENCH, ESTIMATE]
        for a in self.lockstep.require(need):
            self._answer(a)
        self._safety_changed()

    def _check_timeouts(self) -> None:
        timeout = self.params["estimate_timeout"]
        for a in self.lockstep.expire(time.monotonic(), timeout):
            self.timeouts += 1
            self.get_logger().warn(f"no {' and no '.join(a.missing)} for the sample at {a.stamp * 1e-9:.6f} s "
                                   f"after {timeout:g} s: answered with the last ones used",
                                   throttle_duration_sec=1.0)
            self._answer(a)
        self._release()

    def _restart(self) -> None:
        self.session = None
        self.last_stamp = None
        self.stop_reason = ""

    # ------------------------------------------------------------ control
    def _answer(self, a) -> None:
        """Step the session on one sample (:class:`~basesense_ros.lockstep.Answer`); a missing wrench or
        estimate (timeout) is the last one used (zeros before the first)."""
        q, v = a.sample
        stamp = a.stamp
        age = 0.0 if self.newest_ns is None else max(0.0, (self.newest_ns - stamp) * 1e-9)
        limit = self.guard.config.max_sample_age
        if limit > 0 and age > limit:  # never command a stale sample: stop, answer the fresh ones
            self.stale_skipped += 1
            self.guard.stale(stamp * 1e-9, age)
            return
        if self.guard.waiting and a.missing and age > 0:
            # start-up: no effort from a sample without its inputs while newer ones have come (the supervisor's
            # waiting state); lockstep's first sample (nothing newer) is answered, the arm waits for it at rest
            self.stale_skipped += 1
            return
        inputs = EST_MISSING if a.missing else EST_OK
        if ESTIMATE in a.inputs and not np.all(np.isfinite(a.inputs[ESTIMATE][self.joint])):
            inputs = EST_INVALID
        wrench = a.inputs.get(WRENCH, np.zeros(6) if self.last_wrench is None else self.last_wrench)
        est = a.inputs.get(ESTIMATE, np.zeros(len(self.names)) if self.last_est is None else self.last_est)
        period = self.params["control_period"]
        if v is None:  # backward difference of the positions received
            v = np.zeros_like(q) if a.previous is None else (q - a.previous[0]) / period
        if self.session is None:
            values = self.params.values
            q_hold = q if values["hold.at_first_sample"] else np.asarray(values["hold.positions"], float)
            try:
                self.session = ForceSession(self.model, fc.session_config(values, self.model, q,
                                                                          self._rule(values, q_hold)))
                if self.idle_guard.state != RUNNING and self.session.guard is not None:  # a stop before the start
                    self.session.guard.status = self.idle_guard.status
            except ValueError as err:  # e.g. no task direction at this configuration
                self.get_logger().error(f"force task cannot start ({err}); sending gravity feed-forward only")
                self._publish(stamp, self.model.gravity_torque(q), None, q, est)
                return
        out = self.session.step(q, v, wrench, est, inputs, now=stamp * 1e-9, age=age)
        if inputs == EST_OK:
            self.last_wrench, self.last_est = wrench, est
        if out.stopped and not self.stop_reason:
            self.stop_reason = out.reason
            self.get_logger().warn(f"force task stopped at t = {out.t:.3f} s: {out.reason}")
        self._publish(stamp, out.command, out, q, est)

    def _publish(self, stamp, command, out, q, est) -> None:
        if not np.all(np.isfinite(command)):  # never send NaN: feed-forward only
            self._warn(f"non-finite command {command.tolist()} at {stamp * 1e-9:.6f} s: sending gravity only")
            command = self.model.gravity_torque(q)
        self.pub_cmd.publish(m.multiarray(np.asarray(command)[self.to_order], label="joint_order"))
        self.last_stamp = stamp
        self.answered += 1
        j = self.joint
        nan = math.nan
        if out is None:
            row = [stamp * 1e-9, 0.0, nan, nan, nan, command[j], nan, est[j], q[j], 0.0, 0.0]
        else:
            row = [stamp * 1e-9, 1.0 if out.phase == "force" else 0.0, out.t, out.f_des, out.f_meas, command[j],
                   float(out.tau_des[0]), est[j], q[j], float(out.stopped), float(out.limited[0])]
        msg = Float64MultiArray()
        msg.layout.dim = [MultiArrayDimension(label=",".join(STATE_FIELDS), size=len(row), stride=len(row))]
        msg.data = [float(x) for x in row]
        self.pub_state.publish(msg)

    # ------------------------------------------------------------ safety
    def _safety_changed(self) -> None:
        g = self.guard
        if not g.changed:
            return
        g.changed = False
        st = g.status
        state, reason = g.published
        if st.state == RUNNING:
            self.get_logger().info(f"safety: {state}: {reason}")
        else:
            self.get_logger().error(f"safety: {state}: {reason}")
        self.pub_safety.publish(self._safety_status())
        self._publish_diagnostics()

    def _safety_status(self) -> DiagnosticStatus:
        g = self.guard
        st = g.status
        state, reason = g.published
        return DiagnosticStatus(
            level=bytes([st.level]), name=self.get_fully_qualified_name(), message=reason,
            hardware_id=self.params["robot"],
            values=[KeyValue(key="state", value=state), KeyValue(key="reason", value=reason),
                    KeyValue(key="since", value=f"{st.since:.6f}"), KeyValue(key="trigger", value=st.trigger),
                    KeyValue(key="faults", value=str(st.faults)), KeyValue(key="stop_mode", value=g.config.stop_mode)])

    def _now(self) -> float:
        return 0.0 if self.last_stamp is None else self.last_stamp * 1e-9

    def _srv_emergency_stop(self, request, response):
        response.message = self.guard.emergency_stop(self._now(), "emergency stop (~/emergency_stop)")
        response.success = True
        self._release()
        return response

    def _srv_rearm(self, request, response):
        g = self.guard
        response.success, response.message = g.rearm(self._now())
        if response.success and self.session is not None:  # a new force task: tare again
            self.session = None
            self.idle_guard.waiting = False  # a re-arm is no start-up
            self.stop_reason = ""
            response.message += "; the force task starts again with a new tare"
        self.pub_safety.publish(self._safety_status())
        g.changed = False
        self._release()
        return response

    def _publish_diagnostics(self) -> None:
        status = DiagnosticStatus(name="force_controller", hardware_id=self.params["robot"])
        waiting = self.lockstep.waiting
        bad = self.dropped or waiting or self.timeouts or self.stop_reason
        status.level = DiagnosticStatus.WARN if bad else DiagnosticStatus.OK
        parts = [f"{self.dropped} messages dropped"] if self.dropped else []
        if waiting:
            parts.append(f"{waiting} samples waiting for base_wrench / estimated_joint_torque")
        if self.timeouts:
            parts.append(f"{self.timeouts} samples answered without their inputs (timeout)")
        if self.stop_reason:
            parts.append(f"force task stopped: {self.stop_reason}")
        if self.stale_skipped:
            parts.append(f"{self.stale_skipped} stale samples never commanded")
        status.message = ", ".join(parts) or "ok"
        st = self.guard.status
        if st.state != RUNNING:  # latched until ~/rearm
            status.level = DiagnosticStatus.ERROR
            status.message = f"{st.state}: {st.reason}; " + status.message
        phase = "idle" if self.session is None else ("force" if self.session.started else "tare")
        status.values = [KeyValue(key="answered", value=str(self.answered)),
                         KeyValue(key="timeouts", value=str(self.timeouts)),
                         KeyValue(key="phase", value=phase),
                         KeyValue(key="law", value=self.params["law"]),
                         KeyValue(key="stopped", value=self.stop_reason),
                         KeyValue(key="safety_state", value=st.state), KeyValue(key="safety_reason", value=st.reason),
                         KeyValue(key="last_stamp", value="" if self.last_stamp is None else f"{self.last_stamp * 1e-9:.6f}")]
        self.pub_diag.publish(DiagnosticArray(status=[status]))


def main(argv=None) -> int:
    """Run the node until shutdown (``ros2 run force_control force_controller``); the exit status."""
    return spin_main("force_controller", ForceControllerNode, argv)


if __name__ == "__main__":
    sys.exit(main())
