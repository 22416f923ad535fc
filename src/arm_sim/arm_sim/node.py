"""arm_sim node: the PyBullet arm on its base F/T sensor, over DDS.

Publishes ``joint_states`` (encoder positions, backward-difference velocities, actuator effort),
``base_wrench`` (the wrench the arm exerts on the sensor, frame ``base_ft_sensor``), ``/clock``,
``diagnostics`` and ground truth on ``sim/joint_states`` (true position, velocity, effort = torque
transmitted to the links), ``sim/joint_accelerations``, ``sim/base_wrench``, ``sim/contact_force``.
Subscribes ``effort_command`` (std_msgs/Float64MultiArray in ``joint_order``, the ros2_control
JointGroupEffortController convention), saturated at each joint's effort limit.

A malformed command (wrong length, NaN or Inf) is rejected with a logged reason and the last valid
command is held; in lockstep it still advances the simulation, so the graph never deadlocks.

Modes: ``lockstep`` advances one control period per received command (deterministic for a seed);
``free`` runs as fast as possible with the latest command; ``realtime`` at wall-clock rate.
Services: ``~/start`` (Trigger, lockstep without autostart), ``~/reset`` (Trigger: back to
``initial_positions`` at rest, time 0), ``~/attach_payload`` (SetBool), ``~/enable_surface`` (SetBool).
"""
from __future__ import annotations

import sys

import numpy as np
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import WrenchStamped
from rclpy.node import Node
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray
from std_srvs.srv import SetBool, Trigger

