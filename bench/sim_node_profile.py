"""Benchmark (not a test): where the time of one free-running arm_sim period goes (the node's loop:
one executor turn, the simulator's control period, the publishing of its messages), in process.

    python bench/sim_node_profile.py [--periods 2000] [--robot puma550]        # cProfile table
    python bench/sim_node_profile.py --instructions [--periods 300]            # callgrind counts

``--instructions`` runs this script twice under ``valgrind --tool=callgrind`` (set-up alone, then
set-up and the periods) and prints the difference per period: instructions executed, independent of
the machine's load (the shared 2-core machine this project runs on rarely is quiet).
"""
from __future__ import annotations

import argparse
import cProfile
import os
import pstats
import re
import subprocess
import sys
import tempfile
import time

import numpy as np

def _node(robot: str):
    import rclpy
    from rclpy.executors import SingleThreadedExecutor

    from arm_sim.node import ArmSimNode

    from basesense.ros_env import reserve_domain_id

    global _DOMAIN  # held (a lock file) for the life of this process
    _DOMAIN = reserve_domain_id()
    os.environ["ROS_DOMAIN_ID"] = str(_DOMAIN.__enter__().domain_id)
    os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    from std_msgs.msg import Float64MultiArray

    rclpy.init(args=["sim_node_profile", "--ros-args", "--params-file", f"config/{robot}.yaml",
                     "-p", "mode:=free", "-p", "command_timeout:=10.0"])
    node = ArmSimNode()
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    # A controller's stand-in in this process: one holding command (gravity at the start pose), so
    # that the arm is driven (a watchdog stop would brake it: 10x the solver iterations) and the
    # node takes the executor turn per period that it takes while someone commands it.
    driver = rclpy.create_node("driver")
    executor.add_node(driver)
    pub = driver.create_publisher(Float64MultiArray, "effort_command", 10)
    hold = node.model.gravity_torque(node.sim.config.initial_positions)
    end = time.monotonic() + 60
    while node.gate.count < 1 and time.monotonic() < end:
        executor.spin_once(timeout_sec=0.05)
    pub.publish(Float64MultiArray(data=[float(x) for x in hold]))
    while not np.any(node.command) and time.monotonic() < end:
        executor.spin_once(timeout_sec=0.05)
    if not np.any(node.command) or node.gate.safe:
        raise SystemExit("sim_node_profile: the holding command did not reach the node")
    return node, executor


def periods(node, executor, n: int) -> None:
    """``n`` turns of :meth:`ArmSimNode.run_free`'s loop."""
    if hasattr(node, "free_period"):
        for _ in range(n):
            node.free_period(executor)
        return
    for _ in range(n):  # the loop before free_period existed (for before/after comparisons)
        executor.spin_once(timeout_sec=0.0)
        node._advance_once()


def instructions(args) -> int:
    """Instructions per period: this script under callgrind with instrumentation off through the
    set-up, switched on (callgrind_control) for the periods alone."""
    with tempfile.TemporaryDirectory() as tmp:
        ready, go, done = (os.path.join(tmp, f) for f in ("ready", "go", "done"))
        out = args.keep or os.path.join(tmp, "cg.out")
        cmd = ["valgrind", "--tool=callgrind", "--instr-atstart=no", f"--callgrind-out-file={out}",
               sys.executable, __file__, "--robot", args.robot, "--periods", str(args.periods), "--plain",
               "--handshake", tmp]
        proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        while not os.path.exists(ready) and proc.poll() is None:
            time.sleep(0.5)
        subprocess.run(["callgrind_control", "-i", "on", str(proc.pid)], check=True, capture_output=True)
        open(go, "w").close()
        while not os.path.exists(done) and proc.poll() is None:
            time.sleep(0.5)
        subprocess.run(["callgrind_control", "-i", "off", str(proc.pid)], check=True, capture_output=True)
        _, err = proc.communicate()
        total = re.search(r"Collected : (\d+)", err)
        if proc.returncode != 0 or total is None:
            print(err[-2000:], file=sys.stderr)
            return 1
    per = int(total.group(1)) / args.periods
    print(f"callgrind: {per / 1e6:.3f} M instructions per free-running arm_sim period "
          f"({args.robot}, {args.periods} periods)")
    return 0


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--robot", default="puma550")
    parser.add_argument("--periods", type=int, default=2000)
    parser.add_argument("--instructions", action="store_true", help="callgrind instruction counts")
    parser.add_argument("--plain", action="store_true", help=argparse.SUPPRESS)  # run, no report
    parser.add_argument("--handshake", help=argparse.SUPPRESS)  # folder of the files --instructions waits on
    parser.add_argument("--top", type=int, default=25)
    parser.add_argument("--keep", help="--instructions: write callgrind's output file here (for callgrind_annotate)")
    args = parser.parse_args()
    if args.instructions:
        return instructions(args)
    node, executor = _node(args.robot)
    periods(node, executor, 20)  # warm caches
    if args.plain:
        if args.handshake:
            open(os.path.join(args.handshake, "ready"), "w").close()
            while not os.path.exists(os.path.join(args.handshake, "go")):
                time.sleep(0.01)
        periods(node, executor, args.periods)
        if args.handshake:
            open(os.path.join(args.handshake, "done"), "w").close()
            time.sleep(1.0)  # instrumentation is switched off from outside
        return 0
    start, cpu = time.perf_counter(), time.thread_time()
    periods(node, executor, args.periods)
    wall, cpu = time.perf_counter() - start, time.thread_time() - cpu
    steps = node.sim.config.substeps
    print(f"load {os.getloadavg()[0]:.1f}: {wall / args.periods * 1e6:.0f} us per period "
          f"({steps} physics steps) = {args.periods * steps / wall:.0f} steps/s unprofiled; "
          f"main thread CPU {cpu / args.periods * 1e6:.0f} us per period")
    prof = cProfile.Profile()
    prof.enable()
    periods(node, executor, args.periods)
    prof.disable()
    stats = pstats.Stats(prof)
    rows = sorted(stats.stats.items(), key=lambda kv: -kv[1][2])  # by own time
    total = sum(v[2] for _, v in rows)
    print(f"\ncProfile, own time per period (us; profiled total {total / args.periods * 1e6:.0f} us)\n")
    print("| function | calls/period | own us | cumulative us |\n|---|---|---|---|")
    for (file, line, name), (_, calls, own, cum, _) in rows[:args.top]:
        where = f"{os.path.basename(file)}:{line} {name}" if line else name
        print(f"| {where} | {calls / args.periods:.1f} | {own / args.periods * 1e6:.1f} | "
              f"{cum / args.periods * 1e6:.1f} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
