"""Calibration of the Titan II stand-in on the thesis' PI baselines only (issue 16), and the sensitivity of
the thesis' P + base-sensor result to the valve time constant and the friction level.

The unknowns of config/titan2.yaml (joint friction of eq 2.12's form, servo-valve dead band and time
constant) are not published. This module fits them to what the thesis measured with its PI baseline and
nothing else:

- Table 2.3 (1.5 deg triangle at 0.1 Hz on joint 3): PI RMS 0.3671 deg, max 0.7860 deg;
- Table 2.4 (0.5 deg triangle, the same gains): PI RMS 0.1863 deg, max 0.4480 deg;
- chapter 2.5.2: PI needs about 6 s to reach zero-error tracking on the 1.5 deg triangle (measured here as
  the first time after the start-up the true error is back within one encoder count, 0.087 deg, having
  exceeded two counts; :func:`time_to_track`).

The base-sensor rows of the tables are never used: they are what the calibrated stand-in predicts.

Model fitted (joints 2 and 3 alike, as in config/titan2.yaml): the stand-in's eq 2.12 friction and valve
dead band scaled by one friction scale ``f`` (Coulomb 60 f, Stribeck 25 f and 10 f N·m, dead bands 25 f and
15 f N·m; viscous 150 N·m·s/rad and the Stribeck velocities kept), the valve time constant ``tau`` of every
joint, the encoder at the thesis' 0.087 deg and the valve preloaded (the arm starts held by its running
controller, arm_sim.hydraulics: without it the calibrated arm sags ~1 deg under gravity in the first 0.1 s,
an artefact of the simulation's start bigger than the thesis' whole PI error of Table 2.4).

Each point (f, tau) runs the tuning of :mod:`experiments.tuning` unchanged: the shared outer loop designed for
tau (Kp, Kd), PI's Ki at 75 % of its structural-oscillation limit by the sweep of the same budget, then PI
on both triangles (20 s). The same point also tunes the thesis' P + base-sensor loop (K_int swept the same
way) and runs it, which gives the sensitivity table; those numbers never enter the residuals.

Fit: a documented grid (:data:`GRID`, the points :data:`POINTS`), least squares over the relative residuals (sim - thesis) / thesis of
the four table values and, at weight :data:`TIME_WEIGHT`, the 6 s; the calibration is the grid point with
the smallest sum. A point costs two sweeps of 13 twenty-second trials (about 3-8 min of CPU on this
machine), so the grid is small and every point is cached (``--cache``, JSON, one entry per point).

Run: ``python -m experiments.titan_calibration`` (``--help``): evaluates the grid (``--jobs`` processes),
prints every point's residuals and the sensitivity table, and writes config/titan2_calibrated.yaml
(``--write``) with the chosen point and its residuals in the header.

The valve fit (``--valve``): the same fit with a third parameter, the servovalve's pressure-flow damping
``B_v`` of joints 2 and 3 (arm_sim ``valve.flow_pressure_damping``, arm_sim.hydraulics:
T dtau/dt = u_db - B_v qdot - tau, the linearised valve's flow-pressure coefficient), which the first fit left
at 0 (a lagged torque source). Its grid (:data:`VALVE_GRID`, the points :data:`VALVE_POINTS`) is friction
scale x B_v at tau 30 ms; the points of the first fit (B_v = 0) are read from its record
(config/titan2_calibrated.fit.yaml) rather than re-run. It writes config/titan2_calibrated_valve.yaml and
its record (``--valve --write``); config/titan2_calibrated.yaml stays as it is.
"""
from __future__ import annotations

import argparse
import json
import math
import sys
from dataclasses import replace
from pathlib import Path

import numpy as np

