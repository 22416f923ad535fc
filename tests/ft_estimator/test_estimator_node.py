"""ft_estimator as its own process over DDS, next to arm_sim (another process): one estimate per wrench
with the wrench's stamp, ground truth at rest, malformed input dropped with a reason, live mode
changes, the tare service, robot_description and parameter refusal. Each test has its own
ROS_DOMAIN_ID (130-139) and ends every process by pid."""
import math
from pathlib import Path

import numpy as np
import pytest
from builtin_interfaces.msg import Time
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import WrenchStamped
from rcl_interfaces.srv import SetParameters
from rclpy.parameter import Parameter
from rclpy.qos import QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray
from std_srvs.srv import Trigger

from arm_description import urdf_path
from arm_description.model import ArmModel
from basesense_ros import messages as m
from ft_estimator import torque_map
from support.dds import NodeProcess, Probe, pid_gone

pytestmark = pytest.mark.slow
QOS = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE)
CONFIG = "config/puma550.yaml"
LORENTZ = "[5.05, 4.94, 1.30, 0.0058, 0.466, 0.068]"
UPRIGHT = "[0.0, -1.5707963, -1.5707963, 0.0, 0.0]"  # gravity torques within stiction (1.02 N·m max)


def _stamp(msg):
    return msg.header.stamp.sec * 10**9 + msg.header.stamp.nanosec


def _sim(tmp_path, domain, *params):
    args = ["--ros-args", "--params-file", CONFIG]
    for p in params:
        args += ["-p", p]
    return NodeProcess("arm_sim", "arm_sim", args, domain, tmp_path / f"arm_sim_{domain}.log")


def _estimator(tmp_path, domain, *params, params_file=None):
    args = ["--ros-args"] + (["--params-file", str(params_file)] if params_file else [])
    for p in params:
        args += ["-p", p]
    return NodeProcess("ft_estimator", "ft_estimator", args, domain, tmp_path / f"ft_estimator_{domain}.log")


def _stop(*procs):
    for p in procs:
        p.stop()
        assert pid_gone(p.pid)


def _set(probe, name, value):
    client = probe.node.create_client(SetParameters, "/ft_estimator/set_parameters")
    assert client.wait_for_service(timeout_sec=20)
    future = client.call_async(SetParameters.Request(parameters=[Parameter(name, value=value).to_parameter_msg()]))
    assert probe.spin_until(future.done, 10)
    return future.result().results[0]


def _diag(msgs):
    """The latest ft_estimator status as a dict (arm_sim publishes on the same topic)."""
    for msg in reversed(msgs):
        for status in msg.status:
            if status.name == "ft_estimator":
                return {kv.key: kv.value for kv in status.values} | {"_hw": status.hardware_id}
    return None


def test_lockstep_one_estimate_per_wrench_with_its_stamp_and_the_true_torque(tmp_path, domain):
    """arm_sim in lockstep waits for each command; the probe (the controller) commands only when the
    estimate of the last sample arrives, so every period needs exactly one estimate. The arm is held
    at rest (gravity feed-forward, no command delay, stiction on every joint)."""
    model = ArmModel.from_urdf(urdf_path("puma550"))
    q0 = np.array([-3.1416, 0.0, -1.5708, 0.0, 0.0])  # config/puma550.yaml initial_positions
    hold = model.gravity_torque(q0)
    sim = _sim(tmp_path, domain, "command_delay:=0", "encoder_resolution:=[0.0, 0.0, 0.0, 0.0, 0.0]", "friction.joint_4.model:=lorentzian",
               f"friction.joint_4.values:={LORENTZ}", "friction.joint_5.model:=lorentzian",
               f"friction.joint_5.values:={LORENTZ}")
    est = _estimator(tmp_path, domain, "mode:=static", params_file="config/ft_estimator.yaml")
    probe = Probe(domain)
    got = {"est": [], "w": [], "js": [], "truth": [], "diag": []}
    try:
        n = probe.node
        pub = []

        def on_estimate(msg):
            got["est"].append(msg)
            if len(got["est"]) < 150:
                pub[0].publish(m.multiarray(hold))

        subs = [n.create_subscription(JointState, "estimated_joint_torque", on_estimate, QOS),
                n.create_subscription(WrenchStamped, "base_wrench", got["w"].append, QOS),
                n.create_subscription(JointState, "joint_states", got["js"].append, QOS),
                n.create_subscription(JointState, "sim/joint_states", got["truth"].append, QOS)]
        n.create_subscription(DiagnosticArray, "diagnostics", got["diag"].append, QOS)
        # the sim starts once effort_command has a publisher: create it when everything else is connected
        assert probe.spin_until(lambda: all(s.get_publisher_count() > 0 for s in subs), 30), est.output()
        probe.spin_until(lambda: False, 1.5)  # discovery settles in both directions
        pub.append(n.create_publisher(Float64MultiArray, "effort_command", QOS))
        if not probe.spin_until(lambda: got["est"], 3):  # sample 0 was sent before a match: kick once
            pub[0].publish(m.multiarray(hold))
        assert probe.spin_until(lambda: len(got["est"]) >= 150, 60), sim.output() + est.output()
        probe.spin_until(lambda: False, 1.0)  # no more commands: let in-flight messages land
        stamps = [_stamp(x) for x in got["est"]]
        wrench_stamps = [_stamp(x) for x in got["w"]]
        assert len(set(stamps)) == len(stamps) == 150, "a stamp was published twice"
        # every sample from the first has its estimate, in order: none missing, none twice
        assert stamps[0] in (0, 8_000_000) and np.all(np.diff(stamps) == 8_000_000)
        # ... with the stamp of a wrench (the probe may have joined a topic a sample late)
        assert [w for w in wrench_stamps if w >= stamps[0]] == stamps
        # the estimator published once per pair and dropped nothing. (Sample 0 can be lost on both of
        # its inputs: arm_sim's lockstep autostart checks the graph, not that its writers have matched.)
        assert probe.spin_until(lambda: (d := _diag(got["diag"])) is not None and d["last_stamp"] == f"{stamps[-1] * 1e-9:.9f}", 5)
        d = _diag(got["diag"])
        assert int(d["pairs"]) - len(stamps) in (0, 1)  # 1: the probe missed the estimate of sample 0
        assert d["unpaired_wrenches"] == d["unpaired_joint_states"] == d["malformed_joint_states"] == "0"
        truth = {_stamp(x): np.array(x.effort) for x in got["truth"]}
        positions = {_stamp(x): np.array(x.position) for x in got["js"]}
        worst = 0.0
        for e in got["est"]:
            assert list(e.name) == model.joint_names
            assert np.array_equal(e.position, positions[_stamp(e)])
            t = truth[_stamp(e)]
            worst = max(worst, np.abs(np.array(e.effort) - t).max() / np.abs(t).max())
        assert worst < 1e-6, worst
        assert np.abs(truth[stamps[-1]] - hold).max() < 1e-3  # really at rest: the held gravity torque
    finally:
        probe.close()
        _stop(est, sim)


