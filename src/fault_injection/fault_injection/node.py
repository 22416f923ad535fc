"""fault_injector node: a fault scenario between any WrenchStamped source and its readers, over DDS.

Subscribes ``base_wrench_raw`` (geometry_msgs/WrenchStamped, e.g. arm_sim's ``base_wrench``
remapped, or a real F/T driver's output) and publishes each sample on ``base_wrench`` once, in
order, as :class:`fault_injection.injector.FaultInjector` makes it (unchanged while no fault acts;
not at all during a dropout). The scenario's time is the samples' stamps, so in lockstep the run is
as repeatable as without the injector.

Stray commands (``stray_command`` faults) go to ``effort_command`` (std_msgs/Float64MultiArray)
from a publisher created at the fault's onset and destroyed when it ends, as a second program
would; the sample at the onset is held until that publisher has matched a reader (at most
``stray_match_timeout`` s of wall time) and the stray commands due at a sample are published
before the sample is relayed, so they reach the command topic ahead of the command answering it.
A ``kill_node`` fault is announced (below) and carried out by the launcher (``basesense fault``).

The faults are on ``~/faults`` (diagnostic_msgs/DiagnosticArray, reliable, transient local: a
recorder joining late gets the latest): at start and whenever a fault starts or ends, one status
per fault of the scenario, WARN while it acts ("active"), OK before ("pending") and after
("ended"), its class in ``hardware_id``, its fields in ``values``; header.stamp = the stamp of the
sample at which it changed. ``diagnostics`` (1 Hz): WARN while a fault acts, samples relayed and
dropped, stray commands sent.

Parameters: ``scenario_file`` (YAML, :mod:`fault_injection.scenario`; empty: relay unchanged),
``command_length`` (entries of a stray command whose fault gives no ``length``; 0: the length of the
first command seen on ``effort_command``), ``stray_match_timeout`` (s).
"""
from __future__ import annotations

import sys
import time

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import WrenchStamped
from rclpy.duration import Duration
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from std_msgs.msg import Float64MultiArray

from basesense_ros import messages as m
from basesense_ros.param_spec import Param
from basesense_ros.params import ParamSet
from basesense_ros.qos import loop_qos
from basesense_ros.spin import main as spin_main
from fault_injection.injector import FaultInjector, Step
from fault_injection.scenario import Fault, Scenario, load_scenario

INPUT, OUTPUT, COMMANDS, FAULTS = "base_wrench_raw", "base_wrench", "effort_command", "~/faults"


def params() -> list[Param]:
    return [
        Param("scenario_file", "", "fault scenario YAML (fault_injection.scenario); empty: relay every "
              "sample unchanged", read_only=True),
        Param("command_length", 0, "entries of a stray command whose fault gives no length; 0: as the "
              "first command seen on effort_command", 0, 10000, read_only=True),
        Param("stray_match_timeout", 1.0, "wall-clock seconds the onset sample of a stray command "
              "waits for the new publisher to match a reader", 0.0, 60.0, unit="s", read_only=True),
    ]


def fault_values(fault: Fault) -> list[KeyValue]:
    """A fault's fields as diagnostic key/values (the record in the bag)."""
    values = {"class": fault.kind, "onset": fault.onset, "duration": fault.duration}
    if fault.kind in ("spike", "offset", "drift", "out_of_range", "noise", "stale_stamp", "stray_command"):
        values["size"] = fault.size
    if fault.axes:
        values["axis"] = ",".join(fault.axis_names)
    if fault.kind == "nan":
        values["value"] = fault.value
    if fault.kind == "stray_command":
        values.update(joint=fault.joint, rate=fault.rate, length="topic" if fault.length is None else fault.length)
    if fault.kind == "kill_node":
        values["node"] = fault.node
    return [KeyValue(key=k, value=str(v)) for k, v in values.items()]