#: the thesis' PI baseline (Tables 2.3, 2.4; deg) and the time PI needs to track (ch. 2.5.2, s)
THESIS_PI = {"rms_1.5": 0.3671, "max_1.5": 0.7860, "rms_0.5": 0.1863, "max_0.5": 0.4480, "t_track": 6.0}
#: the thesis' P + base sensor (never fitted; the prediction is compared with it)
THESIS_TORQUE = {"rms_1.5": 0.0861, "max_1.5": 0.3460, "rms_0.5": 0.0845, "max_0.5": 0.2520}
TIME_WEIGHT = 0.5  # the 6 s is read off a figure ("~6 s"): half the weight of a table value
#: the grid axes: friction scale (x the stand-in's joint 2-3 friction levels and dead bands), valve time constant (s)
GRID = {"friction_scale": (0.15, 0.22, 0.3), "time_constant": (0.015, 0.03, 0.06)}
#: the points evaluated: a cross through the grid's centre (each axis at the other's middle value); a point costs
#: two sweeps, and the 3 x 3 grid did not fit this machine's CPU (the table marks the others "-")
POINTS = [(f, 0.03) for f in GRID["friction_scale"]] + [(0.22, t) for t in GRID["time_constant"] if t != 0.03]
#: the valve fit (--valve): friction scale x pressure-flow damping B_v (N·m·s/rad, joints 2-3) at tau 30 ms;
#: the B_v = 0 points are the first fit's. B_v from ~4x the outer loop's critical damping (~340 N·m·s/rad) to
#: ~12x. Evaluated (a point costs ~20 min of wall time on this shared machine): f = 0.5 at both B_v first;
#: both made PI better than the thesis on every value (B_v lets PI's Ki rise 6-11x), so the next two
#: points went up in friction at the B_v of the lower cost (the table marks the others "-").
VALVE_GRID = {"friction_scale": (0.22, 0.5, 0.8, 1.0), "valve_damping": (0.0, 1500.0, 4000.0)}
VALVE_POINTS = [(0.5, 0.03, 1500.0), (0.5, 0.03, 4000.0), (0.8, 0.03, 1500.0), (1.0, 0.03, 1500.0)]
VALVE_SIM = "config/titan2_calibrated_valve.yaml"
VALVE_RECORD = "config/titan2_calibrated_valve.fit.yaml"
BASE_SIM = "config/titan2.yaml"
OUT_SIM = "config/titan2_calibrated.yaml"
FIT_RECORD = "config/titan2_calibrated.fit.yaml"  # every point's measures, residuals and the choice
COUNT = 0.087  # deg, the thesis' resolver quantum
ENCODER = math.radians(COUNT)


def overrides(friction_scale: float, time_constant: float, valve_damping: float = 0.0) -> dict:
    """arm_sim parameter overrides of config/titan2.yaml for one point of the fit (module docstring);
    ``valve_damping`` B_v (N·m·s/rad, joints 2-3) only when non-zero (the first fit's points unchanged)."""
    f = friction_scale
    joint_23 = [60.0 * f, 150.0, 25.0 * f, 0.005, 10.0 * f, 0.05]
    ov = {"friction.joint_2.values": joint_23, "friction.joint_3.values": list(joint_23),
          "valve.dead_band": [10.0, 25.0 * f, 15.0 * f, 5.6, 4.4, 1.9],
          "valve.time_constant": [time_constant] * 6, "valve.preload": True,
          "encoder_resolution": [round(ENCODER, 10)] * 6}
    if valve_damping:
        ov["valve.flow_pressure_damping"] = [0.0, valve_damping, valve_damping, 0.0, 0.0, 0.0]
    return ov


def time_to_track(t: np.ndarray, error_deg: np.ndarray, count: float = COUNT) -> float:
    """The first time (s) the |error| is back within one count after having exceeded two (the start-up lag
    made up: "zero-error tracking", ch. 2.5.2); inf if it never is."""
    e = np.abs(np.asarray(error_deg))
    big = np.flatnonzero(e > 2 * count)
    if big.size == 0:
        return 0.0
    back = np.flatnonzero(e[big[0]:] <= count)
    return float(t[big[0] + back[0]] - t[0]) if back.size else math.inf


