"""Command line for the offline force experiments (no DDS):

    python -m experiments.force_report tune [--out config/controllers/puma550_force.yaml]
    python -m experiments.force_report step|resolution|noise|all [--gains FILE] [--out DIR]
                                              [--jobs N] [--seed S] [--laws a,b]

``tune`` runs the sweeps of :mod:`experiments.force_tuning` and writes the gains file. The
experiments read the gains file (default the committed one) and write ``results.json`` (metrics,
the measures' definitions, the command line) and plots to DIR (default
``runs/force-offline-<stamp>/``). Each law runs in its own process (``--jobs``, default 2).
"""
from __future__ import annotations

import argparse
import json
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from dataclasses import replace
from pathlib import Path

import numpy as np

from experiments import force_bench as fx
from experiments import force_measures
from experiments import force_tuning
from experiments.paths import config_root
from force_control.contact import DEFAULT_SIGMA

from basesense_io.outputs import save_figure, write_text

GAINS_FILE = config_root() / "config" / "controllers" / "puma550_force.yaml"
STEP_LAWS = ("integral", "damping", "pole", "explicit")
MISCALIBRATION = 0.9  # Mz gain of the miscalibrated sensor (step_miscalibrated)
RESOLUTION_LAWS = ("implicit_pd", "implicit_torque", "explicit")


def _plain(x):
    return force_tuning._plain(x)


def _step_job(args):
    name, gains, setup = args
    out = fx.force_step(name, gains, setup)
    r = out.pop("run")
    out["series"] = {"t": r.t.tolist(), "f_true": r.f_true.tolist(), "f_meas": r.f_meas.tolist(),
                     "f_des": r.f_des.tolist(), "command": r.command.tolist()}
    return out


def _resolution_job(args):
    name, gains, setup, noise, seed = args
    if noise:
        return fx.force_noise(name, gains, sigma=noise, seed=seed, setup=setup, keep_runs=False)
    return fx.force_resolution(name, gains, setup)


def run_step(gains, setup, jobs, laws=STEP_LAWS):
    """The step experiment (:func:`experiments.force_bench.force_step`) of each law in ``laws``, in ``jobs``
    processes; law -> result (the run's time series as lists)."""
    with ProcessPoolExecutor(jobs) as pool:
        res = list(pool.map(_step_job, [(n, gains[n], setup) for n in laws]))
    return {r["law"]: r for r in res}


def run_resolution(gains, setup, jobs, noise=None, seed=1, laws=RESOLUTION_LAWS):
    """The resolution experiment of each law in ``laws`` in ``jobs`` processes, with base-sensor noise ``noise``
    (sigma per axis, N and N·m; None = none) and ``seed``; law -> result."""
    with ProcessPoolExecutor(jobs) as pool:
        res = list(pool.map(_resolution_job, [(n, gains[n], setup, noise, seed) for n in laws]))
    return {r["law"]: r for r in res}


def plot_steps(results, path):
    """One panel per law of :func:`run_step`'s results: the true contact force against F_des (N), titled with the
    gains, overshoot and steady-state error; written to ``path`` (PNG)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(len(results), 1, figsize=(9, 2.4 * len(results)), sharex=True)
    for ax, (name, r) in zip(axes, results.items()):
        s = r.get("series")
        if s:
            ax.plot(s["t"], s["f_true"], lw=0.8, label="contact force (true)")
            ax.plot(s["t"], s["f_des"], "k--", lw=0.6, label="F_des")
        m = r.get("metrics", {})
        ax.set_title(f"{name}: {r['gains']}  overshoot {m.get('overshoot_pct', float('nan')):.1f} %, "
                     f"ss error {m.get('steady_state_error_pct', float('nan')):.2f} %", fontsize=8)
        ax.set_ylabel("N")
    axes[-1].set_xlabel("s")
    axes[0].legend(fontsize=7)
    fig.tight_layout()
    save_figure(fig, path, dpi=90)
    plt.close(fig)


def _step_line(tag, name, r):
    m = r.get("metrics")
    if not m:
        return f"{tag} {name}: aborted ({r.get('aborted')})"
    fmt = lambda x: f"{x:.3f}" if isinstance(x, float) else str(x)  # noqa: E731
    return (f"{tag} {name:9s} overshoot {m['overshoot_pct']:6.1f} %  rise {fmt(m['rise_time'])} s  settling "
            f"{fmt(m['settling_time'])} s  ss error {m['steady_state_error_pct']:+.3f} %  oscillates "
            f"{m['oscillates']} (alternations {m['alternations']}, p-p {m['peak_to_peak']:.3f} N)")


def plot_ladders(gains, setup, path, cases=(("implicit_pd", 10.0, False), ("implicit_torque", 1.0, False),
                                             ("implicit_torque", 0.5, False), ("implicit_torque", 1.0, True))):
    """Figs 3.15/3.17/3.22 analogues: ladder runs, true force and (noisy case) the raw and
    Butterworth-filtered base-sensor estimate."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from experiments.force_measures import butterworth

    fig, axes = plt.subplots(len(cases), 1, figsize=(9, 2.4 * len(cases)), sharex=True)
    for ax, (name, size, noisy) in zip(axes, cases):
        su = replace(setup, noise_sigma=DEFAULT_SIGMA) if noisy else setup
        bench = fx.Bench(su)
        try:
            r, sched = fx.ladder_run(bench, name, gains[name], size)
        finally:
            bench.close()
        if noisy:
            ax.plot(r.t, r.f_meas, lw=0.4, color="0.6", label="base-sensor estimate (raw)")
            ax.plot(r.t, butterworth(r.f_meas, setup.control_period), lw=0.9, label="estimate, 2 Hz Butterworth")
        ax.plot(r.t, r.f_true, lw=0.8, label="contact force (true)")
        ax.plot(r.t, r.f_des, "k--", lw=0.6, label="F_des")
        tag = (", sensor noise" if noisy else "") + (f" ({r.aborted})" if r.aborted else "")
        ax.set_title(f"{name}, ladder {size} N{tag}", fontsize=8)
        ax.set_ylabel("N")
        ax.set_ylim(0, 5 + 2.5 * size + 2)
        ax.legend(fontsize=6, loc="upper left")
    axes[-1].set_xlabel("s")
    fig.tight_layout()
    save_figure(fig, path, dpi=90)
    plt.close(fig)


