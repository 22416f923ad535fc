"""contact_estimator as its own process over DDS. The probe plays the arm (joint_states and base_wrench
of the PUMA at rest, seeded sensor noise, one sample at a time, each after the node's answer to the
last) and the controller's safety supervisor (a std_srvs/Trigger ``~/emergency_stop`` service): a
contact on link_2 is detected on its first sample, isolated, the stop is called before the next
sample, malformed messages are dropped with a reason, thresholds change live."""
from __future__ import annotations

import math

import numpy as np
import pytest
from builtin_interfaces.msg import Time
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from geometry_msgs.msg import PointStamped, WrenchStamped
from rcl_interfaces.srv import SetParameters
from rclpy.parameter import Parameter
from rclpy.qos import QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import JointState
from std_srvs.srv import Trigger

from arm_description import urdf_path
from arm_description.model import ArmModel
from basesense_ros import messages as m
from support.dds import NodeProcess, Probe, pid_gone

pytestmark = pytest.mark.slow
QOS = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE)
PERIOD_NS = 8_000_000
NOISE = np.array([0.5, 0.5, 0.5, 0.05, 0.05, 0.05])


def _stamp(msg) -> int:
    return msg.header.stamp.sec * 10**9 + msg.header.stamp.nanosec


def _values(msg) -> dict:
    return {kv.key: kv.value for kv in msg.status[0].values}


def test_contact_detected_isolated_and_the_stop_called_within_one_period(tmp_path, domain):
    model = ArmModel.from_urdf(urdf_path("puma550"))
    names = model.joint_names
    q = np.array([-3.1416, 0.0, -1.5708, 0.0, 0.0])
    zero = np.zeros(5)
    rest = model.base_wrench(q, zero, zero)
    # a 40 N push down on the top face of link_2's box (centre (-0.215, 0.265, 0), 0.14 m high)
    X = model.frame_placement(q, "link_2")
    top = np.asarray(X.translation) + np.asarray(X.rotation) @ np.array([-0.215, 0.265, 0.0])
    top[2] += 0.07
    F = np.array([0.0, 0.0, -40.0])
    contact = np.concatenate([F, np.cross(top, F)])
    node = NodeProcess("contact_sensing", "contact_estimator", [
        "--ros-args", "-p", "robot:=puma550", "-p", "stop_service:=/probe_controller/emergency_stop",
        "-p", "model.error:=[0.2, 0.2, 0.2, 0.05, 0.05, 0.05]", "-p", "reaction:=stop"], domain,
        tmp_path / "contact_estimator.log")
    probe = Probe(domain, "probe_controller")
    got, wrenches, points, diag, stops = [], [], [], [], []

    def on_stop(request, response):
        stops.append(len(sent))
        response.success, response.message = True, "stopped"
        return response

    sent: list[int] = []
    try:
        n = probe.node
        n.create_service(Trigger, "~/emergency_stop", on_stop)
        subs = [n.create_subscription(DiagnosticArray, "contact", got.append, QOS),
                n.create_subscription(WrenchStamped, "contact/wrench", wrenches.append, QOS),
                n.create_subscription(PointStamped, "contact/point", points.append, QOS),
                n.create_subscription(DiagnosticArray, "diagnostics", diag.append, QOS)]
        js_pub = n.create_publisher(JointState, "joint_states", QOS)
        w_pub = n.create_publisher(WrenchStamped, "base_wrench", QOS)
        assert probe.spin_until(lambda: all(s.get_publisher_count() > 0 for s in subs[:1])
                                and js_pub.get_subscription_count() > 0 and w_pub.get_subscription_count() > 0,
                                30), node.output()
        probe.spin_until(lambda: False, 1.0)
        rng = np.random.default_rng(3)
        onset = 40

        def send(k, extra=np.zeros(6)):
            stamp = m.time_from_ns(k * PERIOD_NS)
            js_pub.publish(m.joint_state(names, stamp, q))
            w_pub.publish(m.wrench_stamped(rest + extra + rng.normal(size=6) * NOISE, "base_ft_sensor", stamp))
            sent.append(k)
            assert probe.spin_until(lambda: got and _stamp(got[-1]) == k * PERIOD_NS, 10), node.output()

        for k in range(onset):
            send(k)
        assert all(_values(x)["detected"] == "False" for x in got), "false alarm at rest"
        send(onset, contact)
        v = _values(got[-1])
        assert v["detected"] == "True" and v["link"] == "link_2", v
        assert got[-1].status[0].level == DiagnosticStatus.ERROR and v["stop_requested"] == "True"
        # the stop service is called on the onset sample, before the probe sends the next one
        assert probe.spin_until(lambda: stops, 5), node.output()
        assert stops == [onset + 1]
        for k in range(onset + 1, onset + 20):
            send(k, contact)
        v = _values(got[-1])
        point = np.array([float(x) for x in v["point"].split()])
        force = np.array([float(x) for x in v["force"].split()])
        assert np.linalg.norm(point - top) < 0.01, (point, top)
        assert np.linalg.norm(force - F) < 0.05 * 40 + 0.5, force
        assert wrenches[-1].header.frame_id == points[-1].header.frame_id == "link_2"
        assert stops == [onset + 1], "the stop request is latched: called once"

        # malformed input: dropped with the reason, the node goes on
        bad = m.joint_state(names, Time(sec=100), [0.0, math.nan, 0.0, 0.0, 0.0])
        js_pub.publish(bad)
        w_pub.publish(m.wrench_stamped(np.zeros(6), "tool0", Time(sec=100)))
        assert probe.spin_until(lambda: "dropped malformed base_wrench" in node.output()
                                and "dropped malformed joint_states" in node.output(), 10)
        assert node.alive()

        # live tuning: an out-of-range value is refused with the reason, a valid one taken
        client = n.create_client(SetParameters, "/contact_estimator/set_parameters")
        assert client.wait_for_service(timeout_sec=10)
        for value, ok in ((2.0, False), (1e-6, True)):
            req = SetParameters.Request(parameters=[Parameter("detection.false_alarm_rate", value=value)
                                                    .to_parameter_msg()])
            future = client.call_async(req)
            assert probe.spin_until(future.done, 10)
            assert future.result().results[0].successful == ok, future.result().results[0].reason
        send(onset + 20, contact)
        assert float(_values(got[-1])["threshold"]) == pytest.approx(38.258, abs=0.01)  # chi2_6 at 1e-6
        assert probe.spin_until(lambda: any(s.name == "contact_estimator" and s.level == DiagnosticStatus.ERROR
                                            for d in diag for s in d.status), 5)
    finally:
        probe.close()
        node.stop()
        assert pid_gone(node.pid)


