"""``basesense report [RUN_DIR...]``: a markdown report of experiment runs, beside the thesis' numbers.

Without arguments it reports the newest run of every experiment under ``runs/``. For each run: what
was run (seed, code version), a table per metric with our value next to the thesis' value where the
thesis gives one, the comparisons (ratios, improvements), and the plots.

A partial run (shortened with --duration: results.json's partial) is marked as such and shown without
the thesis' numbers, which belong to the whole experiment. A run folder that ended before its results
(interrupted, failed: its status.json) is named under its experiment, with the reason, and not reported.
"""
from __future__ import annotations

import argparse
import json
import os
from pathlib import Path

from experiments import results
from .ros_env import CommandError


def _experiment_of(run: Path) -> str:
    return run.name.rsplit("-", 2)[0]


def newest_runs(root: Path) -> list[Path]:
    """The newest run folder with results of each experiment under ``root`` (folders named <name>-<stamp>)."""
    newest: dict[str, Path] = {}
    for path in sorted(root.glob("*/results.json")):
        run = path.parent
        name = _experiment_of(run)
        if name not in newest or run.name > newest[name].name:
            newest[name] = run
    return [newest[k] for k in sorted(newest)]


def unfinished_runs(root: Path, after: Path) -> list[Path]:
    """Run folders of ``after``'s experiment, newer than it, that ended without results (status.json)."""
    from .experiment import STATUS_FILE

    return sorted(p.parent for p in root.glob(f"*/{STATUS_FILE}")
                  if _experiment_of(p.parent) == _experiment_of(after) and p.parent.name > after.name
                  and not (p.parent / "results.json").exists())


def run_status(run: Path) -> str:
    """How a run folder without results ended, from its status.json."""
    from .experiment import STATUS_FILE

    try:
        status = json.loads((run / STATUS_FILE).read_text())
        return f"{status['status']}: {status['reason']}"
    except (OSError, ValueError, KeyError, TypeError):
        return "no results.json and no status.json (still running, or ended without a word)"


def _planned_duration(experiment: str) -> float | None:
    from experiments.catalog import CATALOG

    exp = CATALOG.get(experiment)
    return getattr(exp, "duration", None)


def _fmt(value) -> str:
    if value is None:
        return "–"
    if isinstance(value, float):
        return f"{value:.4g}"
    return str(value)


def run_section(run: Path, relative_to: Path) -> str:
    """The markdown section of one run folder: its metrics beside the thesis' (plots linked relative to
    ``relative_to``)."""
    doc = results.load(run / "results.json")
    partial = results.partial(doc, _planned_duration(doc["experiment"]))
    thesis = {} if partial else doc.get("thesis", {})
    thesis_ctrl = thesis.get("controllers", {})
    sim_file = doc.get("parameters", {}).get("sim_file")
    lines = [f"## {doc['experiment']}" + (" (partial run)" if partial else ""), "", doc["description"], ""]
    if partial:
        lines += [f"**Partial run**: {partial}. The thesis' numbers "
                  f"({doc.get('thesis', {}).get('source', 'none given')}) are for the whole experiment and "
                  f"are not shown beside it.", ""]
    lines += [f"Run `{run.name}`: robot {doc['robot']}" + (f" (arm_sim {sim_file})" if sim_file else "")
              + f", seed {doc['seed']}, code {doc['code_version']}, {doc['wall_time_s']:.0f} s wall time."
              + ("" if partial else f" Thesis: {thesis.get('source', 'no numbers given')}."), ""]
    metric_names = []
    for ctrl in doc["controllers"].values():
        for name in ctrl["metrics"]:
            if name not in metric_names:
                metric_names.append(name)
    unit = {m: next(c["metrics"][m]["unit"] for c in doc["controllers"].values() if m in c["metrics"])
            for m in metric_names}  # from the first controller that has the metric
    header = "| controller | " + " | ".join(f"{m} [{unit[m]}]" for m in metric_names) + " |"
    lines += [header, "|" + "---|" * (len(metric_names) + 1)]
    for name, ctrl in doc["controllers"].items():
        cells = []
        for m in metric_names:
            ours = ctrl["metrics"].get(m, {}).get("value")
            theirs = thesis_ctrl.get(name, {}).get(m)
            cells.append(_fmt(ours) + (f" (thesis {_fmt(theirs)})" if theirs is not None else ""))
        lines.append(f"| {name} | " + " | ".join(cells) + " |")
    if doc["comparisons"] and partial:
        lines += ["", "| comparison | ours |", "|---|---|"]
        for name, value in doc["comparisons"].items():
            lines.append(f"| {name} | {_fmt(value['value'])} {value['unit']} |")
    elif doc["comparisons"]:
        lines += ["", "| comparison | ours | thesis |", "|---|---|---|"]
        for name, value in doc["comparisons"].items():
            theirs = thesis.get("comparisons", {}).get(name)
            lines.append(f"| {name} | {_fmt(value['value'])} {value['unit']} | {_fmt(theirs)} |")
    for table in doc.get("tables", []):  # extra tables of an experiment (e.g. contact-detection's latencies)
        lines += ["", f"{table['title']}:", "", "| " + " | ".join(table["header"]) + " |",
                  "|" + "---|" * len(table["header"])]
        lines += ["| " + " | ".join(_fmt(c) for c in row) + " |" for row in table["rows"]]
    for other in unfinished_runs(run.parent, run):
        lines += ["", f"A newer run `{other.name}` has no results ({run_status(other)}); not reported."]
    for plot in doc["plots"]:
        lines += ["", f"![{plot}]({os.path.relpath(run / plot, relative_to)})"]
    return "\n".join(lines) + "\n"


def report(runs: list[Path], out: Path | None) -> str:
    """The markdown report of ``runs``, written to ``out`` if given; the text."""
    if not runs:
        raise CommandError("no experiment runs found (run `basesense experiment <name>` first)")
    base = out.parent if out else Path.cwd()
    text = "# basesense experiment report\n\n" + "\n".join(run_section(r, base) for r in runs)
    if out:
        from basesense_io.outputs import write_text  # temp file + rename: never half a report
        write_text(out, text)
    return text


def _cli(args: argparse.Namespace) -> int:
    from experiments.paths import config_root

    if args.runs:
        runs = [Path(r) for r in args.runs]
        missing = [f"{r} ({run_status(r)})" for r in runs if not (r / "results.json").is_file()]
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
    """The ``report`` command on ``subparsers``."""
    p = subparsers.add_parser("report", help="markdown report of experiment runs beside the thesis' numbers",
                              description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("runs", nargs="*", help="run folders (default: the newest run of each experiment in runs/)")
    p.add_argument("-o", "--output", help="write the report to this file (plots linked relative to it)")
    p.set_defaults(func=_cli)
