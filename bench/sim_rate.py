"""Benchmark (not a test): free-running arm_sim physics steps per second, with publishing over DDS,
as a ratio to raw PyBullet stepping of the same URDF (per-step motor calls and state reads) measured
in the same run. Goal (issues 2, 15): ratio >= 0.5.

    python bench/sim_rate.py [--robot puma550] [--seconds 5]
"""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import pybullet as pb
from rclpy.qos import QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
from support.dds import NodeProcess, Probe  # noqa: E402

from arm_description import urdf_path  # noqa: E402
from arm_description.model import ArmModel  # noqa: E402
from arm_sim.config import offline_config  # noqa: E402
from arm_sim.simulator import ArmSimulator  # noqa: E402


def raw_rate(urdf: str, steps: int) -> float:
    """Physics steps/s of bare PyBullet: motor calls, one step, joint state read."""
    model = ArmModel.from_urdf(urdf)
    client = pb.connect(pb.DIRECT)
    body = pb.loadURDF(urdf, useFixedBase=True, flags=pb.URDF_USE_INERTIA_FROM_FILE, physicsClientId=client)
    names = [pb.getJointInfo(body, i, physicsClientId=client)[1].decode()
             for i in range(pb.getNumJoints(body, physicsClientId=client))]
    idx = [names.index(n) for n in model.joint_names]
    n = len(idx)
    start = time.perf_counter()
    for _ in range(steps):
        pb.setJointMotorControlArray(body, idx, pb.VELOCITY_CONTROL, targetVelocities=[0.0] * n,
                                     forces=[5.0] * n, physicsClientId=client)
        pb.setJointMotorControlArray(body, idx, pb.TORQUE_CONTROL, forces=[1.0] * n, physicsClientId=client)
        pb.stepSimulation(physicsClientId=client)
        pb.getJointStates(body, idx, physicsClientId=client)
    rate = steps / (time.perf_counter() - start)
    pb.disconnect(client)
    return rate


def library_rate(config: str, periods: int) -> float:
    cfg, model = offline_config(config)
    sim = ArmSimulator(cfg)
    cmd = model.gravity_torque(cfg.initial_positions)
    start = time.perf_counter()
    for _ in range(periods):
        sim.advance(cmd)
    rate = periods * cfg.substeps / (time.perf_counter() - start)
    sim.close()
    return rate


def node_rate(config: str, seconds: float, physics_dt: float) -> float:
    """Physics steps/s of the arm_sim node in free mode, driven by a holding command, from the sim time its joint_states stamps
    advance per wall second (counting messages would measure this process: a reader starved of CPU
    misses samples the node did publish)."""
    log = Path("/tmp/bench_sim_rate.log")
    sim = NodeProcess("arm_sim", "arm_sim", ["--ros-args", "--params-file", config, "-p", "mode:=free",
                                             "-p", "command_timeout:=10.0"], 91, log)
    probe = Probe(91)
    # A controller's stand-in: the gravity torque of the start pose every 20 ms of wall time, so the
    # arm is driven (not stopped by the watchdog: a braked arm costs the solver 10x the iterations).
    cfg, model = offline_config(config)
    hold = Float64MultiArray(data=[float(x) for x in model.gravity_torque(cfg.initial_positions)])
    pub = probe.node.create_publisher(Float64MultiArray, "effort_command", 10)
    probe.node.create_timer(0.02, lambda: pub.publish(hold))
    last = []  # (wall, sim time) of the latest sample
    qos = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE)
    probe.node.create_subscription(
        JointState, "joint_states",
        lambda m: last.append((time.perf_counter(), m.header.stamp.sec + m.header.stamp.nanosec * 1e-9)), qos)
    try:
        probe.spin_until(lambda: len(last) > 50, 30)
        w0, t0 = last[-1]
        probe.spin_until(lambda: False, seconds)
        w1, t1 = last[-1]
        return (t1 - t0) / physics_dt / (w1 - w0)
    finally:
        probe.close()
        sim.stop()


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--robot", default="puma550")
    parser.add_argument("--seconds", type=float, default=5.0)
    args = parser.parse_args()
    config = f"config/{args.robot}.yaml"
    cfg, _ = offline_config(config)
    urdf = str(urdf_path(args.robot))
    raw = raw_rate(urdf, 20000)
    lib = library_rate(config, 1000)
    node = node_rate(config, args.seconds, cfg.physics_dt)
    raw_after = raw_rate(urdf, 20000)
    raw = 0.5 * (raw + raw_after)
    print(f"{'':34s}{'steps/s':>10s}{'ratio':>8s}")
    print(f"{'raw PyBullet stepping':34s}{raw:10.0f}{1.0:8.2f}")
    print(f"{'ArmSimulator (library, no DDS)':34s}{lib:10.0f}{lib / raw:8.2f}")
    print(f"{'arm_sim node, free, publishing':34s}{node:10.0f}{node / raw:8.2f}   (goal >= 0.5)")
    print(f"sim time runs {node * cfg.physics_dt:.1f}x faster than real time")
    return 0


if __name__ == "__main__":
    sys.exit(main())
