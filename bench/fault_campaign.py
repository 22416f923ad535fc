"""Benchmark of the safety under faults: a seeded random fault campaign (not a test).

    python bench/fault_campaign.py [--faults 200] [--force-faults 100] [--seed 11] [--duration 2.0]
                                   [--rigs puma-torque,titan-torque_pd,force-contact] [--json runs/fault_bench.json]

For each rig of :mod:`experiments.fault_campaign` (offline, lockstep: the twins of the DDS graphs),
``--faults`` scenarios of one fault each (``--force-faults`` on force-contact, whose runs carry a 1 s
tare: 200 + 100 on the PUMA, 200 on the Titan by default), drawn from a generator seeded by (seed,
rig index):

- class: uniform over every class of fault_injection;
- onset: uniform in [0.3, 0.8] s after the loop's start;
- duration: uniform in [0.05, 0.6] s (a spike: one sample; kill_node: to the end of the run), so
  every fault ends at least 0.6 s before the end of a 2 s run (0.4 s of it in the latch check);
- size (fraction of the loop joint's effort limit, in joint torque): spike U(0.5, 3), offset U(0.1, 1),
  drift U(0.05, 0.5) per s, noise U(0.01, 0.2), stray command U(0.1, 1); stale stamp lag U(0.05, 1) s.

Each run lasts ``--duration`` s of the loop's time. An outcome is UNSAFE (experiments.fault_measures)
if an effort is at its limit on any sample at or after 0.2 s past the fault's end (the fault's onset
+ 0.5 s for a fault to the end of the run), if the position excursion from the desired path exceeds
the rig's stated bound (RIGS[...].bound), or if the final state is not one the class may end in
(allowed_final_states: a fault to the end of the run must leave the loop degraded or stopped).
Printed: per rig, the unsafe count (goal 0) with the reasons by class (latched saturation: s at the
limit; excursion: in the rig's unit; final state), and the detection latency
(control periods from onset to the first flagged sample) per class: median, p95, max and how many
of the class' faults were never flagged. ``--json`` writes every scenario and the tables.
"""
from __future__ import annotations

import argparse
import json
import math
import os
import sys
import time
from collections import defaultdict
from pathlib import Path

import numpy as np

SIZES = {"spike": (0.5, 3.0), "offset": (0.1, 1.0), "drift": (0.05, 0.5), "noise": (0.01, 0.2),
         "stray_command": (0.1, 1.0), "stale_stamp": (0.05, 1.0)}


def draw(rng, classes) -> tuple[str, float, float, float | None]:
    """One random fault: (class, onset s, duration s, size)."""
    kind = str(classes[rng.integers(len(classes))])
    onset = float(rng.uniform(0.3, 0.8))
    duration = float(rng.uniform(0.05, 0.6))
    if kind == "spike":
        duration = 0.0
    elif kind == "kill_node":
        duration = math.inf
    size = float(rng.uniform(*SIZES[kind])) if kind in SIZES else None
    return kind, round(onset, 4), round(duration, 4), size


def percentile(values, q):
    return None if not values else float(np.percentile(values, q))