def residuals(sim: dict) -> dict:
    """Relative residuals (sim - thesis) / thesis of the PI values (the fit's)."""
    return {k: (sim[k] - v) / v for k, v in THESIS_PI.items()}


def cost(res: dict) -> float:
    """Sum of squares of the residuals, the 6 s weighted by TIME_WEIGHT (an inf time counts as residual 1)."""
    total = 0.0
    for k, r in res.items():
        r = 1.0 if not math.isfinite(r) else r
        total += (TIME_WEIGHT * r) ** 2 if k == "t_track" else r ** 2
    return total


def evaluate_point(friction_scale: float, time_constant: float, budget: int = 12, torque: bool = True,
                   progress=None, valve_damping: float = 0.0) -> dict:
    """One point of the fit: the tuning's PI sweep (and P + base sensor's K_int sweep) on the 1.5 deg triangle,
    then both triangles with those gains; returns the measures (deg, s) and the tuned gains."""
    from experiments.paths import config_root
    from experiments.tuning.comparisons import DEG, EXPERIMENTS, Candidate
    from experiments.tuning.evaluate import run_candidate
    from experiments.tuning.sweep import make_setup, sweep

    ov = overrides(friction_scale, time_constant, valve_damping)
    exp = EXPERIMENTS["table2_3"]
    base = str(config_root() / BASE_SIM)
    setup = make_setup(exp, sim_params=base, sim_overrides=ov)
    j = setup.joint
    out = {"friction_scale": friction_scale, "time_constant": time_constant, "valve_damping": valve_damping,
           "kp": setup.outer[j].kp, "kd": setup.outer[j].kd}
    cands = [("pi", Candidate("pi", gain="ki"))]
    if torque:
        cands.append(("torque", Candidate("torque", "p", gain="k_int")))
    for name, cand in cands:
        sw = sweep(setup, cand, budget, progress=progress)
        out[f"{name}_{cand.gain}"] = sw.tuned
        out[f"{name}_verified"] = sw.verified
        if sw.tuned is None:
            continue
        gains = setup.per_joint(cand, sw.tuned)
        for amp in (1.5, 0.5):
            e2 = replace(exp, motion=replace(exp.motion, amplitude=(amp * DEG,)))
            s2 = make_setup(e2, sim_params=base, sim_overrides=ov)
            s2.outer = setup.outer
            r = run_candidate(s2, cand, gains, exp.eval_duration, keep=True)
            out[f"{name}_rms_{amp:g}"], out[f"{name}_max_{amp:g}"] = r.rms_deg, r.max_deg
            if amp == 1.5:
                rec = r.record
                out[f"{name}_t_track"] = time_to_track(rec.t, np.degrees(rec.error[:, j]))
        if progress:
            progress(f"point f={friction_scale:g} tau={time_constant:g}: {name} " +
                     ", ".join(f"{k} {v:.4g}" for k, v in out.items() if k.startswith(name) and
                               isinstance(v, float)))
    return out


def pi_measures(point: dict) -> dict:
    """The PI measures of a point under THESIS_PI's keys."""
    return {k: point.get(f"pi_{k}", math.nan) for k in THESIS_PI}


def improvement(pi: float, other: float) -> float:
    """% RMS improvement of ``other`` over ``pi``."""
    return 100.0 * (1.0 - other / pi)


def _key(f: float, tau: float, b: float = 0.0) -> str:
    return f"{f:g}/{tau:g}" + (f"/{b:g}" if b else "")


def _worker(args):
    f, tau, b, budget = args
    return _key(f, tau, b), evaluate_point(f, tau, budget, valve_damping=b)


