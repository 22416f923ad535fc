"""ft_estimator over DDS with implausible wrenches (no simulator: the probe publishes a PUMA at rest):
an implausible sample is answered for its stamp with every effort NaN, diagnostics go to ERROR
naming the check at once and back to OK after the plausibility window; the reading never reaches
the tare (the estimates after it are the exact static torques). Own ROS_DOMAIN_ID, ended by pid."""
import math

import numpy as np
import pytest
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from geometry_msgs.msg import WrenchStamped
from rcl_interfaces.srv import SetParameters
from rclpy.parameter import Parameter
from rclpy.qos import QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import JointState

from arm_description import urdf_path
from arm_description.model import ArmModel
from basesense_ros import messages as m
from support.dds import NodeProcess, Probe, pid_gone

pytestmark = pytest.mark.slow
QOS = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE)
PERIOD = 8_000_000  # ns, the PUMA's control period
WINDOW = 0.05  # s, plausibility.window of the test (about 6 periods)


def _status(msg):
    for status in msg.status:
        if status.name == "ft_estimator":
            return status
    return None


def test_implausible_wrench_gives_nan_efforts_and_error_diagnostics_until_the_window(tmp_path, domain):
    model = ArmModel.from_urdf(urdf_path("puma550"))
    q = np.array([-3.1416, 0.0, -1.5708, 0.0, 0.0])
    w = model.base_wrench(q, np.zeros(5), np.zeros(5))
    g = model.gravity_torque(q)
    est = NodeProcess("ft_estimator", "ft_estimator",
                      ["--ros-args", "-p", "mode:=tare", "-p", f"plausibility.window:={WINDOW}"],
                      domain, tmp_path / "ft_estimator.log")
    probe = Probe(domain)
    got, diag = [], []
    try:
        n = probe.node
        n.create_subscription(JointState, "estimated_joint_torque", got.append, QOS)
        n.create_subscription(DiagnosticArray, "diagnostics", lambda msg: diag.append(_status(msg)), QOS)
        js_pub = n.create_publisher(JointState, "joint_states", QOS)
        w_pub = n.create_publisher(WrenchStamped, "base_wrench", QOS)
        assert probe.spin_until(lambda: js_pub.get_subscription_count() > 0 and w_pub.get_subscription_count() > 0
                                and len(diag) > 0, 20), est.output()
        out_of_range = w.copy()
        out_of_range[2] = -1e7
        mz_step = w + np.array([0, 0, 0, 0, 0, 50.0])
        # k = 0: out of range (would be the tare); k = 20: a +50 N·m Mz step (rate); k = 41: out of range
        readings = {0: out_of_range, 20: mz_step, 41: out_of_range}

        def send(k, wrench):
            stamp = m.time_from_ns(10**9 + k * PERIOD)
            js_pub.publish(m.joint_state(model.joint_names, stamp, position=q))
            w_pub.publish(m.wrench_stamped(wrench, "base_ft_sensor", stamp))
            assert probe.spin_until(lambda: len(got) == k + 1, 10), est.output()  # lockstep: one answer each

        for k in range(40):
            send(k, readings.get(k, w))
        stamps = [e.header.stamp.sec * 10**9 + e.header.stamp.nanosec for e in got]
        assert stamps == [10**9 + k * PERIOD for k in range(40)]
        for k, e in enumerate(got):
            assert list(e.name) == model.joint_names and np.allclose(e.position, q)
            if k in readings:
                assert all(math.isnan(x) for x in e.effort), (k, e.effort)
            else:  # tared on k = 1, the first plausible sample: the static torque exactly
                assert np.allclose(e.effort, g, atol=1e-9), (k, e.effort)

        levels = [(s.level, {kv.key: kv.value for kv in s.values}) for s in diag]
        errors = [d for level, d in levels if level == DiagnosticStatus.ERROR]
        first_range = next(d for d in errors if d["check"] == "range")
        assert (first_range["axis"], float(first_range["value"])) == ("force.z", -1e7)
        assert float(first_range["limit"]) < 1e7 and first_range["invalid_samples"] == "1"
        rate = next(d for d in errors if d["check"] == "rate")
        assert rate["axis"] == "torque.z" and float(rate["value"]) == pytest.approx(50.0 / 8e-3, rel=1e-6)
        assert rate["invalid_samples"] == "2"
        # ERROR -> OK -> ERROR -> OK, each OK only after the window of plausible samples
        changes = [lv for i, (lv, _) in enumerate(levels) if i == 0 or lv != levels[i - 1][0]]
        assert changes[-4:] == [DiagnosticStatus.ERROR, DiagnosticStatus.OK] * 2, levels
        ok_after = [d for level, d in levels if level == DiagnosticStatus.OK and d["invalid_samples"] == "2"]
        assert ok_after and float(ok_after[0]["last_stamp"]) >= 1.0 + 21 * PERIOD * 1e-9 + WINDOW - 1e-9
        assert "implausible base_wrench at 1.160000000 s, not used: rate check: torque.z" in est.output()

        # live: plausibility off, the out-of-range reading is used (the estimate is not NaN)
        client = n.create_client(SetParameters, "/ft_estimator/set_parameters")
        assert client.wait_for_service(timeout_sec=10)
        future = client.call_async(SetParameters.Request(
            parameters=[Parameter("plausibility.enabled", value=False).to_parameter_msg()]))
        assert probe.spin_until(future.done, 10) and future.result().results[0].successful
        send(40, w)
        send(41, out_of_range)
        assert not any(math.isnan(x) for x in got[41].effort)
        assert est.alive()
    finally:
        probe.close()
        est.stop()
        assert pid_gone(est.pid)