class FaultInjectorNode(Node):
    def __init__(self):
        super().__init__("fault_injector")
        self.params = ParamSet(self, params())
        path = self.params["scenario_file"]
        self.scenario = load_scenario(path) if path else Scenario(source="(no scenario)")
        length = self.params["command_length"] or None
        self.injector = FaultInjector(self.scenario, length)
        self.state = {f.name: "pending" for f in self.scenario.faults}
        self.relayed = self.dropped = self.stray_sent = 0
        self.stray_pub = None
        self._retiring: list = []  # (publisher, deadline): stray publishers whose fault ended, until acked
        qos = loop_qos()
        self.pub = self.create_publisher(WrenchStamped, OUTPUT, qos)
        self.pub_faults = self.create_publisher(
            DiagnosticArray, FAULTS, QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE,
                                                durability=DurabilityPolicy.TRANSIENT_LOCAL))
        self.pub_diag = self.create_publisher(DiagnosticArray, "diagnostics", 10)
        self.create_subscription(WrenchStamped, INPUT, self._on_wrench, qos)
        needs_length = any(f.kind == "stray_command" and f.length is None for f in self.scenario.faults)
        if needs_length and length is None:
            self.create_subscription(Float64MultiArray, COMMANDS, self._on_command, qos)
        self.create_timer(1.0, self._publish_diagnostics)
        self.create_timer(0.05, self._retire_stray)
        self._publish_faults(None)
        self.get_logger().info(f"fault_injector: {self.resolve_topic_name(INPUT)} -> "
                               f"{self.resolve_topic_name(OUTPUT)}; {self.scenario.describe()}")

    def _on_command(self, msg: Float64MultiArray) -> None:
        if self.injector.command_length is None and len(msg.data):
            self.injector.command_length = len(msg.data)

    def _on_wrench(self, msg: WrenchStamped) -> None:
        try:
            step = self.injector.step(m.stamp_ns(msg.header.stamp), m.wrench_array(msg))
        except (ValueError, TypeError, OverflowError) as err:  # one bad message never ends the node
            self.dropped += 1
            self.get_logger().error(f"sample stamped {m.stamp_ns(msg.header.stamp) * 1e-9:.9f} s not relayed: {err}",
                                    throttle_duration_sec=1.0)
            return
        self._stray(step)
        if step.dropped:
            self.dropped += 1
        else:
            self.pub.publish(m.wrench_stamped(step.wrench, msg.header.frame_id, m.time_from_ns(step.stamp)))
            self.relayed += 1
        if step.started or step.ended:
            for fault in step.started:
                self.state[fault.name] = "active"
                if fault.kind == "kill_node":
                    self.get_logger().warn(f"{fault.name}: node {fault.node} is to be killed now (the "
                                           "launcher does it: basesense fault)")
            for fault in step.ended:
                self.state[fault.name] = "ended"
            self._publish_faults(m.stamp_ns(msg.header.stamp))
            self.get_logger().info(f"t = {step.t:.3f} s: " + "; ".join(
                [f"started {f.describe()}" for f in step.started] + [f"ended {f.name}" for f in step.ended]))

    def _stray(self, step: Step) -> None:
        """Publish the stray commands due at ``step`` from a publisher living while a stray fault acts."""
        stray_active = any(f.kind == "stray_command" for f in step.active)
        if step.commands and self.stray_pub is None:
            self.stray_pub = self.create_publisher(Float64MultiArray, COMMANDS, loop_qos())
            end = time.monotonic() + self.params["stray_match_timeout"]
            while self.stray_pub.get_subscription_count() == 0 and time.monotonic() < end:
                time.sleep(0.002)  # discovery runs in the middleware's threads, not in this executor
            if self.stray_pub.get_subscription_count() == 0:
                self.get_logger().warn(f"the stray command publisher matched no reader of "
                                       f"{self.resolve_topic_name(COMMANDS)} within "
                                       f"{self.params['stray_match_timeout']:g} s; publishing anyway")
        for command in step.commands:
            self.stray_pub.publish(m.multiarray(command, label="stray"))
            self.stray_sent += 1
        if not stray_active and self.stray_pub is not None:
            # Gone with its fault, once its commands are delivered: a reader that matched it late (it
            # drops a writer's samples until then) gets them by the reliable writer's repeat, which a
            # publisher destroyed at once would never send.
            self._retiring.append((self.stray_pub, time.monotonic() + self.params["stray_match_timeout"]))
            self.stray_pub = None
            self._retire_stray()

    def _retire_stray(self) -> None:
        """Destroy the ended faults' stray publishers whose commands every reader acknowledged (or
        after ``stray_match_timeout`` s)."""
        now = time.monotonic()
        for entry in list(self._retiring):
            pub, deadline = entry
            if pub.wait_for_all_acked(Duration(seconds=0)) or now >= deadline:
                self.destroy_publisher(pub)
                self._retiring.remove(entry)

    def _publish_faults(self, stamp: int | None) -> None:
        levels = {"active": DiagnosticStatus.WARN, "pending": DiagnosticStatus.OK, "ended": DiagnosticStatus.OK}
        msg = DiagnosticArray(status=[
            DiagnosticStatus(level=levels[self.state[f.name]], name=f"fault_injector: {f.name}",
                             message=self.state[f.name], hardware_id=f.kind, values=fault_values(f))
            for f in self.scenario.faults])
        msg.header.stamp = m.time_from_ns(stamp if stamp is not None else 0)
        self.pub_faults.publish(msg)

    def _publish_diagnostics(self) -> None:
        active = [n for n, s in self.state.items() if s == "active"]
        status = DiagnosticStatus(name="fault_injector", hardware_id=self.scenario.source)
        status.level = DiagnosticStatus.WARN if active else DiagnosticStatus.OK
        status.message = (f"injecting {', '.join(active)}" if active
                          else f"{len(self.scenario.faults)} fault(s), none acting")
        last = self.injector.last_stamp
        status.values = [KeyValue(key="relayed", value=str(self.relayed)),
                         KeyValue(key="dropped", value=str(self.dropped)),
                         KeyValue(key="stray_commands", value=str(self.stray_sent)),
                         KeyValue(key="t", value="none" if last is None else
                                  f"{(last - self.injector.origin) * 1e-9:.6f}"),
                         KeyValue(key="ended", value=",".join(n for n, s in self.state.items() if s == "ended"))]
        self.pub_diag.publish(DiagnosticArray(status=[status]))


def main(argv=None) -> int:
    return spin_main("fault_injector", FaultInjectorNode, argv)


if __name__ == "__main__":
    sys.exit(main())