def record_points(record: Path) -> dict:
    """The points of a committed fit record (FIT_RECORD), without their residuals (recomputed), B_v = 0 where
    the record predates it; {} if there is none."""
    import yaml

    if not record.exists():
        return {}
    doc = yaml.safe_load(record.read_text())
    out = {}
    for key, p in doc["points"].items():
        p = {k: (float(v) if isinstance(v, str) and v in ("inf", "nan") else v) for k, v in p.items()
             if k not in ("residuals", "cost")}
        p.setdefault("valve_damping", 0.0)
        out[key] = p
    return out


def run_grid(cache: Path, jobs: int = 2, budget: int = 12, progress=print, points=None, known=None) -> dict:
    """Every point of ``points`` (default POINTS; (f, tau) or (f, tau, B_v)), cached in ``cache`` (a point
    computed once is read back); ``known``: points already measured (a fit record's), used as they are.
    Returns the points measured, in order (one not measured, e.g. the run stopped, is left out)."""
    import concurrent.futures

    points = [tuple(p) + (0.0,) * (3 - len(p)) for p in (POINTS if points is None else points)]
    done = dict(known or {})
    done.update(json.loads(cache.read_text()) if cache.exists() else {})
    todo = [(f, tau, b, budget) for f, tau, b in points if _key(f, tau, b) not in done]
    if todo:
        progress(f"[calibration] {len(todo)} grid points to evaluate ({len(done)} cached in {cache})")
        with concurrent.futures.ProcessPoolExecutor(max_workers=jobs) as pool:
            for key, point in pool.map(_worker, todo):
                done[key] = point
                cache.parent.mkdir(parents=True, exist_ok=True)
                cache.write_text(json.dumps(done, indent=1))
                progress(f"[calibration] {key} done")
    return {k: done[k] for k in (_key(*p) for p in points) if k in done}


def best(points: dict) -> tuple[str, dict]:
    """The grid point of least cost."""
    return min(points.items(), key=lambda kv: cost(residuals(pi_measures(kv[1]))))


def residual_table(points: dict) -> str:
    """Every point's PI measures, relative residuals and cost."""
    keys = list(THESIS_PI)
    lines = [f"{'f':>6}{'tau':>7}{'B_v':>7}{'Ki':>8}" + "".join(f"{k:>16}" for k in keys) + f"{'cost':>9}",
             f"{'thesis':>28}" + "".join(f"{v:>16.4g}" for v in THESIS_PI.values())]
    for p in points.values():
        m = pi_measures(p)
        r = residuals(m)
        lines.append(f"{p['friction_scale']:>6g}{p['time_constant']:>7g}{p.get('valve_damping', 0.0):>7g}"
                     f"{p['pi_ki'] or math.nan:>8.0f}"
                     + "".join(f"{m[k]:>9.4g} {100 * r[k]:>+5.0f}%" for k in keys) + f"{cost(r):>9.3f}")
    return "\n".join(lines)


def sensitivity_table(points: dict) -> str:
    """P + base-sensor RMS improvement over PI (%, Table 2.3 and 2.4) against friction scale and time constant."""
    taus = GRID["time_constant"]
    lines = ["P + base sensor RMS improvement over PI, % (Table 2.3 / Table 2.4; thesis 77 / 54); "
             "K_int of P + base sensor in brackets",
             f"{'friction scale':>15}" + "".join(f"{'tau ' + format(t * 1e3, 'g') + ' ms':>26}" for t in taus)]
    for f in GRID["friction_scale"]:
        cells = []
        for t in taus:
            p = points.get(_key(f, t))
            if p is None:
                cells.append("-")
                continue
            try:
                a = improvement(p["pi_rms_1.5"], p["torque_rms_1.5"])
                b = improvement(p["pi_rms_0.5"], p["torque_rms_0.5"])
                cells.append(f"{a:+.0f} / {b:+.0f} [{p['torque_k_int']:.3g}]")
            except (KeyError, TypeError):
                cells.append("n/a")
        lines.append(f"{f:>15g}" + "".join(f"{c:>26}" for c in cells))
    return "\n".join(lines)