from arm_description import urdf_path
from arm_description.model import ArmModel
from arm_sim.config import base_params, robot_params, sim_config
from arm_sim.simulator import ArmSimulator, Sample, validate_command
from basesense_ros import messages as m
from basesense_ros.params import ParamSet
from basesense_ros.qos import loop_qos
from basesense_ros.spin import main as spin_main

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
        self.command = np.zeros(len(self.joint_names))
        self.rejected = 0
        self._last_rejection = ""
        self.started = False
        qos = loop_qos()
        self.pub_js = self.create_publisher(JointState, "joint_states", qos)
        self.pub_wrench = self.create_publisher(WrenchStamped, "base_wrench", qos)
        self.pub_clock = self.create_publisher(Clock, "/clock", qos)
        self.pub_diag = self.create_publisher(DiagnosticArray, "diagnostics", 10)
        self.pub_true_js = self.create_publisher(JointState, "sim/joint_states", qos)
        self.pub_true_acc = self.create_publisher(Float64MultiArray, "sim/joint_accelerations", qos)
        self.pub_true_wrench = self.create_publisher(WrenchStamped, "sim/base_wrench", qos)
        self.pub_contact = self.create_publisher(WrenchStamped, "sim/contact_force", qos)
        self.create_subscription(Float64MultiArray, "effort_command", self._on_command, qos)
        self.create_service(Trigger, "~/start", self._srv_start)
        self.create_service(Trigger, "~/reset", self._srv_reset)
        self.create_service(SetBool, "~/attach_payload", self._srv_payload)
        self.create_service(SetBool, "~/enable_surface", self._srv_surface)
        self.create_timer(1.0, self._publish_diagnostics)
        mode = self.params["mode"]
        if mode == "lockstep" and self.params["autostart"]:
            self._autostart = self.create_timer(0.05, self._try_autostart)
        elif mode == "realtime":
            self.create_timer(self.sim.config.control_period, self._advance_once)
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
        sim.config.friction = config.friction
        sim.config.effort_limit = config.effort_limit
        sim.config.initial_positions = config.initial_positions
        sim.encoder.resolution = config.encoder_resolution
        sim.config.surface = config.surface
        if any(k.startswith(("sensor.", "seed")) for k in changes):
            sim.config.sensor = config.sensor
        if sim.config.valve is not None and config.valve is not None:
            sim.config.valve.dead_band = config.valve.dead_band
            sim.config.valve.time_constant = config.valve.time_constant
        if any(k.startswith("payload.") for k in changes):
            sim.set_payload(config.payload_mass)

    # ------------------------------------------------------------ commands
    def _on_command(self, msg: Float64MultiArray) -> None:
        try:
            values = validate_command(msg.data, len(self.joint_names))
            self.command = values[self.order_to_urdf]
        except ValueError as err:
            self.rejected += 1
            text = f"rejected effort_command: {err}; holding the last valid command"
            if text != self._last_rejection:  # a new kind of fault is always logged, repeats throttled
                self.get_logger().warn(text)
            else:
                self.get_logger().warn(text, throttle_duration_sec=1.0)
            self._last_rejection = text
        if self.params["mode"] == "lockstep" and self.started:
            self._advance_once()

    def _advance_once(self) -> None:
        self.started = True
        self._publish(self.sim.advance(self.command))

    def run_free(self, executor) -> None:
        """Free-running loop: advance as fast as possible, serving callbacks between periods."""
        self.started = True
        while True:
            executor.spin_once(timeout_sec=0.0)
            sample = self.sim.advance(self.command)
            if not self.context.ok():
                return
            self._publish(sample)

    # ------------------------------------------------------------ lockstep start
    def _try_autostart(self) -> None:
        """Start once our samples have matched readers and someone publishes commands. Links further
        down the loop (estimator -> controller) are invisible from here: a graph whose first sample
        must cross them calls ~/start once they are matched (basesense experiment does)."""
        if (self.count_publishers("effort_command") > 0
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
        self.command = np.zeros(len(self.joint_names))
        sample = self.sim.reset(self.sim.config.initial_positions)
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
    def _publish(self, s: Sample) -> None:
        """The sample's joint_states and base_wrench first (the lockstep loop's critical path), then
        /clock and the ground truth."""
        stamp = m.to_time(s.time)
        frame = self.params["sensor.frame"]
        self.pub_js.publish(m.joint_state(self.joint_names, stamp, s.position, s.velocity, s.effort))
        self.pub_wrench.publish(m.wrench_stamped(s.wrench, frame, stamp))
        self.pub_clock.publish(Clock(clock=stamp))
        if not self.params["publish_ground_truth"]:
            return
        # A ground-truth topic nobody reads is not built (with a volatile QoS a reader that joins
        # later would not get past samples anyway).
        if self.pub_true_js.get_subscription_count():
            self.pub_true_js.publish(m.joint_state(self.joint_names, stamp, s.true_position,
                                                   s.true_velocity, s.transmitted))
        if self.pub_true_acc.get_subscription_count():
            self.pub_true_acc.publish(m.multiarray(s.true_acceleration))
        if self.pub_true_wrench.get_subscription_count():
            self.pub_true_wrench.publish(m.wrench_stamped(s.true_wrench, frame, stamp))
        if self.pub_contact.get_subscription_count():
            self.pub_contact.publish(m.wrench_stamped(np.concatenate([s.contact_force, np.zeros(3)]),
                                                      frame, stamp))

    def _publish_diagnostics(self) -> None:
        status = DiagnosticStatus(name="arm_sim", hardware_id=self.params["robot"])
        status.level = DiagnosticStatus.WARN if self.rejected else DiagnosticStatus.OK
        status.message = f"{self.rejected} commands rejected" if self.rejected else "ok"
        status.values = [KeyValue(key="mode", value=self.params["mode"]),
                         KeyValue(key="step", value=str(self.sim.step_count)),
                         KeyValue(key="sim_time", value=f"{self.sim.sample.time:.6f}"),
                         KeyValue(key="started", value=str(self.started))]
        msg = DiagnosticArray(status=[status])
        msg.header.stamp = m.to_time(self.sim.sample.time)
        self.pub_diag.publish(msg)


def main(argv=None) -> int:
    def spin(node, executor):
        node.run_free(executor) if node.params["mode"] == "free" else executor.spin()

    return spin_main("arm_sim", ArmSimNode, argv, spin=spin, close=lambda node: node.sim.close())


if __name__ == "__main__":
    sys.exit(main())
