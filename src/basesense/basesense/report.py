"""``basesense report [RUN_DIR...]``: a markdown report of experiment runs, beside the thesis' numbers.

Without arguments it reports the newest run of every experiment under ``runs/``. For each run: what
was run (seed, code version), a table per metric with our value next to the thesis' value where the
thesis gives one, the comparisons (ratios, improvements), and the plots.
"""
from __future__ import annotations

import argparse
import os
from pathlib import Path

from experiments import results
from .ros_env import CommandError


def newest_runs(root: Path) -> list[Path]:
    """The newest run folder of each experiment under ``root`` (folders named <name>-<stamp>)."""
    newest: dict[str, Path] = {}
    for path in sorted(root.glob("*/results.json")):
        run = path.parent
        name = run.name.rsplit("-", 2)[0]
        if name not in newest or run.name > newest[name].name:
            newest[name] = run
    return [newest[k] for k in sorted(newest)]


def _fmt(value) -> str:
    if value is None:
        return "–"
    if isinstance(value, float):
        return f"{value:.4g}"
    return str(value)


def run_section(run: Path, relative_to: Path) -> str:
    doc = results.load(run / "results.json")
    thesis = doc.get("thesis", {})
    thesis_ctrl = thesis.get("controllers", {})
    lines = [f"## {doc['experiment']}", "", doc["description"], "",
             f"Run `{run.name}`: robot {doc['robot']}"
             + (f" (arm_sim {doc['parameters']['sim_file']})" if doc.get("parameters", {}).get("sim_file") else "")
             + f", seed {doc['seed']}, code {doc['code_version']}, "
             f"{doc['wall_time_s']:.0f} s wall time. Thesis: {thesis.get('source', 'no numbers given')}.", ""]
    metric_names = []
    for ctrl in doc["controllers"].values():
        for name in ctrl["metrics"]:
            if name not in metric_names:
                metric_names.append(name)
    header = "| controller | " + " | ".join(
        f"{m} [{next(iter(doc['controllers'].values()))['metrics'][m]['unit']}]" for m in metric_names) + " |"
    lines += [header, "|" + "---|" * (len(metric_names) + 1)]
    for name, ctrl in doc["controllers"].items():
        cells = []
        for m in metric_names:
            ours = ctrl["metrics"].get(m, {}).get("value")
            theirs = thesis_ctrl.get(name, {}).get(m)
            cells.append(_fmt(ours) + (f" (thesis {_fmt(theirs)})" if theirs is not None else ""))
        lines.append(f"| {name} | " + " | ".join(cells) + " |")
    if doc["comparisons"]:
        lines += ["", "| comparison | ours | thesis |", "|---|---|---|"]
        for name, value in doc["comparisons"].items():
            theirs = thesis.get("comparisons", {}).get(name)
            lines.append(f"| {name} | {_fmt(value['value'])} {value['unit']} | {_fmt(theirs)} |")
    for plot in doc["plots"]:
        lines += ["", f"![{plot}]({os.path.relpath(run / plot, relative_to)})"]
    return "\n".join(lines) + "\n"


def report(runs: list[Path], out: Path | None) -> str:
    if not runs:
        raise CommandError("no experiment runs found (run `basesense experiment <name>` first)")
    base = out.parent if out else Path.cwd()
    text = "# basesense experiment report\n\n" + "\n".join(run_section(r, base) for r in runs)
    if out:
        out.write_text(text)
    return text


def _cli(args: argparse.Namespace) -> int:
    from experiments.paths import config_root

    if args.runs:
        runs = [Path(r) for r in args.runs]
        missing = [str(r) for r in runs if not (r / "results.json").is_file()]
        if missing:
            raise CommandError(f"no results.json in {', '.join(missing)}")
    else:
        runs = newest_runs(config_root() / "runs")
    try:
        text = report(runs, Path(args.output) if args.output else None)
    except ValueError as err:
        raise CommandError(str(err)) from None
    if not args.output:
        print(text)
    else:
        print(f"report written to {args.output}")
    return 0


def add_parser(subparsers) -> None:
    p = subparsers.add_parser("report", help="markdown report of experiment runs beside the thesis' numbers",
                              description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("runs", nargs="*", help="run folders (default: the newest run of each experiment in runs/)")
    p.add_argument("-o", "--output", help="write the report to this file (plots linked relative to it)")
    p.set_defaults(func=_cli)