def _cell(p: dict | None) -> str:
    """One sensitivity cell: P + base sensor's RMS improvement over PI on both triangles, its K_int."""
    if p is None:
        return "-"
    try:
        a = improvement(p["pi_rms_1.5"], p["torque_rms_1.5"])
        b = improvement(p["pi_rms_0.5"], p["torque_rms_0.5"])
        return f"{a:+.0f} / {b:+.0f} [{p['torque_k_int']:.3g}]"
    except (KeyError, TypeError):
        return "n/a"


def valve_sensitivity_table(points: dict, time_constant: float = 0.03) -> str:
    """The valve fit's sensitivity: P + base-sensor RMS improvement over PI (%, Tables 2.3 / 2.4) against the
    friction scale and the pressure-flow damping B_v, at one valve time constant."""
    bs = VALVE_GRID["valve_damping"]
    lines = [f"P + base sensor RMS improvement over PI, % (Table 2.3 / Table 2.4; thesis 77 / 54), valve tau "
             f"{time_constant * 1e3:g} ms; K_int of P + base sensor in brackets",
             f"{'friction scale':>15}" + "".join(f"{'B_v ' + format(b, 'g'):>26}" for b in bs)]
    for f in VALVE_GRID["friction_scale"]:
        lines.append(f"{f:>15g}" + "".join(f"{_cell(points.get(_key(f, time_constant, b))):>26}" for b in bs))
    return "\n".join(lines)


def write_config(point: dict, points: dict, out: Path, base: Path, command: str) -> Path:
    """config/titan2_calibrated.yaml: config/titan2.yaml with the chosen point's values, the fit in its header."""
    import yaml

    from arm_sim.config import offline_config  # checks the file reads back

    doc = yaml.safe_load(base.read_text())
    params = doc["arm_sim"]["ros__parameters"]
    b = point.get("valve_damping", 0.0)
    ov = overrides(point["friction_scale"], point["time_constant"], b)
    params["encoder_resolution"] = ov["encoder_resolution"]
    params["valve"] = {"dead_band": ov["valve.dead_band"], "time_constant": ov["valve.time_constant"],
                       "preload": True}
    if b:
        params["valve"]["flow_pressure_damping"] = ov["valve.flow_pressure_damping"]
    params["friction"]["joint_2"]["values"] = [float(f"{v:.6g}") for v in ov["friction.joint_2.values"]]
    params["friction"]["joint_3"]["values"] = [float(f"{v:.6g}") for v in ov["friction.joint_3.values"]]
    m = pi_measures(point)
    r = residuals(m)
    head = [
        "# arm_sim for the Schilling Titan II, CALIBRATED on the thesis' PI baselines only (issue 16; the",
        "# stand-in of config/titan2.yaml with its unpublished friction and valve values fitted):",
        f"# Reproduce: {command}",
        "# Fitted (experiments.titan_calibration, a documented grid, least squares on relative residuals):",
        f"#   friction scale {point['friction_scale']:g} x config/titan2.yaml's joint 2-3 friction levels and valve",
        f"#   dead bands (F(0) joint 3 = {95 * point['friction_scale']:.4g} N·m, dead band "
        f"{15 * point['friction_scale']:.4g} N·m), valve time constant {point['time_constant'] * 1e3:g} ms,",
        "#   valve preloaded (the arm starts held by its controller), encoders 0.087 deg (thesis ch. 2.5.1).",
    ] + ([f"#   valve pressure-flow damping B_v {b:g} N·m·s/rad on joints 2-3 (valve.flow_pressure_damping, "
          "arm_sim.hydraulics:", "#   T dtau/dt = u_db - B_v qdot - tau)."] if b else []) + [
        f"# PI tuned inside the fit by experiments.tuning (Kp {point['kp']:.5g}, Ki {point['pi_ki']:.5g}):",
    ]
    for k, v in THESIS_PI.items():
        head.append(f"#   {k:<8} thesis {v:<7g} calibrated {m[k]:.4g} ({100 * r[k]:+.1f} %)")
    head.append("# The base-sensor rows of Tables 2.3-2.5 are not used in the fit (they are the prediction).")
    text = "\n".join(head) + "\n" + yaml.safe_dump(doc, sort_keys=False, default_flow_style=None,
                                                   allow_unicode=True)
    out.write_text(text)
    offline_config(str(out))
    return out