def summary_lines(results: dict) -> list[str]:
    """One printable line per law and experiment of ``results`` (step metrics, resolutions and the estimate's noise)."""
    lines = []
    for name, r in results.get("step", {}).items():
        lines.append(_step_line("step", name, r))
    for seed, rs in results.get("step_noise", {}).items():
        for name, r in rs.items():
            lines.append(_step_line(f"step noise seed {seed}", name, r))
    for name, r in results.get("step_miscalibrated", {}).items():
        lines.append(_step_line("step Mz x0.9", name, r))
    for key in ("resolution", "noise", "noise_seed2"):
        for name, r in results.get(key, {}).items():
            parts = [f"{sig} {r[sig]['resolution']}" for sig in ("true", "measured") if sig in r]
            noise = r.get("measurement_noise", {})
            extra = f"  (estimate - true: raw std {noise['raw_std']:.3f} N, filtered {noise['filtered_std']:.3f} N)" \
                if noise else ""
            lines.append(f"{key} {name:15s} resolution (N): " + ", ".join(parts) + extra)
    return lines


def main(argv=None) -> int:
    """The command line of the module docstring; returns the exit status."""
    p = argparse.ArgumentParser(prog="python -m experiments.force_report", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("what", choices=("tune", "step", "resolution", "noise", "all"))
    p.add_argument("--gains", default=str(GAINS_FILE))
    p.add_argument("--out", default=None)
    p.add_argument("--jobs", type=int, default=2)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--laws", default=None, help="comma-separated subset of the laws")
    a = p.parse_args(argv)
    setup = fx.ForceSetup()
    if a.what == "tune":
        out = Path(a.out or GAINS_FILE)
        out.parent.mkdir(parents=True, exist_ok=True)
        res = force_tuning.tune(setup, log=lambda m: print(m, flush=True))
        force_tuning.write(res, out, setup)
        print(json.dumps(_plain(res["gains"]), indent=1))
        return 0
    gains = force_tuning.load(a.gains)
    out = Path(a.out or config_root() / "runs" / f"force-offline-{time.strftime('%Y%m%d-%H%M%S')}")
    out.mkdir(parents=True, exist_ok=True)
    pick = (lambda laws: tuple(x for x in laws if x in a.laws.split(","))) if a.laws else (lambda laws: laws)
    results = {"command": " ".join(["python -m experiments.force_report"] + (argv or sys.argv[1:])),
               "gains_file": a.gains, "gains": gains, "seed": a.seed,
               "measures": {"step": force_measures.step_metrics.__module__ + " (module docstring)",
                            "band": force_measures.BAND, "track_tol": force_measures.TRACK_TOL,
                            "distinguish": force_measures.DISTINGUISH, "cutoff_hz": force_measures.CUTOFF,
                            "ladder": list(fx.LADDER), "ladder_base": fx.LADDER_BASE},
               "noise_sigma": list(DEFAULT_SIGMA)}
    t0 = time.time()
    if a.what in ("step", "all"):
        results["step"] = run_step(gains, setup, a.jobs, pick(STEP_LAWS))
        plot_steps(results["step"], out / "force_step.png")
        # not luck: the same with the base-sensor noise of experiment 3, two seeds
        results["step_noise"] = {}
        for seed in (a.seed, a.seed + 1):
            noisy = replace(setup, noise_sigma=DEFAULT_SIGMA, seed=seed)
            results["step_noise"][seed] = run_step(gains, noisy, a.jobs, pick(STEP_LAWS))
        # what the explicit law is for: the base sensor's Mz channel 10 % low (coupling 0.9)
        coupling = np.eye(6)
        coupling[5, 5] = MISCALIBRATION
        miscal = replace(setup, extra=(("sensor.coupling", coupling.ravel().tolist()),))
        results["step_miscalibrated"] = run_step(gains, miscal, a.jobs, pick(("pole", "explicit")))
    if a.what in ("resolution", "all"):
        results["resolution"] = run_resolution(gains, setup, a.jobs, laws=pick(RESOLUTION_LAWS))
        plot_ladders(gains, setup, out / "force_resolution.png")
    if a.what in ("noise", "all"):
        results["noise"] = run_resolution(gains, setup, a.jobs, noise=DEFAULT_SIGMA, seed=a.seed,
                                          laws=pick(RESOLUTION_LAWS))
        results["noise_seed2"] = run_resolution(gains, setup, a.jobs, noise=DEFAULT_SIGMA, seed=a.seed + 1,
                                                laws=pick(("implicit_torque",)))
    results["wall_time_s"] = time.time() - t0
    write_text(out / "results.json", json.dumps(_plain(results), indent=1))
    for line in summary_lines(results):
        print(line)
    print(f"wrote {out / 'results.json'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
