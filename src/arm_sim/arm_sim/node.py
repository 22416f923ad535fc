"""arm_sim node: the PyBullet arm on its base F/T sensor, over DDS.

Publishes ``joint_states`` (encoder positions, backward-difference velocities, actuator effort),
``base_wrench`` (the wrench the arm exerts on the sensor, frame ``base_ft_sensor``), ``/clock``,
``diagnostics`` and ground truth on ``sim/joint_states`` (true position, velocity, effort = torque
transmitted to the links), ``sim/joint_accelerations``, ``sim/base_wrench``, ``sim/contact_force``
(the surface's force on the end effector) and, with a ``contacts_file``, ``sim/external_wrench``
(WrenchStamped: the sum of the external contacts' wrenches about the sensor centre, sensor frame) and
``sim/external_contacts`` (DiagnosticArray: one status per acting contact, name = link, message =
its entry in the file, values point and force in the sensor frame), of the period's last physics step.
Subscribes ``effort_command`` (std_msgs/Float64MultiArray in ``joint_order``, the ros2_control
JointGroupEffortController convention), saturated at each joint's effort limit.

A malformed command (wrong length, NaN or Inf) is rejected with a logged reason and the last valid
command is held; in lockstep it still answers its sample, so the graph never deadlocks.

Modes: ``lockstep`` advances one control period per published sample, on the first command that
arrives after it (deterministic for a seed); ``free`` runs as fast as possible with the latest
command; ``realtime`` at wall-clock rate.

Actuator safety (:mod:`arm_sim.actuator_gate`): a command watchdog (free, realtime), the detection of
more than one publisher on ``effort_command`` (ERROR; commands refused until one is left), an
emergency stop latched until re-armed. The safe effort (``safe_effort``) is applied at once, past
``command_delay``. The state is on ``safety_state`` (diagnostic_msgs/DiagnosticStatus, transient
local: level, name = node, message = reason, values state, since, publishers, safe_effort) and in
``diagnostics``.

Services: ``~/start`` (Trigger, lockstep without autostart), ``~/reset`` (Trigger: back to
``initial_positions`` at rest, time 0), ``~/attach_payload`` (SetBool), ``~/enable_surface`` (SetBool),
``~/emergency_stop`` (Trigger), ``~/rearm`` (Trigger).
"""
from __future__ import annotations

import sys
import time

import numpy as np
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import WrenchStamped
from rclpy.event_handler import SubscriptionEventCallbacks
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray
from std_srvs.srv import SetBool, Trigger

from arm_description import urdf_path
from arm_description.model import ArmModel
from arm_sim.actuator_gate import BRAKE_SOLVER_ITERATIONS, REFUSING, CommandGate, braked
from arm_sim.config import base_params, robot_params, sim_config
from arm_sim.simulator import ArmSimulator, Sample, validate_command
from basesense_ros import messages as m
from basesense_ros.params import ParamSet
from basesense_ros.qos import loop_qos
from basesense_ros.spin import main as spin_main
from basesense_ros.stamps import to_ns

UNKNOWN_NODE = "_NODE_NAME_UNKNOWN_"  # rmw's node name of a publisher whose participant is not discovered yet
FREE_SERVE_PERIODS = 10  # control periods between executor turns in free mode without commands
LIVE_PREFIXES = ("sensor.", "seed", "surface.", "payload.", "friction.", "effort_limits", "encoder_",
                 "valve.", "publish_ground_truth", "initial_positions")


