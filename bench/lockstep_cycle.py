"""Benchmark (not a test): cycle time of the lockstep three-process graph (arm_sim, ft_estimator,
joint_controller as separate processes over DDS) at control periods of 8 ms and 1 ms, beside the
three-hop DDS latency floor measured in the same run: a message relayed through a ring of three
rclpy processes (the same number of hops as one lockstep cycle). Goals (issue 5): at least 5x real
time at 8 ms, and a cycle within 1.5x the floor at 1 ms.

    python bench/lockstep_cycle.py [--seconds 6]
"""
from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from rclpy.qos import QoSProfile, ReliabilityPolicy
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState
from std_srvs.srv import Trigger

from basesense.experiment import graph_for
from experiments.plan import RunPlan, load_params, merge, write_params
from basesense.launch import LaunchedGraph
from basesense.ros_env import RosSession, reserve_domain_id, ros_child_env

QOS = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE)
RELAY = """
import rclpy, sys
from rclpy.qos import QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import JointState
rclpy.init()
node = rclpy.create_node(sys.argv[1])
qos = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE)
pub = node.create_publisher(JointState, sys.argv[3], qos)
node.create_subscription(JointState, sys.argv[2], pub.publish, qos)
try:
    rclpy.spin(node)
except BaseException:
    pass
"""


def ring_floor(rounds: int = 400) -> np.ndarray:
    """Round-trip times (s) of a JointState through bench -> relay_a -> relay_b -> bench (3 hops)."""
    with reserve_domain_id() as domain, tempfile.NamedTemporaryFile("w", suffix=".py") as script:
        script.write(RELAY)
        script.flush()
        env = ros_child_env(domain.domain_id)
        relays = [subprocess.Popen([sys.executable, script.name, name, a, b], env=env)
                  for name, a, b in (("relay_a", "hop0", "hop1"), ("relay_b", "hop1", "hop2"))]
        try:
            with RosSession("bench", domain.domain_id) as session:
                pub = session.node.create_publisher(JointState, "hop0", QOS)
                got = []
                session.node.create_subscription(JointState, "hop2", lambda m: got.append(time.perf_counter()), QOS)
                session.spin_until(lambda: session.node.count_subscribers("hop0") > 0
                                   and session.node.count_publishers("hop2") > 0, 30)
                session.spin_for(1.0)
                rtt = []
                msg = JointState(name=[f"joint_{i}" for i in range(5)], position=[0.0] * 5)
                for _ in range(rounds):
                    n, start = len(got), time.perf_counter()
                    pub.publish(msg)
                    session.spin_until(lambda: len(got) > n, 5)
                    rtt.append(got[-1] - start)
                return np.array(rtt)
        finally:
            for p in relays:
                p.terminate()
                p.wait(10)


def cycle(period: float, gains: str, seconds: float) -> float:
    """Mean wall time (s) of one lockstep control period of the three-process graph."""
    root = Path.cwd()
    plan = RunPlan("bench", seconds, {
        "arm_sim": merge(load_params(root / "config/puma550.yaml", "arm_sim"),
                         {"mode": "lockstep", "autostart": False, "control_period": period}),
        "ft_estimator": {"robot": "puma550", "mode": "tare", "remove_gravity": True},
        "joint_controller": load_params(root / gains, "joint_controller")})
    with tempfile.TemporaryDirectory() as tmp:
        files = write_params(Path(tmp) / "params", plan)
        clock = [0.0]
        with LaunchedGraph(graph_for(files), run_dir=Path(tmp) / "logs") as graph:
            with RosSession("bench", graph.domain_id) as session:
                session.node.create_subscription(
                    Clock, "/clock", lambda m: clock.__setitem__(0, m.clock.sec + m.clock.nanosec * 1e-9), 100)
                session.spin_until(lambda: session.node.count_subscribers("estimated_joint_torque") >= 1
                                   and session.node.count_subscribers("effort_command") >= 1, 30)
                session.spin_for(1.0)
                client = session.node.create_client(Trigger, "/arm_sim/start")
                client.wait_for_service(timeout_sec=20)
                session.call(client.call_async(Trigger.Request()), 10, "start")
                session.spin_for(1.0)
                sim0, wall0 = clock[0], time.perf_counter()
                session.spin_for(seconds)
                return (time.perf_counter() - wall0) / ((clock[0] - sim0) / period)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--seconds", type=float, default=6.0)
    args = parser.parse_args()
    floor = ring_floor()
    c8 = cycle(0.008, "config/controllers/puma550_table2_1.yaml", args.seconds)
    c1 = cycle(0.001, "config/controllers/puma550_table2_1_1ms.yaml", args.seconds)
    floor_after = ring_floor()
    med = float(np.median(np.concatenate([floor, floor_after])))
    print(f"three-hop DDS floor (ring of 3 rclpy processes): median {med * 1e3:.3f} ms, "
          f"p90 {np.percentile(np.concatenate([floor, floor_after]), 90) * 1e3:.3f} ms")
    print(f"lockstep cycle at  8 ms: {c8 * 1e3:.3f} ms = {0.008 / c8:.2f}x real time (goal >= 5x); "
          f"{c8 / med:.2f}x the floor")
    print(f"lockstep cycle at  1 ms: {c1 * 1e3:.3f} ms = {0.001 / c1:.2f}x real time; "
          f"{c1 / med:.2f}x the floor (goal <= 1.5x)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