def write_record(key: str, points: dict, out: Path, command: str, valve: bool = False) -> Path:
    """The fit record (FIT_RECORD): the thesis' PI targets, every point with its measures and residuals, the
    chosen point and the sensitivity table as text."""
    import yaml

    def plain(x):
        if isinstance(x, float):
            return float(f"{x:.6g}") if math.isfinite(x) else str(x)
        return x

    doc = {"command": command, "thesis_pi": THESIS_PI, "thesis_torque": THESIS_TORQUE,
           "time_weight": TIME_WEIGHT, "grid": {k: list(v) for k, v in GRID.items()}, "chosen": key,
           "points": {k: {**{n: plain(v) for n, v in p.items()},
                          "residuals": {n: plain(v) for n, v in residuals(pi_measures(p)).items()},
                          "cost": plain(cost(residuals(pi_measures(p))))} for k, p in points.items()},
           "sensitivity_table": sensitivity_table(points)}
    if valve:
        doc["grid"] = {k: list(v) for k, v in VALVE_GRID.items()}
        doc["valve_sensitivity_table"] = valve_sensitivity_table(points)
    config = VALVE_SIM if valve else OUT_SIM
    out.write_text(f"# Fit record of {config} (experiments.titan_calibration; not a params "
                   "file).\n" + yaml.safe_dump(doc, sort_keys=False, allow_unicode=True, width=120))
    return out


def main(argv=None) -> int:
    """``python -m experiments.titan_calibration``: the grid, its residuals, the sensitivity table, the config."""
    from experiments.paths import config_root

    p = argparse.ArgumentParser(prog="python -m experiments.titan_calibration", description=__doc__.split("\n")[0])
    p.add_argument("--cache", default=str(config_root() / "runs" / "titan_calibration.json"),
                   help="JSON cache of the grid points (default runs/titan_calibration.json)")
    p.add_argument("--jobs", type=int, default=2, help="processes for the grid (default 2)")
    p.add_argument("--budget", type=int, default=12, help="sweep trials per gain (the tuning's default 12)")
    p.add_argument("--write", action="store_true", help=f"write {OUT_SIM} (--valve: {VALVE_SIM}) from the best point")
    p.add_argument("--valve", action="store_true", help="the valve fit: friction scale x pressure-flow damping B_v "
                   f"(VALVE_POINTS; the B_v = 0 points read from {FIT_RECORD})")
    a = p.parse_args(argv)
    if a.valve:
        known = record_points(config_root() / FIT_RECORD)
        pts = [(f, t, 0.0) for f, t in POINTS if t == 0.03] + VALVE_POINTS
        points = run_grid(Path(a.cache), a.jobs, a.budget, points=pts, known=known)
    else:
        points = run_grid(Path(a.cache), a.jobs, a.budget)
    print("PI against the thesis (relative residuals):")
    print(residual_table(points))
    key, point = best(points)
    print(f"\nbest point: friction scale / tau = {key}, cost {cost(residuals(pi_measures(point))):.4f}")
    print("\n" + (valve_sensitivity_table(points) if a.valve else sensitivity_table(points)))
    if a.write:
        command = "python -m experiments.titan_calibration " + " ".join(argv if argv is not None else sys.argv[1:])
        sim, rec = (VALVE_SIM, VALVE_RECORD) if a.valve else (OUT_SIM, FIT_RECORD)
        out = write_config(point, points, config_root() / sim, config_root() / BASE_SIM, command)
        record = write_record(key, points, config_root() / rec, command, valve=a.valve)
        print(f"\nwrote {out} and {record}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
