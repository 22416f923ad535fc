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


def _node(robot: str):
    import rclpy
    from rclpy.executors import SingleThreadedExecutor

    from arm_sim.node import ArmSimNode

    os.environ.setdefault("ROS_DOMAIN_ID", "93")
    os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    rclpy.init(args=["sim_node_profile", "--ros-args", "--params-file", f"config/{robot}.yaml",
                     "-p", "mode:=free"])
    node = ArmSimNode()
    executor = SingleThreadedExecutor()
    executor.add_node(node)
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
    counts = []
    for n in (0, args.periods):
        with tempfile.TemporaryDirectory() as tmp:
            out = os.path.join(tmp, "cg.out")
            cmd = ["valgrind", "--tool=callgrind", f"--callgrind-out-file={out}", sys.executable, __file__,
                   "--robot", args.robot, "--periods", str(n), "--plain"]
            res = subprocess.run(cmd, capture_output=True, text=True)
            total = re.search(r"Collected : (\d+)", res.stderr)
            if res.returncode != 0 or total is None:
                print(res.stderr[-2000:], file=sys.stderr)
                return 1
            counts.append(int(total.group(1)))
    per = (counts[1] - counts[0]) / args.periods
    print(f"callgrind: {per / 1e6:.2f} M instructions per free-running arm_sim period "
          f"({args.robot}, {args.periods} periods; set-up alone {counts[0] / 1e9:.2f} G)")
    return 0


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--robot", default="puma550")
    parser.add_argument("--periods", type=int, default=2000)
    parser.add_argument("--instructions", action="store_true", help="callgrind instruction counts")
    parser.add_argument("--plain", action="store_true", help=argparse.SUPPRESS)  # run, no report
    parser.add_argument("--top", type=int, default=25)
    args = parser.parse_args()
    if args.instructions:
        return instructions(args)
    node, executor = _node(args.robot)
    periods(node, executor, 20)  # warm caches
    if args.plain:
        periods(node, executor, args.periods)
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
