"""Experiment ``contact-detection`` (issue 14), on the offline twin (:mod:`experiments.contact_twin`).

For the PUMA 550 and the Titan II, with the issue's sensor noise (0.5 N, 0.05 N·m), quantized encoders
and the estimator on identified parameters (`basesense identify inertial` on the simulator, experiments.contact_ident)
with its band fitted on another run:

- free motion: the detection statistic over every position experiment's motion and a multi-joint
  motion at 60 deg/s (no contact): false alarms and the largest statistic / threshold;
- random contacts (random link, point on its collision geometry, direction, 10-100 N) during each
  position experiment's motion: detection, isolation, identification;
- detection latency against force size (2-100 N) and joint speed (rest, 5, 20, 60 deg/s);
- isolation and identification over ``--contacts`` random contacts in a 20 deg/s (PUMA) / 5 deg/s
  (Titan) multi-joint motion.

    python -m experiments.contact_experiment [--out runs] [--contacts 200] [--seed 1]
    basesense experiment contact-detection

Writes ``runs/contact-detection-<stamp>/results.json`` (schema ``experiments.results/1``, one
"controller" row per arm, the latency tables under ``tables``), ``latency.png`` and ``residual.png``;
``basesense report`` shows it.
"""
from __future__ import annotations

import argparse
import sys
import time
from datetime import datetime, timezone
from pathlib import Path

import numpy as np

from experiments import contact_twin as ct
from experiments import results

NAME = "contact-detection"
DESCRIPTION = ("Whole-arm contact sensing from the base sensor alone (issue 14): no false alarm in free motion, "
               "detection latency, isolation on the links' collision geometry and force identification, PUMA "
               "and Titan II on the offline twin with identified parameters and the issue's sensor noise")
FORCES = (2.0, 5.0, 10.0, 20.0, 50.0, 100.0)
SPEEDS = (0.0, 5.0, 20.0, 60.0)
ISOLATION_SPEED = {"puma550": 20.0, "titan2": 5.0}


def _motion(robot: str, speed: float):
    return ct.fast_motion(robot, speed if speed > 0 else 1e-9)


def free_motion(robot: str, motions, seed: int) -> dict:
    """{motion: largest statistic / threshold} and the false alarms of each free motion."""
    from contact_sensing.estimator import ContactConfig, ContactEstimator

    r = ct.rig(robot)
    out = {}
    for i, motion in enumerate(motions):
        est = ContactEstimator(None, r.geometry, ContactConfig(reaction="none", guard=ct.guard(r)))
        free = ct.residual_run(r, motion, seed + i)
        worst, alarms = 0.0, 0
        for k in range(ct.TARE, motion.t.size):
            s = est.step(motion.q[k], free[k])
            worst = max(worst, s.statistic / s.threshold)
            alarms += s.onset
        out[motion.name] = {"worst_ratio": worst, "false_alarms": alarms, "samples": int(motion.t.size),
                            "max_speed_deg_s": motion.max_speed_deg_s}
    return out


def trials(robot: str, motion, n: int, seed: int, forces=(10.0, 100.0), post: int = 24) -> list[dict]:
    """``n`` random contacts during ``motion``, each judged ``post`` samples after its onset."""
    r = ct.rig(robot)
    free = ct.residual_run(r, motion, seed)
    rng = np.random.default_rng(seed)
    return [ct.contact_trial(r, motion, free, *ct.random_contact(r.geometry, motion, rng, forces), post=post)
            for _ in range(n)]


