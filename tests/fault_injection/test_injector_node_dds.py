"""The fault_injector node over DDS, as its own process: it relays every sample once, in order, as the pure
injector computes it (dropout, offset), publishes stray commands from a publisher that appears at the
fault's onset, announces every fault on ~/faults (DiagnosticArray, stamped by the sample); and
``basesense fault run`` carries out an announced kill_node on a launched graph. Own ROS_DOMAIN_ID each."""
import os
import signal
import subprocess
import sys

import numpy as np
import pytest
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import WrenchStamped
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from std_msgs.msg import Float64MultiArray

from basesense_ros import messages as m
from fault_injection import FaultInjector, load_scenario
from support.dds import ROOT, NodeProcess, Probe, pid_gone, ros_env

pytestmark = pytest.mark.slow
QOS = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE)
LATCHED = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL)
T = 8_000_000  # ns
N = 60
SCENARIO = """
seed: 1
faults:
  - {class: offset, name: mz, onset: 0.1, duration: 0.1, axis: torque.z, size: 50.0}
  - {class: dropout, name: gap, onset: 0.25, duration: 0.04}
  - {class: stray_command, name: stray, onset: 0.3, duration: 0.05, size: 7.0, joint: 1, rate: 100.0, length: 2}
"""


def _stamp(msg):
    return msg.header.stamp.sec * 10**9 + msg.header.stamp.nanosec


def test_node_relays_as_the_library_and_announces_its_faults(tmp_path, domain):
    path = tmp_path / "scenario.yaml"
    path.write_text(SCENARIO)
    wrenches = np.random.default_rng(5).normal(0.0, 10.0, (N, 6))
    injector = FaultInjector(load_scenario(path))
    expect = [injector.step(k * T, w) for k, w in enumerate(wrenches)]
    node = NodeProcess("fault_injection", "fault_injector",
                       ["--ros-args", "-p", f"scenario_file:={path}",
                        # discovery of the stray's new publisher under CI load can take above the 1 s default
                        "-p", "stray_match_timeout:=30.0"], domain, tmp_path / "injector.log")
    probe = Probe(domain)
    try:
        out, faults, stray = [], [], []
        pub = probe.node.create_publisher(WrenchStamped, "base_wrench_raw", QOS)
        sub = probe.node.create_subscription(WrenchStamped, "base_wrench", out.append, QOS)
        probe.node.create_subscription(DiagnosticArray, "/fault_injector/faults", faults.append, LATCHED)
        probe.node.create_subscription(Float64MultiArray, "effort_command", stray.append, QOS)
        assert probe.spin_until(lambda: pub.get_subscription_count() > 0 and sub.get_publisher_count() > 0
                                and faults, 30), node.output()
        assert [s.message for s in faults[0].status] == ["pending"] * 3
        assert probe.node.count_publishers("effort_command") == 0  # no stray publisher before onset
        for k, w in enumerate(wrenches):  # lockstep: the next sample once this one is through (or dropped)
            pub.publish(m.wrench_stamped(w, "base_ft_sensor", m.time_from_ns(k * T)))
            want = sum(not s.dropped for s in expect[:k + 1])
            assert probe.spin_until(lambda: len(out) >= want, 10), (k, len(out), want, node.output())
        probe.spin_until(lambda: len(faults) >= 7 and len(stray) >= 5, 30)
        relayed = [s for s in expect if not s.dropped]
        assert [_stamp(o) for o in out] == [s.stamp for s in relayed]
        assert np.array_equal([m.wrench_array(o) for o in out], [s.wrench for s in relayed])
        assert all(o.header.frame_id == "base_ft_sensor" for o in out)
        # the offset and the gap really acted (the comparison above is not of two unchanged streams)
        assert len(out) == N - 5 and out[13].wrench.torque.z == wrenches[13][5] + 50.0
        assert [c.data.tolist() for c in stray] == [[0.0, 7.0]] * 5
        # one ~/faults message per change, stamped by the sample it happened at
        changes = [(_stamp(f), [(s.name.split(": ")[1], s.message) for s in f.status if s.message != "pending"])
                   for f in faults[1:]]
        assert [c[0] for c in changes] == [13 * T, 25 * T, 32 * T, 37 * T, 38 * T, 44 * T]
        assert changes[0][1] == [("mz", "active")] and changes[1][1] == [("mz", "ended")]
        assert changes[3][1] == [("mz", "ended"), ("gap", "ended")] and ("stray", "active") in changes[4][1]
        assert changes[-1][1] == [("mz", "ended"), ("gap", "ended"), ("stray", "ended")]
        assert {kv.key: kv.value for kv in faults[-1].status[0].values} == {
            "class": "offset", "onset": "0.1", "duration": "0.1", "size": "50.0", "axis": "torque.z"}
        assert faults[-1].status[0].hardware_id == "offset"
        # the stray publisher went away with its fault, as the second program would
        assert probe.spin_until(lambda: probe.node.count_publishers("effort_command") == 0, 10)
        assert node.alive()
    finally:
        probe.close()
        node.stop()
        assert pid_gone(node.pid)


def test_basesense_fault_run_kills_the_announced_node_of_a_launched_graph(tmp_path, domain):
    from basesense.graph import Graph
    from basesense.launch import LaunchedGraph

    path = tmp_path / "kill.yaml"
    path.write_text("faults: [{class: kill_node, onset: 0.1, node: victim}]\n")
    graph = Graph.from_dict({"nodes": [{"package": "fault_injection", "executable": "fault_injector",
                                        "name": "victim"}]})
    with LaunchedGraph(graph, run_dir=tmp_path / "graph", domain_id=domain) as launched:
        victim = launched.pids["victim"]
        log = open(tmp_path / "fault_run.log", "w")
        run = subprocess.Popen([sys.executable, "-m", "basesense.cli", "fault", "run", str(path), "--run-dir",
                                str(tmp_path / "graph")], env=ros_env(domain), stdout=log, stderr=subprocess.STDOUT,
                               cwd=ROOT)
        probe = Probe(domain)
        try:
            pub = probe.node.create_publisher(WrenchStamped, "base_wrench_raw", QOS)
            assert probe.spin_until(lambda: pub.get_subscription_count() >= 2, 30), (tmp_path / "fault_run.log").read_text()
            probe.spin_until(lambda: False, 1.0)
            for k in range(20):
                pub.publish(m.wrench_stamped(np.zeros(6), "base_ft_sensor", m.time_from_ns(k * T)))
                probe.spin_until(lambda: False, 0.01)
            assert probe.spin_until(lambda: pid_gone(victim), 20), (tmp_path / "fault_run.log").read_text()
            assert launched.processes["victim"].returncode == -signal.SIGKILL
            assert run.poll() is None  # the injector of `fault run` carries on
        finally:
            probe.close()
            if run.poll() is None:
                os.kill(run.pid, signal.SIGINT)
            run.wait(20)
            log.close()
    text = (tmp_path / "fault_run.log").read_text()
    assert "kill_node-0: killed /victim" in text and "at the sample stamped 0.104000 s" in text, text
    assert run.returncode == 0, text
