"""``python -m experiments.tuning``: tune a comparison, merge tuned parts, or evaluate a gains file."""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import experiments.tuning as tuning_doc
from experiments.paths import config_root
from experiments.tuning.comparisons import DEFAULT_EXPERIMENT, EXPERIMENTS
from experiments.tuning.evaluate import evaluate, format_results
from experiments.tuning.gains_file import load_gains, write
from experiments.tuning.sweep import merge, tune


def _value(text: str):
    import yaml

    return yaml.safe_load(text)


def main(argv=None) -> int:
    """The ``python -m experiments.tuning`` command line (``--help``); returns the exit status: 1 when a tuned
    gain failed its verification trial (tuning, ``--merge``), else 0."""
    p = argparse.ArgumentParser(prog="python -m experiments.tuning", description=tuning_doc.__doc__.split("\n")[0])
    p.add_argument("--robot", help="robot (default: the experiment's)")
    p.add_argument("--experiment", help=f"one of {list(EXPERIMENTS)} (default: the robot's "
                                        f"{DEFAULT_EXPERIMENT})")
    p.add_argument("--joint", help="joint under test of a one-joint experiment (default: the experiment's)")
    p.add_argument("--period", type=float, help="control period, s (default: the sim config's)")
    p.add_argument("--design-period", type=float, help="period the outer loop is designed for (default: --period)")
    p.add_argument("--budget", type=int, default=12, help="sweep trials per integral gain (+1 verification)")
    p.add_argument("--duration", type=float, help="test motion length, s (default: the experiment's)")
    p.add_argument("--sim-params", help="arm_sim params file (default: config/<robot>.yaml)")
    p.add_argument("--sim-set", action="append", default=[], metavar="NAME=VALUE",
                   help="--evaluate: an arm_sim parameter override, e.g. payload.attached=true (repeatable)")
    p.add_argument("--out", help="output params YAML (default: config/controllers/<robot>_<experiment>.yaml)")
    p.add_argument("--evaluate", metavar="FILE", help="evaluate the comparison with the gains of FILE")
    p.add_argument("--candidates", help="tune only these candidates (comma-separated names): a part of the "
                   "tuning, written to --out, to be merged with --merge (parts run as parallel processes)")
    p.add_argument("--merge", nargs="+", metavar="SWEEP_YAML",
                   help="write the experiment's gains file from the .sweep.yaml records of its --candidates parts")
    a = p.parse_args(argv)

    def progress(msg):
        print(f"[tuning] {msg}", flush=True)

    if a.evaluate:
        overrides = {}
        for item in a.sim_set:
            key, sep, value = item.partition("=")
            if not sep:
                p.error(f"--sim-set takes NAME=VALUE, got {item!r}")
            overrides[key] = _value(value)
        results = evaluate(a.evaluate, a.period, a.duration, a.experiment, a.sim_params, progress, overrides)
        period = a.period or load_gains(a.evaluate)["control_period"]
        print(format_results(results, period))
        return 0
    if a.merge:
        command = "python -m experiments.tuning " + " ".join(argv if argv is not None else sys.argv[1:])
        parts = []
        for r in a.merge:
            doc = __import__("yaml").safe_load(Path(r).read_text())
            parts.append(doc.get("command", "?"))
        tuning = merge(a.merge, "; ".join(parts) + f"; then {command}")
        out = Path(a.out or config_root() / "config" / "controllers" / f"{tuning.setup.experiment.stem}.yaml")
        params, record = write(tuning, out)
        progress(f"merged {len(a.merge)} records into {params} and {record}")
        return 0 if all(sw.verified for sw in tuning.sweeps) else 1
    if a.experiment is None and a.robot is None:
        p.error("give --experiment (or --robot for its default experiment)")
    name = a.experiment or DEFAULT_EXPERIMENT.get(a.robot)
    if name not in EXPERIMENTS:
        p.error(f"no experiment {name!r} for robot {a.robot}; give --experiment, one of {list(EXPERIMENTS)}")
    exp = EXPERIMENTS[name]
    if a.robot is not None and exp.robot != a.robot:
        p.error(f"experiment {name} is for {exp.robot}, not {a.robot}")
    command = "python -m experiments.tuning " + " ".join(argv if argv is not None else sys.argv[1:])
    t0 = time.time()
    only = None
    if a.candidates:
        only = [c.strip() for c in a.candidates.split(",") if c.strip()]
        unknown = [c for c in only if c not in [k.name for k in exp.candidates if k.gain]]
        if unknown:
            p.error(f"--candidates {unknown}: the swept candidates of {name} are "
                    f"{[k.name for k in exp.candidates if k.gain]}")
        if not a.out:
            p.error("--candidates writes a part of the tuning: give --out (then --merge the parts)")
    tuning = tune(exp, a.period, a.design_period, a.budget, a.sim_params, a.joint, a.duration, progress, command,
                  only)
    out = Path(a.out or config_root() / "config" / "controllers" / f"{exp.stem}.yaml")
    params, record = write(tuning, out)
    progress(f"wrote {params} and {record} in {time.time() - t0:.0f} s")
    return 0 if all(sw.verified for sw in tuning.sweeps) else 1


if __name__ == "__main__":
    sys.exit(main())