class ArmSimNode(Node):
    def __init__(self):
        super().__init__("arm_sim")
        self.params = ParamSet(self, base_params(), self._on_change)
        self.urdf = str(urdf_path(self.params["robot"]))
        self.model = ArmModel.from_urdf(self.urdf)
        self.params.add(robot_params(self.model))
        self.joint_names = self.model.joint_names
        self._set_order(self.params["joint_order"])
        self.sim = ArmSimulator(sim_config(self.params.values, self.model, self.urdf))
        self._friction = self.sim.config.friction  # without the brakes
        self._zero = np.zeros(len(self.joint_names))
        self.command = self._zero
        self.rejected = 0
        self.refused = 0  # valid commands not applied: stopped or refusing
        self.extra = 0  # lockstep: commands for a sample already answered
        self._last_rejection = ""
        self.started = False
        lockstep = self.params["mode"] == "lockstep"
        self.gate = CommandGate(None if lockstep else self.params["command_timeout"],
                                self.params["refuse_multiple_publishers"], self.sim.sample.time)
        self._since_turn = FREE_SERVE_PERIODS  # free mode: periods since the last executor turn
        self._awaiting = False  # lockstep: a published sample waits for its command
        self.brakes = False
        self._was_safe: bool | None = None  # what the actuators were last set to
        self._published = (None, None)  # the safety status and publisher count last published
        self._messages()
        qos = loop_qos()
        self.pub_js = self.create_publisher(JointState, "joint_states", qos)
        self.pub_wrench = self.create_publisher(WrenchStamped, "base_wrench", qos)
        self.pub_clock = self.create_publisher(Clock, "/clock", qos)
        self.pub_diag = self.create_publisher(DiagnosticArray, "diagnostics", 10)
        self.pub_true_js = self.create_publisher(JointState, "sim/joint_states", qos)
        self.pub_true_acc = self.create_publisher(Float64MultiArray, "sim/joint_accelerations", qos)
        self.pub_true_wrench = self.create_publisher(WrenchStamped, "sim/base_wrench", qos)
        self.pub_contact = self.create_publisher(WrenchStamped, "sim/contact_force", qos)
        self.pub_external = self.create_publisher(WrenchStamped, "sim/external_wrench", qos)
        self.pub_external_contacts = self.create_publisher(DiagnosticArray, "sim/external_contacts", qos)
        self.pub_safety = self.create_publisher(DiagnosticStatus, "safety_state", QoSProfile(
            depth=1, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL))
        self.sub_command = self.create_subscription(
            Float64MultiArray, "effort_command", self._on_command, qos,
            event_callbacks=SubscriptionEventCallbacks(matched=self._on_matched))
        self.create_service(Trigger, "~/start", self._srv_start)
        self.create_service(Trigger, "~/reset", self._srv_reset)
        self.create_service(SetBool, "~/attach_payload", self._srv_payload)
        self.create_service(SetBool, "~/enable_surface", self._srv_surface)
        self.create_service(Trigger, "~/emergency_stop", self._srv_emergency_stop)
        self.create_service(Trigger, "~/rearm", self._srv_rearm)
        self.create_timer(1.0, self._publish_diagnostics)
        mode = self.params["mode"]
        if mode == "lockstep" and self.params["autostart"]:
            self._autostart = self.create_timer(0.05, self._try_autostart)
        elif mode == "realtime":
            self.create_timer(self.sim.config.control_period, self._advance_once)
        self._safety_changed()
        self.get_logger().info(
            f"arm_sim: {self.params['robot']} ({len(self.joint_names)} joints {self.joint_names}), "
            f"mode {mode}, control period {self.sim.config.control_period * 1e3:.1f} ms, "
            f"physics {self.params['physics_rate']:.0f} Hz, total mass {self.model.total_mass():.3f} kg")

    def compose_refusal(self) -> str | None:
        """Why this node cannot share an executor (basesense.compose), or None: free mode runs
        its own loop."""
        if self.params["mode"] == "free":
            return "mode 'free' runs its own loop; run arm_sim in a process of its own"
        return None

    def destroy_node(self):
        self.sim.close()
        return super().destroy_node()

    # ------------------------------------------------------------ parameters
    def _set_order(self, order: list[str]) -> None:
        self.order_to_urdf = np.array([order.index(n) for n in self.joint_names])

    def _on_change(self, changes: dict) -> None:
        if not hasattr(self, "sim") or not any(k.startswith(LIVE_PREFIXES) for k in changes):
            return
        values = {**self.params.values, **changes}
        config = sim_config(values, self.model, self.urdf)  # raises ValueError with the reason
        sim = self.sim
        self._friction = config.friction
        self._apply_brakes()
        sim.config.effort_limit = config.effort_limit
        sim.config.initial_positions = config.initial_positions
        sim.encoder.resolution = config.encoder_resolution
        sim.config.surface = config.surface
        if any(k.startswith(("sensor.", "seed")) for k in changes):
            sim.config.sensor = config.sensor
        if sim.config.valve is not None and config.valve is not None:
            sim.config.valve.dead_band = config.valve.dead_band
            sim.config.valve.time_constant = config.valve.time_constant
            sim.config.valve.flow_pressure_damping = config.valve.flow_pressure_damping
        if any(k.startswith("payload.") for k in changes):
            sim.set_payload(config.payload_mass)

    # ------------------------------------------------------------ commands
    def _on_command(self, msg: Float64MultiArray) -> None:
        values = None
        try:
            values = validate_command(msg.data, len(self.joint_names))[self.order_to_urdf]
        except ValueError as err:
            self.rejected += 1
            text = f"rejected effort_command: {err}; holding the last valid command"
            if text != self._last_rejection:  # a new kind of fault is always logged, repeats throttled
                self.get_logger().warn(text)
            else:
                self.get_logger().warn(text, throttle_duration_sec=1.0)
            self._last_rejection = text
        lockstep = self.params["mode"] == "lockstep" and self.started
        if lockstep and not self._answers(values is not None):
            return
        if values is not None:
            if self.gate.command(self.sim.sample.time):
                self.command = values
            else:
                self.refused += 1
            self._safety_changed()
        if lockstep:
            self._awaiting = False
            self._advance_once()

    def _answers(self, valid: bool) -> bool:
        """Lockstep: whether this command answers the sample published last. The simulation advances
        at most once per sample it published, whatever arrives: the first command after it answers it
        (a malformed one too, with the last valid command held, so a faulty controller cannot deadlock
        the loop; a refused one with the safe effort, so that time, and a scenario paced by it, goes
        on), except a malformed one while several publishers are on the topic (a stray program's,
        most likely, and no controller's answer)."""
        if not self._awaiting:
            self.extra += 1
            self.get_logger().warn(f"dropped an effort_command for a sample already answered ({self.extra} "
                                   "so far): another program publishing on effort_command?",
                                   throttle_duration_sec=1.0)
            return False
        return valid or self.gate.count <= 1

    def _advance_once(self) -> None:
        self.started = True
        if self.gate.tick(self.sim.sample.time):
            self._safety_changed()
        if self.gate.count > 1 and any(UNKNOWN_NODE in n for n in self.gate.names):
            self._publishers_changed(self.gate.count)  # a name DDS had not told yet, asked again
        self._publish(self.sim.advance(self._zero if self.gate.safe else self.command))

    def run_free(self, executor) -> None:
        """Free-running loop: advance as fast as possible with the latest command.

        Each period first takes every effort_command that has arrived, in order, straight from the
        subscription (the same :meth:`_on_command` the executor would call); an executor turn
        (building the wait set of every publisher's and subscription's events: most of a period's
        Python time, and a wait that yields the CPU on a loaded machine) runs every
        :data:`FREE_SERVE_PERIODS` periods for services, parameters and discovery events, which are
        answered that many periods later (counted in periods, not wall time, so that the share does
        not depend on the machine's load)."""
        self.started = True
        while self.free_period(executor):
            pass

    def free_period(self, executor) -> bool:
        """One turn of :meth:`run_free`; False once the context has shut down."""
        if not self.context.ok():
            return False
        self._since_turn += 1
        if self._since_turn >= FREE_SERVE_PERIODS:
            self._since_turn = 0
            executor.spin_once(timeout_sec=0.0)
            if not self.context.ok():
                return False
        self._take_pending()
        self._advance_once()
        return True

    def _take_pending(self, received_before: int | None = None):
        """Every effort_command that has arrived, in order, through :meth:`_on_command`, straight from
        the subscription; with ``received_before`` (ns, system clock) only those received before it,
        the first one received later returned untaken (None if there is none)."""
        sub = self.sub_command
        while True:
            with sub.handle:
                taken = sub.handle.take_message(sub.msg_type, sub.raw)
            if taken is None:
                return None
            if received_before is not None and taken[1]["received_timestamp"] >= received_before:
                return taken[0]
            self._on_command(taken[0])

    # ------------------------------------------------------------ safety
    def _on_matched(self, info) -> None:
        """A publisher on effort_command came or went (``info.current_count`` are matched now)."""
        self._publishers_changed(info.current_count)

    def _publishers_changed(self, count: int) -> None:
        """``count`` publishers matched: the gate learns them, named where several (a publisher's node
        name reaches us after its match, at times: it is asked again every period until known)."""
        later = None
        if count <= 1 and self.gate.state == REFUSING:
            # What has arrived may hold the departed publisher's last commands (DDS keeps a gone writer's
            # samples): all of it is taken while still refusing, so none of them reaches the actuators
            # (what arrives from now on, the driver's answers to the samples this publishes, is not).
            later = self._take_pending(received_before=time.time_ns())
        names = []
        if count > 1:
            topic = self.sub_command.topic_name
            names = sorted(f"{p.node_namespace.rstrip('/')}/{p.node_name}"
                           for p in self.get_publishers_info_by_topic(topic))
        self.gate.publishers(count, names, self.sim.sample.time)
        self._safety_changed()
        if later is not None:
            self._on_command(later)

    def _apply_brakes(self) -> None:
        on = self.gate.safe and self.params["safe_effort"] == "brake"
        self.sim.config.friction = braked(self._friction, self.params["brake_torque"]) if on else self._friction
        if on != self.brakes:
            self.sim.set_solver_iterations(BRAKE_SOLVER_ITERATIONS if on else None)
        self.brakes = on

    def _safety_changed(self) -> None:
        """After any input of the gate: brakes, power and the safety state follow it."""
        was_safe = self._was_safe
        if self.gate.safe and not was_safe:
            if was_safe is not None:  # at start the queue holds what the reset put there: zeros, or the
                self.sim.clear_pending()  # commands of a preloaded valve (valve.preload), as in the offline twin
            self.command = self._zero
        if self.gate.safe != was_safe:
            self._apply_brakes()
        self._was_safe = self.gate.safe
        status = self.gate.status
        published = self._published
        if (status, self.gate.count) == published:
            return
        self._published = (status, self.gate.count)
        if status != published[0]:
            text = f"safety: {status.state}: {status.reason}"
            if status.level >= 2:  # one call site per severity (rclpy's logger requires it)
                self.get_logger().error(text)
            else:
                self.get_logger().info(text)
        self.pub_safety.publish(self._safety_status())
        self._publish_diagnostics()

    def _safety_status(self) -> DiagnosticStatus:
        status = self.gate.status
        return DiagnosticStatus(
            level=bytes([status.level]), name=self.get_fully_qualified_name(), message=status.reason,
            hardware_id=self.params["robot"],
            values=[KeyValue(key="state", value=status.state), KeyValue(key="since", value=f"{status.since:.6f}"),
                    KeyValue(key="publishers", value=str(self.gate.count)),
                    KeyValue(key="safe_effort", value=self.params["safe_effort"] if self.gate.safe else "off")])

    def _srv_emergency_stop(self, request, response):
        response.message = self.gate.emergency_stop(self.sim.sample.time, "emergency stop (~/emergency_stop)")
        response.success = True
        self._safety_changed()
        return response

    def _srv_rearm(self, request, response):
        response.success, response.message = self.gate.rearm(self.sim.sample.time)
        self._safety_changed()
        return response

    # ------------------------------------------------------------ lockstep start
    def _try_autostart(self) -> None:
        """Start once our samples have matched readers and someone publishes commands. Links further
        down the loop (estimator -> controller) are invisible from here: a graph whose first sample
        must cross them calls ~/start once they are matched (basesense experiment does)."""
        if (self.count_publishers("effort_command") > 0 and self.gate.state != REFUSING
                and self.pub_js.get_subscription_count() >= self.params["autostart_subscribers"]):
            self._autostart.cancel()
            self._start()

    def _start(self) -> bool:
        if self.started:
            return False
        self.started = True
        self._publish(self.sim.sample)
        return True

    def _srv_start(self, request, response):
        response.success = self._start()
        response.message = "started: sample 0 published" if response.success else "already running"
        return response

    def _srv_reset(self, request, response):
        self.command = self._zero
        sample = self.sim.reset(self.sim.config.initial_positions)
        self.gate.clock_restarted(sample.time)
        response.success = True
        response.message = f"reset to {np.round(self.sim.config.initial_positions, 6).tolist()} rad at t=0"
        if self.started:
            self._publish(sample)
        return response

    def _srv_payload(self, request, response):
        mass = self.params["payload.mass"] if request.data else 0.0
        self.sim.set_payload(mass)
        response.success = True
        response.message = f"payload {'attached' if request.data else 'detached'}: {mass} kg"
        return response

    def _srv_surface(self, request, response):
        self.sim.config.surface.enabled = bool(request.data)
        response.success = True
        response.message = f"surface {'enabled' if request.data else 'disabled'}"
        return response

    # ------------------------------------------------------------ publishing
    def _messages(self) -> None:
        """The per-sample messages, built once: each sample sets only its stamp and values."""
        frame = self.params["sensor.frame"]
        self._msg_js = JointState(name=list(self.joint_names))
        self._msg_wrench = WrenchStamped()
        self._msg_clock = Clock()
        self._msg_true_js = JointState(name=list(self.joint_names))
        self._msg_true_wrench = WrenchStamped()
        self._msg_contact = WrenchStamped()
        for msg in (self._msg_wrench, self._msg_true_wrench, self._msg_contact):
            msg.header.frame_id = frame
        self._msg_frame = frame

    def _publish(self, s: Sample) -> None:
        """The sample's joint_states and base_wrench first (the lockstep loop's critical path), then
        /clock and the ground truth."""
        self._awaiting = True
        ns = to_ns(s.time)
        if self.params["sensor.frame"] != self._msg_frame:
            self._messages()
        js, wrench, clock = self._msg_js, self._msg_wrench, self._msg_clock
        m.set_stamp(js.header.stamp, ns)
        js.position, js.velocity, js.effort = m.doubles(s.position), m.doubles(s.velocity), m.doubles(s.effort)
        self.pub_js.publish(js)
        m.set_stamp(wrench.header.stamp, ns)
        _set_wrench(wrench, s.wrench)
        self.pub_wrench.publish(wrench)
        m.set_stamp(clock.clock, ns)
        self.pub_clock.publish(clock)
        if not self.params["publish_ground_truth"]:
            return
        # A ground-truth topic nobody reads is not built (with a volatile QoS a reader that joins
        # later would not get past samples anyway).
        if self.pub_true_js.get_subscription_count():
            msg = self._msg_true_js
            m.set_stamp(msg.header.stamp, ns)
            msg.position, msg.velocity = m.doubles(s.true_position), m.doubles(s.true_velocity)
            msg.effort = m.doubles(s.transmitted)
            self.pub_true_js.publish(msg)
        if self.pub_true_acc.get_subscription_count():
            self.pub_true_acc.publish(m.multiarray(s.true_acceleration))
        if self.pub_true_wrench.get_subscription_count():
            m.set_stamp(self._msg_true_wrench.header.stamp, ns)
            _set_wrench(self._msg_true_wrench, s.true_wrench)
            self.pub_true_wrench.publish(self._msg_true_wrench)
        if self.pub_contact.get_subscription_count():
            m.set_stamp(self._msg_contact.header.stamp, ns)
            _set_wrench(self._msg_contact, (*s.contact_force.tolist(), 0.0, 0.0, 0.0))
            self.pub_contact.publish(self._msg_contact)
        if self.sim.config.contacts is not None:  # only when a contacts_file scripts any
            frame, stamp = self._msg_frame, m.time_from_ns(ns)
            if self.pub_external.get_subscription_count():
                total = np.zeros(6)
                for c in s.external:
                    total += np.concatenate([c.force, np.cross(c.point, c.force)])
                self.pub_external.publish(m.wrench_stamped(total, frame, stamp))
            if self.pub_external_contacts.get_subscription_count():
                msg = DiagnosticArray(status=[DiagnosticStatus(
                    name=c.link, message=c.source, hardware_id=self.params["robot"],
                    values=[KeyValue(key="point", value=" ".join(f"{x:.9g}" for x in c.point)),
                            KeyValue(key="force", value=" ".join(f"{x:.9g}" for x in c.force))])
                    for c in s.external])
                msg.header.stamp = stamp
                self.pub_external_contacts.publish(msg)

    def _publish_diagnostics(self) -> None:
        status = DiagnosticStatus(name="arm_sim", hardware_id=self.params["robot"])
        safety = self.gate.status
        if safety.level >= 2:
            status.level, status.message = DiagnosticStatus.ERROR, safety.reason
        elif self.rejected:
            status.level, status.message = DiagnosticStatus.WARN, f"{self.rejected} commands rejected"
        else:
            status.level, status.message = DiagnosticStatus.OK, "ok"
        status.values = [KeyValue(key="mode", value=self.params["mode"]),
                         KeyValue(key="step", value=str(self.sim.step_count)),
                         KeyValue(key="sim_time", value=f"{self.sim.sample.time:.6f}"),
                         KeyValue(key="started", value=str(self.started)),
                         *self._safety_status().values,
                         KeyValue(key="rejected_commands", value=str(self.rejected)),
                         KeyValue(key="refused_commands", value=str(self.refused)),
                         KeyValue(key="extra_commands", value=str(self.extra))]
        msg = DiagnosticArray(status=[status])
        msg.header.stamp = m.to_time(self.sim.sample.time)
        self.pub_diag.publish(msg)


def _set_wrench(msg: WrenchStamped, wrench) -> None:
    """Set ``msg``'s force and torque to ``wrench`` (Fx, Fy, Fz, Mx, My, Mz)."""
    f, t = msg.wrench.force, msg.wrench.torque
    f.x, f.y, f.z, t.x, t.y, t.z = wrench.tolist() if isinstance(wrench, np.ndarray) else wrench


def main(argv=None) -> int:
    def spin(node, executor):
        node.run_free(executor) if node.params["mode"] == "free" else executor.spin()

    return spin_main("arm_sim", ArmSimNode, argv, spin=spin, close=lambda node: node.sim.close())


if __name__ == "__main__":
    sys.exit(main())