def summarize(tr: list[dict]) -> dict:
    """Detection, isolation and identification figures of a list of trials."""
    detected = [t for t in tr if t["latency"] is not None]
    iso = [(t, t["state"].isolation) for t in detected if t["state"].isolation is not None]
    clear = [(t, i) for t, i in iso if not i.ambiguous]
    amb = [(t, i) for t, i in iso if i.ambiguous]
    right = [(t, i) for t, i in clear if i.link == t["link"]]
    errors = [float(np.linalg.norm(i.point - t["point"])) for t, i in right]
    ferr = [float(np.linalg.norm(i.force - t["force"])) <= 0.05 * float(np.linalg.norm(t["force"])) + 0.5
            for t, i in iso]
    return {"contacts": len(tr), "detected": len(detected) / max(len(tr), 1),
            "false_alarms": sum(t["false_alarm"] for t in tr),
            "latency_median": float(np.median([t["latency"] for t in detected])) if detected else float("nan"),
            "latency_max": float(max(t["latency"] for t in detected)) if detected else float("nan"),
            "ambiguous": len(amb) / max(len(iso), 1),
            "correct_link": len(right) / max(len(clear), 1),
            "true_link_among_ambiguous": (np.mean([t["link"] in [c.link for c in i.candidates] for t, i in amb])
                                          if amb else 1.0),
            "point_error_median_mm": 1e3 * float(np.median(errors)) if errors else float("nan"),
            "point_error_p90_mm": 1e3 * float(np.percentile(errors, 90)) if errors else float("nan"),
            "force_within_tolerance": float(np.mean(ferr)) if ferr else float("nan")}


def latency_table(robot: str, per_cell: int, seed: int) -> list[list]:
    """Rows (speed, force, median latency [periods], worst, detected within 30 periods)."""
    rows = []
    for speed in SPEEDS:
        motion = _motion(robot, speed)
        r = ct.rig(robot)
        free = ct.residual_run(r, motion, seed)
        rng = np.random.default_rng(seed + int(speed))
        for force in FORCES:
            lat = []
            for _ in range(per_cell):
                c, k0 = ct.random_contact(r.geometry, motion, rng, (force, force))
                t = ct.contact_trial(r, motion, free, c, k0, post=30)
                lat.append(np.inf if t["latency"] is None else t["latency"])
            lat = np.array(lat)
            ok = np.isfinite(lat)
            rows.append([speed, force, float(np.median(lat)) if ok.mean() > 0.5 else None,
                         float(lat.max()) if ok.all() else None, float(ok.mean())])
    return rows


def _plots(run_dir: Path, tables: dict) -> list[str]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, len(tables), figsize=(5 * len(tables), 4), squeeze=False)
    for ax, (robot, rows) in zip(axes[0], tables.items()):
        for speed in SPEEDS:
            sel = [row for row in rows if row[0] == speed]
            ax.plot([row[1] for row in sel], [row[4] for row in sel], "o-", label=f"{speed:g} deg/s")
        ax.set_xscale("log")
        ax.set_xlabel("contact force [N]")
        ax.set_ylabel("detected within 30 periods")
        ax.set_title(robot)
        ax.legend()
    fig.tight_layout()
    fig.savefig(run_dir / "latency.png", dpi=100)
    plt.close(fig)
    r = ct.rig("puma550")
    motion = _motion("puma550", 20.0)
    contact = ct.Contact("link_3", np.array([0.05, -0.0985, -0.2]), np.array([-20.0, 0.0, 0.0]), 3.0, 1.0)
    res = ct.residual_run(r, motion, 5, [contact])
    t = motion.t
    w = np.array([x.wrench for x in res])
    s = np.array([x.sigma for x in res])
    fig, ax = plt.subplots(2, 1, figsize=(8, 5), sharex=True)
    for i, lab in enumerate("xyz"):
        ax[0].plot(t, w[:, i], label=f"F{lab}")
        ax[1].plot(t, w[:, 3 + i], label=f"M{lab}")
    ax[0].plot(t, 3 * s[:, 0], "k:", label="3 sigma (Fx)")
    ax[1].plot(t, 3 * s[:, 3], "k:", label="3 sigma (Mx)")
    ax[0].set_ylabel("residual force [N]")
    ax[1].set_ylabel("residual moment [N·m]")
    ax[1].set_xlabel("t [s] (20 N on link_3 from 3 s to 4 s; PUMA, 20 deg/s)")
    ax[0].legend(ncol=4, fontsize=8)
    ax[1].legend(ncol=4, fontsize=8)
    fig.tight_layout()
    fig.savefig(run_dir / "residual.png", dpi=100)
    plt.close(fig)
    return ["latency.png", "residual.png"]


