"""Benchmark (not a test): where the CPU time of one lockstep control period goes, per process and
per part (the simulator, each callback, each publish, the executor's own bookkeeping), for the graph
run as three processes and composed in one (bench/lockstep_cycle.py's set-up, accounted by
bench/profile_hook). CPU time of each process's main thread, microseconds per control period; the
wall time per period beside it.

    python bench/lockstep_profile.py [--seconds 6] [--only separate|composed] [--out DIR]
"""
from __future__ import annotations

import argparse
import json
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import lockstep_cycle  # noqa: E402

PERIODS = ((0.008, "config/controllers/puma550_table2_1.yaml"), (0.001, "config/controllers/puma550_table2_1_1ms.yaml"))
NESTED = ("publish ", "ArmSimulator.advance")  # inside a callback's time


def table(folder: Path, wall_per_period: float) -> list[str]:
    """Rows ``process | part | us per period`` from the hook's files in ``folder``."""
    rows = []
    for path in sorted(folder.glob("*.json")):
        data = json.loads(path.read_text())
        tot = data["totals"]
        periods = tot.get("callback effort_command", [0.0, 0])[1] or tot["callback joint_states"][1]
        per = {k: t * 1e6 / periods for k, (t, _) in tot.items()}
        callbacks = sum(v for k, v in per.items() if k.startswith("callback "))
        main = data["main_thread_cpu"] * 1e6 / periods
        bookkeeping = main - callbacks - per.get("idle (executor wait)", 0.0)
        for key in sorted(per, key=lambda k: -per[k]):
            if key == "spinning (all)":  # rclpy executor turns: callbacks and bookkeeping, shown apart
                continue
            indent = "    " if key.startswith(NESTED) else ""
            rows.append(f"| {path.stem} | {indent}{key} | {per[key]:.0f} |")
        rows.append(f"| {path.stem} | executor bookkeeping (main thread outside callbacks and waits) | {bookkeeping:.0f} |")
        rows.append(f"| {path.stem} | main thread CPU | {main:.0f} |")
        rows.append(f"| {path.stem} | process CPU, all threads (DDS too) | {data['process_cpu'] * 1e6 / periods:.0f} |")
    rows.append(f"| | wall time per period | {wall_per_period * 1e6:.0f} |")
    return rows


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--seconds", type=float, default=6.0)
    parser.add_argument("--only", choices=("separate", "composed"))
    parser.add_argument("--out", help="folder for the raw accounts (default: a temporary one)")
    args = parser.parse_args()
    out = Path(args.out) if args.out else Path(tempfile.mkdtemp(prefix="lockstep_profile-"))
    import os

    print(f"machine load (1 min): {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores; accounts in {out}")
    for mode in [args.only] if args.only else ["separate", "composed"]:
        for period, gains in PERIODS:
            folder = out / f"{mode}_{period * 1e3:g}ms"
            wall, _ = lockstep_cycle.cycle(period, gains, args.seconds, compose=mode == "composed",
                                           profile_dir=folder)
            print(f"\n### {mode}, control period {period * 1e3:g} ms (us of CPU per period)\n")
            print("| process | part | us |\n|---|---|---|")
            print("\n".join(table(folder, wall)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