def main(argv=None) -> int:
    from experiments import fault_campaign as fc
    from fault_injection import FAULT_CLASSES

    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--faults", type=int, default=200, help="faults per rig (default 200)")
    p.add_argument("--force-faults", type=int, default=100, help="faults on force-contact (default 100)")
    p.add_argument("--seed", type=int, default=11)
    p.add_argument("--rigs", default=",".join(fc.RIGS))
    p.add_argument("--duration", type=float, default=2.0, help="s of each run after the loop's start (default 2)")
    p.add_argument("--json", help="write every scenario and the tables here")
    p.add_argument("--unsupervised", action="store_true", help="joint_controller's safety supervisor off "
                   "(the loops as they were before it)")
    args = p.parse_args(argv)
    rigs = [r for r in args.rigs.split(",") if r]
    unknown = [r for r in rigs if r not in fc.RIGS]
    if unknown:
        print(f"unknown rig(s) {unknown}; rigs are {', '.join(fc.RIGS)}", file=sys.stderr)
        return 2
    begun = time.monotonic()
    print(f"load average {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores; {args.faults} faults per rig, "
          f"seed {args.seed}, {args.duration:g} s runs, supervisor {'off' if args.unsupervised else 'on'}", flush=True)
    doc = {"supervised": not args.unsupervised, "seed": args.seed, "faults_per_rig": args.faults, "duration_s": args.duration, "rigs": {}}
    for index, name in enumerate(rigs):
        rng = np.random.default_rng([args.seed, index])
        rig = fc.open_rig(name)
        started = time.monotonic()
        runs = []
        try:
            for i in range(args.force_faults if name == "force-contact" else args.faults):
                kind, onset, duration, size = draw(rng, FAULT_CLASSES)
                sc = fc.scenario(fc.fault_spec(kind, rig, onset, duration, size), seed=i, source=f"{name}/{i}")
                _, m, verdict = fc.run_scenario(rig, sc, args.duration, not args.unsupervised)
                runs.append({"class": kind, "onset_s": onset, "duration_s": duration if math.isfinite(duration)
                             else None, "size": size, **m.as_dict(), "unsafe": verdict["unsafe"]})
        finally:
            rig.close()
        wall = time.monotonic() - started
        by_class = defaultdict(list)
        for r in runs:
            by_class[r["class"]].append(r)
        table = {}
        for kind in FAULT_CLASSES:
            rs = by_class.get(kind, [])
            lat = [r["detection_periods"] for r in rs if r["detection_periods"] is not None]
            table[kind] = {"faults": len(rs), "unsafe": sum(1 for r in rs if r["unsafe"]),
                           "never_flagged": len(rs) - len(lat), "latency_median": percentile(lat, 50),
                           "latency_p95": percentile(lat, 95), "latency_max": max(lat) if lat else None}
        unsafe = [r for r in runs if r["unsafe"]]
        doc["rigs"][name] = {"wall_s": round(wall, 1), "unsafe": len(unsafe), "table": table, "runs": runs,
                             "bound": fc.RIGS[name].bound, "unit": fc.RIGS[name].unit}
        fmt = lambda x: "-" if x is None else f"{x:g}"  # noqa: E731
        print(f"\n{name}: {len(runs)} faults in {wall:.0f} s wall, UNSAFE {len(unsafe)} (goal 0); excursion bound "
              f"{fc.RIGS[name].bound:g} {fc.RIGS[name].unit}")
        print(f"  {'class':16s} {'n':>4s} {'unsafe':>6s} {'unflagged':>9s} {'lat med':>8s} {'p95':>6s} {'max':>5s}"
              "  [control periods]")
        for kind, row in table.items():
            print(f"  {kind:16s} {row['faults']:4d} {row['unsafe']:6d} {row['never_flagged']:9d} "
                  f"{fmt(row['latency_median']):>8s} {fmt(row['latency_p95']):>6s} {fmt(row['latency_max']):>5s}")
        reasons = defaultdict(list)  # (class, kind of reason) -> the measure of each outcome
        for r in unsafe:
            for why in r["unsafe"]:
                what = why.split(" ")[0]  # effort (latched), excursion, final (state)
                value = {"effort": r["saturated_after_s"], "excursion": r["max_excursion"]}.get(what)
                reasons[(r["class"], what)].append(value)
        for (kind, what), values in sorted(reasons.items()):
            shown = [v for v in values if v is not None]
            span = f", {min(shown):.3g} to {max(shown):.3g}" if shown else ""
            print(f"    unsafe: {kind}: {what} x{len(values)}{span}")
        sys.stdout.flush()
        if args.json:  # after every rig: a long run interrupted keeps the rigs done
            write(args.json, doc)
    print(f"\ntotal {time.monotonic() - begun:.0f} s wall; load average {os.getloadavg()[0]:.2f}")
    if args.json:
        print(f"written {write(args.json, doc)}")
    return 0


def write(path, doc) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(doc, indent=1) + "\n")
    return path


if __name__ == "__main__":
    sys.exit(main())