def test_malformed_input_is_dropped_with_a_reason_and_mode_changes_live(tmp_path, domain):
    """arm_sim free-running, arm at rest upright held by stiction, a 5 N·m offset on the sensor's Mz.
    static + remove_gravity reads the offset (-5 N·m on joint 1); switched live to tare it reads 0."""
    sim = _sim(tmp_path, domain, "mode:=free", f"initial_positions:={UPRIGHT}", "encoder_resolution:=[0.0, 0.0, 0.0, 0.0, 0.0]",
               "sensor.offset:=[0.0, 0.0, 0.0, 0.0, 0.0, 5.0]",
               "friction.joint_4.model:=lorentzian", f"friction.joint_4.values:={LORENTZ}",
               "friction.joint_5.model:=lorentzian", f"friction.joint_5.values:={LORENTZ}")
    # the arm at exact rest with arm_sim's noise-free sensor reads bit-identical wrenches: a frozen sensor
    # to the plausibility's frozen check (tests/ft_estimator/test_plausibility_frozen.py), off here
    est = _estimator(tmp_path, domain, "mode:=static", "remove_gravity:=true", "plausibility.frozen_check:=false")
    probe = Probe(domain)
    got, diag = [], []
    try:
        n = probe.node
        n.create_subscription(JointState, "estimated_joint_torque", got.append, QOS)
        n.create_subscription(DiagnosticArray, "diagnostics", diag.append, QOS)
        js_pub = n.create_publisher(JointState, "joint_states", QOS)
        w_pub = n.create_publisher(WrenchStamped, "base_wrench", QOS)
        assert probe.spin_until(lambda: len(got) > 50, 30), sim.output() + est.output()
        # the offset maps through A(q): -5 N·m on joint 1 and on the (vertical) wrist roll joint 4
        model = ArmModel.from_urdf(urdf_path("puma550"))
        expected = torque_map(model, np.array(got[-1].position)) @ np.array([0, 0, 0, 0, 0, 5.0])
        assert expected[0] == pytest.approx(-5.0)
        assert np.allclose(got[-1].effort, expected, atol=1e-6)

        names = ["joint_1", "joint_2", "joint_3", "joint_4", "joint_5"]
        stamp = Time(sec=1000)
        bad_js = [m.joint_state(names[:4], stamp, [0.0] * 4),  # missing joint_5
                  m.joint_state(names, stamp, [0.0, math.nan, 0.0, 0.0, 0.0]),
                  m.joint_state(names, stamp, [0.0] * 3)]  # 3 positions for 5 names
        bad_w = [m.wrench_stamped(np.array([0, 0, math.inf, 0, 0, 0]), "base_ft_sensor", stamp),
                 m.wrench_stamped(np.zeros(6), "tool0", stamp)]
        for msg in bad_js:
            js_pub.publish(msg)
        for msg in bad_w:
            w_pub.publish(msg)
        count = len(got)
        assert probe.spin_until(lambda: (d := _diag(diag)) is not None and int(d["malformed_joint_states"]) >= 3
                                and int(d["malformed_wrenches"]) >= 2, 20), est.output()
        assert probe.spin_until(lambda: len(got) > count + 50, 20), "estimates go on after the bad messages"
        log = est.output()
        assert "dropped malformed joint_states: joint_states lacks joints ['joint_5']" in log
        assert "dropped malformed base_wrench: base_wrench is not finite for ['force.z']" in log
        assert est.alive()

        refused = _set(probe, "mode", "fast")
        assert not refused.successful and "is not one of ['static', 'tare', 'dynamic']" in refused.reason
        assert _set(probe, "mode", "tare").successful
        assert probe.spin_until(lambda: abs(got[-1].effort[0]) < 1e-6, 10), got[-1]
        assert probe.spin_until(lambda: (d := _diag(diag)) is not None and d["mode"] == "tare", 5)

        client = n.create_client(Trigger, "/ft_estimator/tare")
        assert client.wait_for_service(timeout_sec=10)
        future = client.call_async(Trigger.Request())
        assert probe.spin_until(future.done, 10)
        assert future.result().success and "tared at t =" in future.result().message
        count = len(got)
        assert probe.spin_until(lambda: len(got) > count + 20, 10)
        assert np.abs(got[-1].effort).max() < 1e-6, got[-1]
    finally:
        probe.close()
        _stop(est, sim)


