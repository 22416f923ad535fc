"""Benchmark (not a test): cycle time of the lockstep graph (arm_sim, ft_estimator, joint_controller)
at control periods of 8 ms and 1 ms, run two ways, each beside its floor measured in the same run:

- one process per node over loopback DDS, against the three-hop DDS floor: a message relayed through
  a ring of three rclpy processes (the same number of hops as one lockstep cycle);
- composed (``basesense launch --compose``: the three nodes in one process on one executor),
  against the in-process hand-off floor: the same ring as three nodes of one process on one executor.

Goals (issue 15): at least 5x real time at 8 ms, and at 1 ms a cycle within 1.5x its floor.
Nobody reads the sim/ ground truth here, so arm_sim does not build it (as in any run without a
recorder of those topics).

    python bench/lockstep_cycle.py [--seconds 6] [--only separate|composed]
"""
from __future__ import annotations

import argparse
import os
import signal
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
from basesense.launch import LaunchedGraph
from basesense.ros_env import RosSession, reserve_domain_id, ros_child_env
from experiments.plan import RunPlan, load_params, merge, write_params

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
    while rclpy.ok():  # a bounded wait: see basesense_ros.spin
        rclpy.spin_once(node, timeout_sec=0.1)
except BaseException:
    pass
"""
HOPS = (("relay_a", "hop0", "hop1"), ("relay_b", "hop1", "hop2"))
PROFILE_HOOK = Path(__file__).resolve().parent / "profile_hook"


def _ring(session: RosSession, pub, got: list, rounds: int, spin) -> np.ndarray:
    msg = JointState(name=[f"joint_{i}" for i in range(5)], position=[0.0] * 5)
    rtt = []
    for _ in range(rounds):
        n, start = len(got), time.perf_counter()
        pub.publish(msg)
        spin(lambda: len(got) > n)
        rtt.append(got[-1] - start)
    return np.array(rtt)


def ring_floor(rounds: int = 400) -> np.ndarray:
    """Round-trip times (s) of a JointState through bench -> relay_a -> relay_b -> bench (3 hops)."""
    with reserve_domain_id() as domain, tempfile.NamedTemporaryFile("w", suffix=".py") as script:
        script.write(RELAY)
        script.flush()
        env = ros_child_env(domain.domain_id)
        relays = [subprocess.Popen([sys.executable, script.name, name, a, b], env=env) for name, a, b in HOPS]
        try:
            with RosSession("bench", domain.domain_id) as session:
                pub = session.node.create_publisher(JointState, "hop0", QOS)
                got = []
                session.node.create_subscription(JointState, "hop2", lambda m: got.append(time.perf_counter()), QOS)
                session.spin_until(lambda: session.node.count_subscribers("hop0") > 0
                                   and session.node.count_publishers("hop2") > 0, 30)
                session.spin_for(1.0)
                return _ring(session, pub, got, rounds, lambda done: session.spin_until(done, 5))
        finally:
            for p in relays:
                p.terminate()
                p.wait(10)


def inprocess_floor(rounds: int = 400) -> np.ndarray:
    """Round-trip times (s) of the same ring with the two relays as nodes of this process, on the
    bench's own executor: three in-process hand-offs."""
    with reserve_domain_id() as domain, RosSession("bench", domain.domain_id) as session:
        import rclpy

        relays = []
        for name, a, b in HOPS:
            node = rclpy.create_node(name, context=session.context)
            pub = node.create_publisher(JointState, b, QOS)
            node.create_subscription(JointState, a, pub.publish, QOS)
            session.executor.add_node(node)
            relays.append(node)
        try:
            pub = session.node.create_publisher(JointState, "hop0", QOS)
            got = []
            session.node.create_subscription(JointState, "hop2", lambda m: got.append(time.perf_counter()), QOS)
            session.spin_until(lambda: session.node.count_subscribers("hop0") > 0
                               and session.node.count_publishers("hop2") > 0, 30)
            session.spin_for(1.0)
            return _ring(session, pub, got, rounds, lambda done: session.spin_until(done, 5))
        finally:
            for node in relays:
                session.executor.remove_node(node)
                node.destroy_node()