def run(out: Path, contacts: int = 200, seed: int = 1, per_cell: int = 10, per_experiment: int = 20) -> Path:
    """Run the experiment; its run folder."""
    from experiments.paths import config_root

    started = time.monotonic()
    stamp = datetime.now(timezone.utc).strftime("%Y%m%d-%H%M%S")
    run_dir = out / f"{NAME}-{stamp}"
    run_dir.mkdir(parents=True, exist_ok=False)
    motions = ct.experiment_motions()
    controllers, tables, details = {}, {}, {}
    for robot in ("puma550", "titan2"):
        r = ct.rig(robot)
        mine = [m for m in motions if m.robot == robot]
        free = free_motion(robot, mine + [ct.fast_motion(robot, 60.0)], seed + 100)
        during = {m.name: summarize(trials(robot, m, per_experiment, seed + 10 + i)) for i, m in enumerate(mine)}
        iso = summarize(trials(robot, _motion(robot, ISOLATION_SPEED[robot]), contacts, seed + 20))
        tables[robot] = latency_table(robot, per_cell, seed + 30)
        ten = [row for row in tables[robot] if row[1] == 10.0]
        metrics = {
            "false_alarms": {"value": sum(v["false_alarms"] for v in free.values()), "unit": "count"},
            "free_motion_worst_statistic": {"value": max(v["worst_ratio"] for v in free.values()),
                                            "unit": "x threshold"},
            "detected_10N_rest": {"value": ten[0][4], "unit": "fraction"},
            "latency_10N_rest": {"value": ten[0][3], "unit": "periods (worst)"},
            "isolation_correct_link": {"value": iso["correct_link"], "unit": "fraction"},
            "isolation_ambiguous": {"value": iso["ambiguous"], "unit": "fraction"},
            "point_error_median": {"value": iso["point_error_median_mm"], "unit": "mm"},
            "force_within_5pct_0.5N": {"value": iso["force_within_tolerance"], "unit": "fraction"},
        }
        controllers[robot] = {"metrics": metrics, "samples": int(sum(v["samples"] for v in free.values())),
                              "bag": "", "params_files": []}
        details[robot] = {"band": {"sensor": r.band.sensor.tolist(), "model": r.band.model.tolist(),
                                   "relative": r.band.relative, "filter_cutoff_hz": r.filter.cutoff},
                          "free_motion": free, "contacts_during_experiments": during,
                          f"isolation_{contacts}_contacts_at_{ISOLATION_SPEED[robot]:g}deg_s": iso}
    plots = _plots(run_dir, tables)
    doc = {"schema": results.SCHEMA, "experiment": NAME, "description": DESCRIPTION, "robot": "puma550+titan2",
           "seed": seed, "code_version": results.code_version(config_root()),
           "started": datetime.now(timezone.utc).isoformat(timespec="seconds"),
           "wall_time_s": round(time.monotonic() - started, 2),
           "parameters": {"noise_sigma": ct.NOISE.tolist(), "contacts": contacts, "per_cell": per_cell,
                          "per_experiment": per_experiment, "forces_N": list(FORCES), "speeds_deg_s": list(SPEEDS),
                          "identified": "basesense identify inertial on the simulator (experiments.contact_ident)",
                          "details": details},
           "controllers": controllers,
           "thesis": {"source": "none (beyond the thesis); issue 14 acceptance"},
           "comparisons": {}, "plots": plots,
           "tables": [{"title": f"{robot}: detection latency [control periods] against force and joint speed "
                                f"({per_cell} random contacts per cell; worst = None if one was missed in 30)",
                       "header": ["speed [deg/s]", "force [N]", "median", "worst", "detected"],
                       "rows": rows} for robot, rows in tables.items()]}
    results.write(doc, run_dir / "results.json")
    return run_dir


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=None, help="runs folder (default: runs/ of the checkout)")
    ap.add_argument("--contacts", type=int, default=200)
    ap.add_argument("--per-cell", type=int, default=10)
    ap.add_argument("--seed", type=int, default=1)
    args = ap.parse_args(argv)
    from experiments.paths import config_root

    run_dir = run(Path(args.out) if args.out else config_root() / "runs", args.contacts, args.seed, args.per_cell)
    print(f"[experiment] results: {run_dir / 'results.json'}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