def test_robot_description_joint_subset_and_parameter_refusal(tmp_path, domain):
    """No simulator: the probe publishes one static testarm sample; the node loaded from a
    robot_description string estimates the chosen joints exactly; bad values are refused."""
    model = ArmModel.from_urdf(urdf_path("testarm"))
    xml = Path(urdf_path("testarm")).read_text()
    params = tmp_path / "ft_estimator.yaml"
    import yaml
    params.write_text(yaml.safe_dump({"ft_estimator": {"ros__parameters": {
        "robot_description": xml, "joints": ["joint_4", "joint_2"], "stamp_tolerance": 0.002}}}))
    est = _estimator(tmp_path, domain, params_file=params)
    probe = Probe(domain)
    got, diag = [], []
    try:
        n = probe.node
        n.create_subscription(JointState, "estimated_joint_torque", got.append, QOS)
        n.create_subscription(DiagnosticArray, "diagnostics", diag.append, QOS)
        js_pub = n.create_publisher(JointState, "joint_states", QOS)
        w_pub = n.create_publisher(WrenchStamped, "base_wrench", QOS)
        assert probe.spin_until(lambda: _diag(diag) is not None, 20), est.output()
        assert _diag(diag)["_hw"] == "robot_description"
        assert probe.spin_until(lambda: js_pub.get_subscription_count() > 0 and w_pub.get_subscription_count() > 0, 10)
        q = np.array([0.3, -0.4, 0.5, 1.0])
        w = model.base_wrench(q, np.zeros(4), np.zeros(4))
        for k in range(3):  # wrench 1.5 ms after its joint state: within the 2 ms tolerance
            js_pub.publish(m.joint_state(list(reversed(model.joint_names)), m.time_from_ns(k * 10**7),
                                         position=q[::-1]))
            w_pub.publish(m.wrench_stamped(w, "base_ft_sensor", m.time_from_ns(k * 10**7 + 1_500_000)))
        assert probe.spin_until(lambda: len(got) >= 3, 10), est.output()
        g = model.gravity_torque(q)
        for e in got:
            assert list(e.name) == ["joint_4", "joint_2"]
            assert np.allclose(e.effort, g[[3, 1]], rtol=1e-9, atol=1e-9)
            assert np.allclose(e.position, q[[3, 1]])
        assert [_stamp(e) for e in got] == [k * 10**7 + 1_500_000 for k in range(3)]
        low = _set(probe, "stamp_tolerance", -0.5)
        assert not low.successful and "out of range" in low.reason  # rclpy checks the descriptor's range
        window = _set(probe, "filter.window", 2)
        assert not window.successful and "out of range" in window.reason
        order = _set(probe, "filter.order", 5)  # window 15 > 5: fine
        assert order.successful
        clash = _set(probe, "filter.window", 4)  # 4 samples cannot fit a degree-5 polynomial
        assert not clash.successful and "must exceed the order" in clash.reason
        ro = _set(probe, "joints", ["joint_1"])
        assert not ro.successful
    finally:
        probe.close()
        _stop(est)


def test_invalid_start_up_parameters_end_the_node_with_a_reason(tmp_path, domain):
    est = _estimator(tmp_path, domain, "robot:=puma550", "joints:=[joint_1, elbow]")
    try:
        est.proc.wait(30)
    finally:
        code = est.stop()
    assert code == 2
    assert "joints: unknown joints ['elbow']" in est.output()