def _plan(period: float, gains: str) -> RunPlan:
    root = Path.cwd()
    return RunPlan("bench", 0.0, {
        "arm_sim": merge(load_params(root / "config/puma550.yaml", "arm_sim"),
                         {"mode": "lockstep", "autostart": False, "control_period": period}),
        "ft_estimator": {"robot": "puma550", "mode": "tare", "remove_gravity": True},
        "joint_controller": load_params(root / gains, "joint_controller")})


def cycle(period: float, gains: str, seconds: float, compose: bool = False,
          profile_dir: Path | None = None) -> tuple[float, dict]:
    """Mean wall time (s) of one lockstep control period, and with ``profile_dir`` each process's
    time accounts over the measured window (bench/profile_hook)."""
    with tempfile.TemporaryDirectory() as tmp:
        files = write_params(Path(tmp) / "params", _plan(period, gains))
        graph = graph_for(files)
        if profile_dir is not None:
            profile_dir.mkdir(parents=True, exist_ok=True)
            graph.env["PYTHONPATH"] = os.pathsep.join([str(PROFILE_HOOK), os.environ.get("PYTHONPATH", "")])
            if compose:
                graph.env["BASESENSE_PROFILE"] = str(profile_dir / "composed.json")
            else:
                for node in graph.nodes:
                    node.env["BASESENSE_PROFILE"] = str(profile_dir / f"{node.name}.json")
        clock = [0.0]
        with LaunchedGraph(graph, run_dir=Path(tmp) / "logs", **({"compose": True} if compose else {})) as launched:
            with RosSession("bench", launched.domain_id) as session:
                session.node.create_subscription(
                    Clock, "/clock", lambda m: clock.__setitem__(0, m.clock.sec + m.clock.nanosec * 1e-9), 100)
                session.spin_until(lambda: session.node.count_subscribers("estimated_joint_torque") >= 1
                                   and session.node.count_subscribers("effort_command") >= 1, 30)
                session.spin_for(1.0)
                client = session.node.create_client(Trigger, "/arm_sim/start")
                client.wait_for_service(timeout_sec=20)
                session.call(client.call_async(Trigger.Request()), 10, "start")
                session.spin_for(1.0)
                pids = sorted(set(launched.pids.values()))
                if profile_dir is not None:
                    for pid in pids:
                        os.kill(pid, signal.SIGUSR1)
                sim0, wall0 = clock[0], time.perf_counter()
                session.spin_for(seconds)
                wall, periods = time.perf_counter() - wall0, (clock[0] - sim0) / period
                if profile_dir is not None:
                    for pid in pids:
                        os.kill(pid, signal.SIGUSR2)
                    session.spin_for(0.5)
                return wall / periods, {"periods": periods, "wall": wall}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--seconds", type=float, default=6.0)
    parser.add_argument("--only", choices=("separate", "composed"))
    args = parser.parse_args()
    modes = [args.only] if args.only else ["separate", "composed"]
    floors = {"separate": [ring_floor()] if "separate" in modes else [],
              "composed": [inprocess_floor()] if "composed" in modes else []}
    cycles = {}
    for mode in modes:
        for period, gains in ((0.008, "config/controllers/puma550_table2_1.yaml"),
                              (0.001, "config/controllers/puma550_table2_1_1ms.yaml")):
            cycles[mode, period] = cycle(period, gains, args.seconds, compose=mode == "composed")[0]
    if "separate" in modes:
        floors["separate"].append(ring_floor())
    if "composed" in modes:
        floors["composed"].append(inprocess_floor())
    print(f"machine load (1 min): {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores")
    for mode in modes:
        rtt = np.concatenate(floors[mode])
        med = float(np.median(rtt))
        what = ("three-hop DDS floor (ring of 3 rclpy processes)" if mode == "separate"
                else "in-process hand-off floor (ring of 3 nodes, one process, one executor)")
        print(f"{mode}: {what}: median {med * 1e3:.3f} ms, p90 {np.percentile(rtt, 90) * 1e3:.3f} ms")
        c8, c1 = cycles[mode, 0.008], cycles[mode, 0.001]
        print(f"  lockstep cycle at 8 ms: {c8 * 1e3:.3f} ms = {0.008 / c8:.2f}x real time (goal >= 5x); "
              f"{c8 / med:.2f}x the floor")
        print(f"  lockstep cycle at 1 ms: {c1 * 1e3:.3f} ms = {0.001 / c1:.2f}x real time; "
              f"{c1 / med:.2f}x the floor (goal <= 1.5x)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
