"""joint_controller node: per-joint position / torque control with base-sensor torque feedback, over DDS.

Subscribes ``joint_states`` (sensor_msgs/JointState: position, velocity; velocity may be empty, then
the backward difference of positions is used) and ``estimated_joint_torque`` (sensor_msgs/JointState,
effort field, header.stamp = stamp of the joint_states / base_wrench sample it was computed from).
Publishes ``effort_command`` (std_msgs/Float64MultiArray in ``joint_order``, the arm_sim / ros2_control
JointGroupEffortController convention) and ``controller_state``.

SETPOINT INPUT (``trajectory.type: setpoint``): subscribes ``joint_setpoint`` (sensor_msgs/JointState:
``name``, ``position`` rad, optional ``velocity`` rad/s, same length as ``name`` or empty = zero). The
joints it names track those values from the next sample on; joints never named hold (their first
measured position, or their last setpoint). Setpoints only update the desired values: the lockstep
contract below is unchanged (each sample is answered with the latest setpoint received, never waits
for one). A setpoint whose header.stamp lies after the last sample answered (by at most
``trajectory.setpoint.max_lead`` s) is kept for the first sample stamped at or after it: a sender
that streams a few samples ahead (the identification node) is then followed sample by sample,
deterministically in lockstep; stamp 0, past stamps and stamps farther ahead act at once. A
setpoint's velocities are dropped ``trajectory.setpoint.velocity_timeout`` s (trajectory time)
after it took effect. Setpoints naming unknown joints, with mismatched lengths, non-finite values or
positions outside the URDF limits are dropped whole, with a throttled warning; so are setpoints
received under another trajectory type. After a time-source restart the arm holds its new start
position until the next setpoint. With ``trajectory.setpoint.wait`` a sample is answered only once a
setpoint stamped at or after it has arrived (a setpoint naming no joints only marks the stream's
progress): the one exception to "never waits", for senders that stream ahead in lockstep.

LOCKSTEP CONTRACT (:mod:`basesense_ros.lockstep`, shared with force_controller): exactly one command
per joint_states sample, never two for the same stamp. A sample is answered when it arrives if no
joint's law uses the estimate, otherwise once the estimate with the same stamp has arrived too (in
either order). Safety net: a sample still without its estimate after ``estimate_timeout`` s (wall
clock) is answered with the torque loops' integral held for that sample, with a warning (counted in
diagnostics); a late estimate is then ignored. This unblocks the graph when the estimator missed a
sample -- typically the first one, published by arm_sim's autostart before the estimator's
subscriptions had matched (at rest, that first command is the same as with the estimate). Time
going back (arm_sim ~/reset) restarts the controllers and the trajectory. A repeated stamp is
dropped. Malformed messages (missing joints, short fields, non-finite values) are dropped with a
throttled warning; the node keeps going.

Trajectory time is the joint_states stamp (sim time) minus the stamp of the first sample; the joints
the trajectory does not move hold their first measured position (with their own law, default PD,
plus gravity feed-forward when ``gravity_feedforward``).

``controller_state`` (std_msgs/Float64MultiArray): ``layout.data_offset`` = 1 and data[0] = the
stamp of the answered sample in seconds; then for each joint of ``joint_order`` (layout.dim[0],
label = the joint names comma-separated) six values (layout.dim[1], label
"desired,actual,error,command,tau_des,tau_est"): desired position (rad; for torque_tracking the
desired torque's position hold), measured position (rad), error θ_d − θ (rad), command sent (N·m),
tau_des (N·m: the outer-loop output, or the desired torque of torque_tracking) and tau_est (N·m,
NaN when the joint's law does not use the estimate). Index: 1 + 6·joint + field.

SAFETY SUPERVISOR (:mod:`joint_controllers.supervisor`, README "Controller safety supervisor"): every
sample is answered through :class:`~joint_controllers.supervisor.SupervisedArm` (running -> degraded ->
stopped, latched). An estimate whose efforts are NaN (ft_estimator's mark of an implausible wrench) is
an *invalid* estimate for its stamp: the sample is answered (integral held, never with the NaN), not
dropped. Once the torque loops are off (degraded, stopped) samples no longer wait for their estimate.
A sample older than ``supervisor.max_sample_age`` (the newest joint_states stamp minus its own; only
in realtime mode can it be > 0) is never commanded: it stops the loop, and the fresh samples after it
are answered with the hold. Start-up is the supervisor's ``waiting`` state (published as such): until the first
sample with a usable estimate, a stale sample or one without its estimate is no fault and is never
commanded (lockstep's first sample excepted, nothing newer having come: the arm waits for it at rest). The actuator driver's state is read from ``safety_state`` (arm_sim's topic, the contract of a hardware
bridge: diagnostic_msgs/DiagnosticStatus, transient local, value ``state``): ``refusing`` or ``stopped`` means
the commands do not act (the brakes hold the arm), so the loop stops (trigger ``actuator``, reaction
``supervisor.on_actuator``) rather than wind its integrators up against the brakes. Services ``~/emergency_stop`` and ``~/rearm`` (std_srvs/Trigger; after a
re-arm the laws and the trajectory restart from where the arm is, as after a time-source restart).
The state is on ``~/safety_state`` (diagnostic_msgs/DiagnosticStatus, reliable, transient local, so a
late subscriber gets the current state; node-private so it never clashes with arm_sim's
``safety_state``): level 0 OK / 2 ERROR, message = the reason, values ``state``, ``reason``,
``since`` (s, the stamp of the sample the state changed on), ``trigger``, ``faults``, ``stop_mode``;
the diagnostics carry the same at ERROR until reset.

Parameters: see joint_controllers.config (``ros2 param describe`` shows ranges and units). Changes
through the parameter services take effect on the next sample; invalid values are refused with the
reason (which parameter, which value, the accepted range).
"""
from __future__ import annotations