def test_compliant_reaction_sets_the_controllers_parameters(tmp_path, domain):
    """reaction compliant: on the detecting sample the node calls the controller's standard
    rcl_interfaces/srv/SetParameters with every joint on pd, kp 0, kd = compliant.damping (before the
    next sample); a refused parameter is an ERROR in diagnostics with the controller's reason."""
    import rclpy
    from rcl_interfaces.msg import SetParametersResult

    model = ArmModel.from_urdf(urdf_path("puma550"))
    names = model.joint_names
    q = np.array([-3.1416, 0.0, -1.5708, 0.0, 0.0])
    zero = np.zeros(5)
    rest = model.base_wrench(q, zero, zero)
    X = model.frame_placement(q, "link_2")
    top = np.asarray(X.translation) + np.asarray(X.rotation) @ np.array([-0.215, 0.265, 0.07])
    F = np.array([0.0, 0.0, -40.0])
    contact = np.concatenate([F, np.cross(top, F)])
    node = NodeProcess("contact_sensing", "contact_estimator", [
        "--ros-args", "-p", "robot:=puma550", "-p", "compliant_controller:=/fake_controller",
        "-p", "compliant.damping:=2.5", "-p", "model.error:=[0.2, 0.2, 0.2, 0.05, 0.05, 0.05]",
        "-p", "reaction:=compliant"], domain, tmp_path / "contact_estimator.log")
    probe = Probe(domain, "probe")
    calls, got, diag, sent = [], [], [], []
    refuse = {"on": False}

    def on_set(request, response):
        calls.append((len(sent), {p.name: Parameter.from_parameter_msg(p).value for p in request.parameters}))
        response.results = [SetParametersResult(successful=not refuse["on"], reason="" if not refuse["on"]
                                                else "controller busy") for _ in request.parameters]
        return response

    controller = rclpy.create_node("fake_controller", context=probe.context, start_parameter_services=False)
    probe.executor.add_node(controller)
    try:
        controller.create_service(SetParameters, "/fake_controller/set_parameters", on_set)
        n = probe.node
        sub = n.create_subscription(DiagnosticArray, "contact", got.append, QOS)
        n.create_subscription(DiagnosticArray, "diagnostics", diag.append, QOS)
        js_pub = n.create_publisher(JointState, "joint_states", QOS)
        w_pub = n.create_publisher(WrenchStamped, "base_wrench", QOS)
        assert probe.spin_until(lambda: sub.get_publisher_count() > 0 and js_pub.get_subscription_count() > 0
                                and w_pub.get_subscription_count() > 0, 30), node.output()
        assert probe.spin_until(lambda: controller.count_clients("/fake_controller/set_parameters") > 0, 30)
        rng = np.random.default_rng(3)

        def send(k, extra=np.zeros(6)):
            stamp = m.time_from_ns(k * PERIOD_NS)
            js_pub.publish(m.joint_state(names, stamp, q))
            w_pub.publish(m.wrench_stamped(rest + extra + rng.normal(size=6) * NOISE, "base_ft_sensor", stamp))
            sent.append(k)
            assert probe.spin_until(lambda: got and _stamp(got[-1]) == k * PERIOD_NS, 10), node.output()

        onset = 30
        for k in range(onset):
            send(k)
        assert not calls
        send(onset, contact)
        assert _values(got[-1])["detected"] == "True"
        assert probe.spin_until(lambda: calls, 10), node.output()
        when, values = calls[0]
        assert when == onset + 1  # before the next sample
        expected = {}
        for name in names:
            expected.update({f"controller.{name}": "pd", f"gains.{name}.kp": 0.0, f"gains.{name}.kd": 2.5})
        assert values == expected
        for k in range(onset + 1, onset + 5):
            send(k, contact)
        assert len(calls) == 1, "latched: called once"
        # a refused switch is an error with the controller's reason (after a clear and a new contact)
        refuse["on"] = True
        clear = n.create_client(Trigger, "/contact_estimator/clear_stop")
        assert clear.wait_for_service(timeout_sec=30)
        future = clear.call_async(Trigger.Request())
        assert probe.spin_until(future.done, 10)
        for k in range(onset + 5, onset + 25):
            send(k)  # the contact ends, the detection releases
        send(onset + 25, contact)
        assert probe.spin_until(lambda: len(calls) == 2, 10), node.output()
        assert probe.spin_until(lambda: any(s.name == "contact_estimator" and s.level == DiagnosticStatus.ERROR
                                            and "controller busy" in s.message for d in diag for s in d.status),
                                10), node.output()
    finally:
        probe.executor.remove_node(controller)
        controller.destroy_node()
        probe.close()
        node.stop()
        assert pid_gone(node.pid)