import sys
import time

import numpy as np
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray, MultiArrayDimension
from std_srvs.srv import Trigger

from basesense_ros import messages as m
from basesense_ros.lockstep import Lockstep
from basesense_ros.robot import load_model
from basesense_ros.params import ParamSet
from basesense_ros.payload import apply_payload, changed as payload_changed
from basesense_ros.qos import loop_qos
from basesense_ros.spin import main as spin_main
from joint_controllers.config import base_params, joint_configs, robot_params, supervisor, trajectory_spec
from joint_controllers.laws import ArmController
from joint_controllers.supervisor import (EST_INVALID, EST_MISSING, EST_OK, EST_UNUSED, RUNNING, SampleCheck,
                                          SupervisedArm)
from joint_controllers.trajectories import SetpointStream, build

FIELDS = ("desired", "actual", "error", "command", "tau_des", "tau_est")
ESTIMATE = "estimated_joint_torque"


class JointControllerNode(Node):
    """The ``joint_controller`` node (see the module docstring): :class:`~joint_controllers.laws.ArmController`
    (eqs 2.13-2.21) on a trajectory, answering each joint_states sample once (:class:`Lockstep`)."""

    def __init__(self, **kwargs):
        super().__init__("joint_controller", **kwargs)
        self.params = ParamSet(self, base_params(), self._on_change)
        self.model = load_model(self.params.values)
        self.params.add(robot_params(self.model, self.params["control_period"], self.params["command_delay"]))
        apply_payload(self.model, self.params.values)  # the accepted payload, in the gravity feed-forward
        self.names = self.model.joint_names
        self.order = list(self.params["joint_order"])
        self.to_order = np.array([self.names.index(n) for n in self.order])
        self.controller = ArmController(joint_configs(self.params.values, self.model))
        self.arm = SupervisedArm(self.controller, supervisor(self.params.values, self.model))
        self.newest_ns = None  # the newest joint_states stamp received (the age of a sample is from it)
        self.stale_skipped = 0  # samples never commanded: older than supervisor.max_sample_age
        self.startup_skipped = 0  # samples never commanded: start-up, without their estimate, newer ones there
        self.spec = trajectory_spec(self.params.values)
        self.trajectory = None
        self.last_sp = None  # the last setpoint used
        self.early_setpoint = None  # (indices, position, velocity) received before the first sample
        self.t0 = None  # ns, stamp of the first sample
        self.base = None
        self.last_stamp = None  # ns, last sample answered
        self.lockstep = Lockstep([ESTIMATE])
        self._estimate_uses = None  # controller.needs_estimate the two below were worked out for
        self._estimate_need, self._estimate_index = [], []
        self.answered = 0
        self.dropped = 0
        self.timeouts = 0
        self.late_setpoints = 0  # stamped setpoints that arrived after their sample
        self.stream_ns = None  # trajectory.setpoint.wait: the latest stamp the setpoint stream has reached
        self.awaiting: dict[int, tuple] = {}  # samples waiting for the stream to reach them
        qos = loop_qos()
        self.pub_cmd = self.create_publisher(Float64MultiArray, "effort_command", qos)
        self.pub_state = self.create_publisher(Float64MultiArray, "controller_state", qos)
        self.pub_diag = self.create_publisher(DiagnosticArray, "diagnostics", 10)
        self.pub_safety = self.create_publisher(DiagnosticStatus, "~/safety_state", QoSProfile(
            depth=1, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL))
        self.create_service(Trigger, "~/emergency_stop", self._srv_emergency_stop)
        self.create_service(Trigger, "~/rearm", self._srv_rearm)
        self.create_subscription(JointState, "joint_states", self._on_joint_states, qos)
        self.create_subscription(JointState, ESTIMATE, self._on_estimate, qos)
        # the actuator driver's safety state (arm_sim's, a hardware bridge's): its commands do not act while it
        # refuses or is stopped (README "Actuator safety"); transient local: the current state at once
        self.driver_state = ""
        self.create_subscription(DiagnosticStatus, "safety_state", self._on_driver_state, QoSProfile(
            depth=10, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL))
        self.create_subscription(JointState, "joint_setpoint", self._on_setpoint,
                                 QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE))
        self.create_timer(1.0, self._publish_diagnostics)
        self.create_timer(0.05, self._check_timeouts)
        laws = {n: c.law for n, c in zip(self.names, self.controller.configs)}
        self.get_logger().info(f"joint_controller: {self.params['robot']} laws {laws}, trajectory "
                               f"{self.spec.type} on {list(self.spec.joints) if self.spec.type != 'setpoint' else 'joint_setpoint'}, period "
                               f"{self.params['control_period'] * 1e3:g} ms")
        self._publish_safety()

    # ------------------------------------------------------------ parameters
    def _on_change(self, changes: dict) -> None:
        if not hasattr(self, "controller"):
            return
        values = {**self.params.values, **changes}
        configs = joint_configs(values, self.model)  # GainError (ValueError) with the reason
        spec = trajectory_spec(values)
        trajectory = self.trajectory
        if spec != self.spec:
            if isinstance(trajectory, SetpointStream) and spec.type == "setpoint":
                build(spec, self.base, self.names, self.model)  # checks the spec; keeps the setpoints
                trajectory.velocity_timeout = spec.setpoint_velocity_timeout
            elif self.base is not None:
                # a switch to setpoint starts from the current desired position (no jump back)
                base = self.last_sp.position if spec.type == "setpoint" and self.last_sp is not None else self.base
                trajectory = build(spec, base, self.names, self.model)  # ValueError with the reason
            elif spec.type != "circle":  # no start configuration yet: check the spec on a probe
                build(spec, np.zeros(len(self.names)), self.names, self.model)
        sup = supervisor(values, self.model)  # ValueError with the reason
        if payload_changed(changes):
            apply_payload(self.model, values)  # ValueError with the reason
        for i, c in enumerate(configs):
            self.controller.configure(i, c)
        self.arm.supervisor.config = sup.config
        self.spec, self.trajectory = spec, trajectory

    # ------------------------------------------------------------ input
    def _warn(self, text: str) -> None:
        self.dropped += 1
        self.get_logger().warn(text, throttle_duration_sec=1.0)

    def _on_joint_states(self, msg: JointState) -> None:
        stamp = m.stamp_ns(msg.header.stamp)
        try:
            q = m.select(msg, "position", self.names)
            if len(msg.velocity) == 0:
                v = None
            else:
                v = m.select(msg, "velocity", self.names)
            for what, x in (("position", q), ("velocity", v)):
                if x is not None and not np.all(np.isfinite(x)):
                    raise ValueError(f"joint_states.{what} holds non-finite values {x.tolist()}")
        except ValueError as err:
            self._warn(f"dropped joint_states at {stamp * 1e-9:.6f} s: {err}")
            return
        if self.last_stamp is not None and stamp > self.last_stamp:
            dt = (stamp - self.last_stamp) * 1e-9
            if abs(dt - self.params["control_period"]) > 0.01 * self.params["control_period"]:
                self.get_logger().warn(f"joint_states arrive every {dt * 1e3:.3f} ms but control_period is "
                                       f"{self.params['control_period'] * 1e3:.3f} ms: the discrete laws use "
                                       "control_period", throttle_duration_sec=5.0)
        self._answer_all(self.lockstep.require(self._needs()))
        step = self.lockstep.offer("joint_states", stamp, (q, v), time.monotonic())
        if step.restarted:  # a new run: ages count from its samples
            self.newest_ns = None
        if not step.warning:
            self.newest_ns = stamp if self.newest_ns is None else max(self.newest_ns, stamp)
        self._step("joint_states", stamp, step)
        self._check_stale()

    def _needs(self) -> list[str]:
        """The inputs a sample waits for: the estimate while a torque loop may use it."""
        return [ESTIMATE] if self.arm.needs_estimate else []

    def _age(self, stamp: int) -> float:
        return 0.0 if self.newest_ns is None else max(0.0, (self.newest_ns - stamp) * 1e-9)

    def _check_stale(self) -> None:
        """Realtime: a sample still waiting while newer ones came in for longer than max_sample_age
        stops the loop now (it no longer waits for the estimate), rather than at its estimate_timeout."""
        limit = self.arm.supervisor.config.max_sample_age
        stamp = self.lockstep.oldest_waiting
        if limit > 0 and stamp is not None and self._age(stamp) > limit:
            self.arm.supervisor.stale(stamp * 1e-9, self._age(stamp))
            self._safety_changed()
            self._release()

    def _on_estimate(self, msg: JointState) -> None:
        stamp = m.stamp_ns(msg.header.stamp)
        uses = tuple(self.controller.needs_estimate)
        if uses != self._estimate_uses:  # which joints use it: worked out once per controller set-up
            self._estimate_uses = uses
            self._estimate_need = [n for n, u in zip(self.names, uses) if u]
            self._estimate_index = [self.names.index(n) for n in self._estimate_need]
        need = self._estimate_need
        if not need:
            return  # nobody uses it
        try:
            part = m.select(msg, "effort", need)  # non-finite = invalid estimate: answered, never used
        except ValueError as err:
            self._warn(f"dropped estimated_joint_torque at {stamp * 1e-9:.6f} s: {err}")
            return
        est = np.full(len(self.names), np.nan)
        est[self._estimate_index] = part
        self._step(ESTIMATE, stamp, self.lockstep.offer(ESTIMATE, stamp, est, time.monotonic()))

    def _step(self, topic: str, stamp: int, step) -> None:
        """Act on what one message did to the lockstep answering: warn, restart, answer."""
        if step.warning:
            self._warn(step.warning)
        if step.restarted:
            self.get_logger().info(f"{topic} time went back to {stamp * 1e-9:.6f} s: restarting "
                                   "controllers and trajectory")
            self._restart()
        if step.lost:
            self.get_logger().warn(f"{len(step.lost)} joint_states samples never answered (a later one had its "
                                   "estimate first)", throttle_duration_sec=1.0)
        self._answer_all(step.answers)

    def _answer_all(self, answers) -> None:
        for a in answers:
            q, v = a.sample
            if v is None:  # backward difference of the positions received
                v = np.zeros_like(q) if a.previous is None else (q - a.previous[0]) / self.params["control_period"]
            self._answer(a.stamp, q, v, a.inputs.get(ESTIMATE), hold=bool(a.missing))
        if answers:
            self._release()

    def _release(self) -> None:
        """Answer the samples that no longer wait (the torque loops went off: no estimate needed)."""
        self._answer_all(self.lockstep.require(self._needs()))

    def _on_driver_state(self, msg: DiagnosticStatus) -> None:
        self.driver_state, since, reason = m.actuator_state(msg, self._now())
        if self.arm.supervisor.actuators(since, self.driver_state, reason):
            self._safety_changed()
            self._release()

    def _on_setpoint(self, msg: JointState) -> None:
        if self.spec.type != "setpoint":
            self._warn(f"ignored joint_setpoint: trajectory.type is '{self.spec.type}' (set "
                       "trajectory.type:=setpoint to follow setpoints)")
            return
        if self.params["trajectory.setpoint.wait"]:
            stamp = m.stamp_ns(msg.header.stamp)
            self.stream_ns = stamp if self.stream_ns is None else max(self.stream_ns, stamp)
            if not msg.name:  # the stream's progress mark, no new desired values
                self._answer_awaiting()
                return
        self._take_setpoint(msg)
        self._answer_awaiting()

    def _take_setpoint(self, msg: JointState) -> None:
        try:
            names = list(msg.name)
            unknown = [n for n in names if n not in self.names]
            if unknown:
                raise ValueError(f"unknown joints {unknown} (the arm has {self.names})")
            if len(msg.position) != len(names):
                raise ValueError(f"{len(msg.position)} positions for {len(names)} names")
            if len(msg.velocity) not in (0, len(names)):
                raise ValueError(f"{len(msg.velocity)} velocities for {len(names)} names (give one per name or none)")
            idx = [self.names.index(n) for n in names]
            pos = np.array(msg.position, dtype=float)
            vel = np.array(msg.velocity, dtype=float) if len(msg.velocity) else None
            if isinstance(self.trajectory, SetpointStream):
                t = 0.0 if self.last_stamp is None else (self.last_stamp - self.t0) * 1e-9
                at = (m.stamp_ns(msg.header.stamp) - self.t0) * 1e-9
                ahead = t < at <= t + self.params["trajectory.setpoint.max_lead"]
                if m.stamp_ns(msg.header.stamp) and t - self.params["trajectory.setpoint.max_lead"] <= at <= t:
                    self.late_setpoints += 1  # stamped for a sample already answered: used from the next
                self.trajectory.set(idx, pos, vel, t, at if ahead else None)  # ValueError with the reason
            else:  # no sample yet: the latest one is applied when the trajectory starts
                self.early_setpoint = (idx, pos, vel)
        except ValueError as err:
            self._warn(f"dropped joint_setpoint: {err}")

    def _check_timeouts(self) -> None:
        answers = self.lockstep.expire(time.monotonic(), self.params["estimate_timeout"])
        for a in answers:
            self.timeouts += 1
            self.get_logger().warn(f"no estimated_joint_torque for the sample at {a.stamp * 1e-9:.6f} s after "
                                   f"{self.params['estimate_timeout']:g} s: answered with the torque integral held "
                                   "(is ft_estimator running? it may have missed this sample)",
                                   throttle_duration_sec=1.0)
        self._answer_all(answers)
        self._check_stale()

    def _answer_awaiting(self) -> None:
        for stamp in sorted(s for s in self.awaiting if self.stream_ns is not None and s <= self.stream_ns):
            self._answer(stamp, *self.awaiting.pop(stamp))

    def _restart(self) -> None:
        self.awaiting.clear()
        self.stream_ns = None
        self.arm.reset()
        self.t0 = self.base = self.trajectory = self.last_stamp = None
        self._safety_changed()

    # ------------------------------------------------------------ control
    def _answer(self, stamp: int, q: np.ndarray, v: np.ndarray, est, hold: bool = False) -> None:
        age = self._age(stamp)
        limit = self.arm.supervisor.config.max_sample_age
        if limit > 0 and age > limit:  # never command a stale sample: stop, answer the fresh ones
            self.stale_skipped += 1
            self.arm.supervisor.stale(stamp * 1e-9, age)
            self._safety_changed()
            return
        if self.arm.supervisor.waiting and est is None and age > 0 and self.arm.needs_estimate:
            # start-up: no effort from a sample without its estimate while newer ones have come (realtime, the
            # estimator not discovered yet); lockstep's first sample (nothing newer) is answered, the arm waits
            self.startup_skipped += 1
            return
        if (self.params["trajectory.setpoint.wait"] and self.spec.type == "setpoint"
                and (self.stream_ns is None or stamp > self.stream_ns)):
            self.awaiting[stamp] = (q, v, est, hold)  # answered once the setpoint stream reaches it
            return
        if self.t0 is None:
            self.t0, self.base = stamp, q.copy()
            try:
                self.trajectory = build(self.spec, self.base, self.names, self.model)
            except ValueError as err:
                self.get_logger().error(f"trajectory cannot start ({err}); holding the start position")
                self.trajectory = build(type(self.spec)(), self.base, self.names, self.model)
            if self.early_setpoint is not None and isinstance(self.trajectory, SetpointStream):
                try:
                    self.trajectory.set(*self.early_setpoint, t=0.0)
                except ValueError as err:
                    self._warn(f"dropped joint_setpoint: {err}")
            self.early_setpoint = None
            self.last_sp = self.trajectory.sample(0.0)
        t = (stamp - self.t0) * 1e-9
        try:
            sp = self.trajectory.sample(t)
            self.last_sp = sp
        except (ValueError, RuntimeError) as err:  # e.g. IK out of reach: hold the last desired position
            self._warn(f"trajectory failed at t = {t:.3f} s ({err}); holding the last desired position")
            last = self.last_sp
            sp = type(last)(last.position, np.zeros_like(last.velocity), last.torque)
        ff = self.model.gravity_torque(q) if self.params["gravity_feedforward"] else np.zeros(len(q))
        used = np.array(self.controller.needs_estimate)
        if not self.arm.needs_estimate:
            status = EST_UNUSED
        elif est is None:
            status = EST_MISSING
        else:
            status = EST_OK if np.all(np.isfinite(est[used])) else EST_INVALID
        outs, _ = self.arm.update(SampleCheck(stamp * 1e-9, status, age), q, v, sp.position, sp.velocity,
                                  tau_est=est, tau_ff=ff, tau_ref=sp.torque)
        command = np.array([o.command for o in outs])
        self.pub_cmd.publish(m.multiarray(command[self.to_order], label="joint_order"))
        self.last_stamp = stamp
        self.answered += 1
        self.pub_state.publish(self._state_msg(stamp, sp, q, outs, est))
        self._safety_changed()

    # ------------------------------------------------------------ safety
    def _safety_changed(self) -> None:
        """After every supervisor input: publish a changed state, log it, and stop waiting for the
        estimate once the torque loops are off."""
        sup = self.arm.supervisor
        if not sup.changed:
            return
        sup.changed = False
        st = sup.status
        state, reason = sup.published
        if st.state == RUNNING:
            self.get_logger().info(f"safety: {state}: {reason}")
        else:
            self.get_logger().error(f"safety: {state}: {reason}")
        self._publish_safety()
        self._publish_diagnostics()

    def _safety_status(self) -> DiagnosticStatus:
        st = self.arm.supervisor.status
        state, reason = self.arm.supervisor.published
        return DiagnosticStatus(
            level=bytes([st.level]), name=self.get_fully_qualified_name(), message=reason,
            hardware_id=self.params["robot"],
            values=[KeyValue(key="state", value=state), KeyValue(key="reason", value=reason),
                    KeyValue(key="since", value=f"{st.since:.6f}"), KeyValue(key="trigger", value=st.trigger),
                    KeyValue(key="faults", value=str(st.faults)),
                    KeyValue(key="stop_mode", value=self.arm.supervisor.config.stop_mode)])

    def _publish_safety(self) -> None:
        self.pub_safety.publish(self._safety_status())

    def _now(self) -> float:
        return 0.0 if self.last_stamp is None else self.last_stamp * 1e-9

    def _srv_emergency_stop(self, request, response):
        response.message = self.arm.supervisor.emergency_stop(self._now(), "emergency stop (~/emergency_stop)")
        response.success = True
        self._safety_changed()
        self._release()
        return response

    def _srv_rearm(self, request, response):
        response.success, response.message = self.arm.rearm(self._now())
        if response.success:  # the laws and the trajectory start again from where the arm is
            self.awaiting.clear()
            self.stream_ns = None
            self.t0 = self.base = self.trajectory = None
        self._safety_changed()
        self._release()
        return response

    def _state_msg(self, stamp, sp, q, outs, est) -> Float64MultiArray:
        n = len(self.order)
        rows = np.zeros((len(self.names), len(FIELDS)))
        rows[:, 0], rows[:, 1] = sp.position, q
        rows[:, 2] = [o.error for o in outs]
        rows[:, 3] = [o.command for o in outs]
        rows[:, 4] = [o.tau_des for o in outs]
        mask = np.array(self.controller.needs_estimate)
        rows[:, 5] = np.where(mask, np.nan if est is None else est, np.nan)
        msg = Float64MultiArray()
        msg.layout.dim = [MultiArrayDimension(label=",".join(self.order), size=n, stride=n * len(FIELDS)),
                          MultiArrayDimension(label=",".join(FIELDS), size=len(FIELDS), stride=len(FIELDS))]
        msg.layout.data_offset = 1
        msg.data = [stamp * 1e-9] + [float(x) for x in rows[self.to_order].ravel()]
        return msg

    def _publish_diagnostics(self) -> None:
        status = DiagnosticStatus(name="joint_controller", hardware_id=self.params["robot"])
        waiting = self.lockstep.waiting + len(self.awaiting)
        status.level = DiagnosticStatus.WARN if (self.dropped or waiting) else DiagnosticStatus.OK
        status.message = (f"{self.dropped} messages dropped" if self.dropped else "ok") + \
            (f", {waiting} samples waiting for estimated_joint_torque or joint_setpoint" if waiting else "")
        if self.timeouts:
            status.level = DiagnosticStatus.WARN
            status.message += f", {self.timeouts} samples answered without their estimate (timeout)"
        if self.stale_skipped:
            status.message += f", {self.stale_skipped} stale samples never commanded"
        if self.startup_skipped:
            status.message += (f", {self.startup_skipped} start-up samples never commanded (no estimate yet, "
                               "newer samples there)")
        st = self.arm.supervisor.status
        if st.state != RUNNING:  # latched until ~/rearm
            status.level = DiagnosticStatus.ERROR
            status.message = f"{st.state}: {st.reason}; " + status.message
        status.values = [KeyValue(key="answered", value=str(self.answered)),
                         KeyValue(key="estimate_timeouts", value=str(self.timeouts)),
                         KeyValue(key="last_stamp", value="" if self.last_stamp is None else f"{self.last_stamp * 1e-9:.6f}"),
                         KeyValue(key="laws", value=",".join(c.law for c in self.controller.configs)),
                         KeyValue(key="late_setpoints", value=str(self.late_setpoints)),
                         KeyValue(key="driver_state", value=self.driver_state),
                         KeyValue(key="safety_state", value=self.arm.supervisor.published[0]),
                         KeyValue(key="safety_reason", value=self.arm.supervisor.published[1]),
                         KeyValue(key="safety_since", value=f"{st.since:.6f}")]
        self.pub_diag.publish(DiagnosticArray(status=[status]))


def main(argv=None) -> int:
    """Run the node until shutdown (``ros2 run joint_controllers joint_controller``); the exit status."""
    return spin_main("joint_controller", JointControllerNode, argv)


if __name__ == "__main__":
    sys.exit(main())
