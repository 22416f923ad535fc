"""results.json of a ``basesense experiment`` run: its schema, a validator and the writer.

Schema ``experiments.results/1`` (all metric values carry their unit)::

    {
      "schema": "experiments.results/1",
      "experiment": "puma-fine-triangle",        # name in `basesense experiment --list`
      "description": "...",
      "robot": "puma550",
      "seed": 1,
      "code_version": "3f2a1c9 (dirty)",          # short commit of the checkout that ran it
      "started": "2026-12-13T08:10:00Z",
      "wall_time_s": 41.2,
      "parameters": {...},                        # the experiment's own settings (trajectory, durations)
      "controllers": {
        "<controller>": {
          "metrics": {"<metric>": {"value": 0.0013, "unit": "deg"}, ...},
          "samples": 1251,                        # control periods recorded
          "bag": "bags/<controller>",             # rosbag2 folder, relative to the run folder
          "params_files": ["params/<controller>/arm_sim.yaml", ...]
        }
      },
      "thesis": {"source": "Table 2.1", "controllers": {"<controller>": {"<metric>": value}}},
      "comparisons": {"<name>": {"value": 14.8, "unit": "ratio"}},
      "plots": ["tracking.png", ...],
      "partial": null                             # optional: why the run is not the whole experiment
    }                                             # (e.g. shortened with --duration); null = complete

A run with ``partial`` set is not comparable with the thesis: ``basesense report`` marks it and
leaves the thesis' numbers out (:func:`partial`).
"""
from __future__ import annotations

import json
import math
import subprocess
from pathlib import Path
from typing import Any

SCHEMA = "experiments.results/1"
_TOP = {"schema": str, "experiment": str, "description": str, "robot": str, "seed": int,
        "code_version": str, "started": str, "wall_time_s": (int, float), "parameters": dict,
        "controllers": dict, "thesis": dict, "comparisons": dict, "plots": list}


def _metric_errors(where: str, metric: Any) -> list[str]:
    if not isinstance(metric, dict) or set(metric) != {"value", "unit"}:
        return [f"{where} must be {{'value': number, 'unit': str}}, got {metric!r}"]
    errors = []
    value = metric["value"]
    if value is not None and (not isinstance(value, (int, float)) or isinstance(value, bool)
                              or not math.isfinite(value)):
        errors.append(f"{where}.value must be a finite number or null, got {value!r}")
    if not isinstance(metric["unit"], str):
        errors.append(f"{where}.unit must be a string, got {metric['unit']!r}")
    return errors


def validate(doc: dict) -> list[str]:
    """Every way ``doc`` departs from the schema, as 'path: problem' strings (empty if valid)."""
    errors = []
    for key, kind in _TOP.items():
        if key not in doc:
            errors.append(f"{key}: missing")
        elif not isinstance(doc[key], kind) or isinstance(doc[key], bool):
            errors.append(f"{key}: expected {kind}, got {type(doc[key]).__name__}")
    if doc.get("schema") not in (None, SCHEMA):
        errors.append(f"schema: expected {SCHEMA!r}, got {doc.get('schema')!r}")
    for name, ctrl in (doc.get("controllers") or {}).items():
        where = f"controllers.{name}"
        if not isinstance(ctrl, dict):
            errors.append(f"{where}: expected an object")
            continue
        for key, kind in (("metrics", dict), ("samples", int), ("bag", str), ("params_files", list)):
            if not isinstance(ctrl.get(key), kind):
                errors.append(f"{where}.{key}: expected {kind.__name__}, got {ctrl.get(key)!r}")
        for metric, value in (ctrl.get("metrics") or {}).items():
            errors += _metric_errors(f"{where}.metrics.{metric}", value)
    for name, value in (doc.get("comparisons") or {}).items():
        errors += _metric_errors(f"comparisons.{name}", value)
    if doc.get("partial") is not None and not (isinstance(doc["partial"], str) and doc["partial"]):
        errors.append(f"partial: expected null or the reason (a non-empty string), got {doc['partial']!r}")
    return errors


def partial(doc: dict, planned_duration: float | None = None) -> str | None:
    """Why the run of ``doc`` is not the whole experiment, or None. Documents written before
    ``partial`` existed are judged by their ``parameters.duration_s`` against ``planned_duration``
    (the experiment's duration in the catalog) when it is given."""
    if doc.get("partial"):
        return doc["partial"]
    ran = (doc.get("parameters") or {}).get("duration_s")
    if "partial" not in doc and planned_duration is not None and isinstance(ran, (int, float)) \
            and abs(ran - planned_duration) > 1e-9 * max(1.0, planned_duration):
        return (f"ran {ran:g} s of the experiment's {planned_duration:g} s (shortened with --duration): "
                f"not comparable with the thesis")
    return None


def code_version(root: Path) -> str:
    """The checkout's short commit (``git rev-parse --short HEAD``), marked dirty when tracked files have
    uncommitted changes; "unknown" outside a git checkout."""
    try:
        sha = subprocess.run(["git", "-C", str(root), "rev-parse", "--short", "HEAD"], capture_output=True,
                             text=True, check=True).stdout.strip()
        dirty = subprocess.run(["git", "-C", str(root), "status", "--porcelain", "--untracked-files=no"],
                               capture_output=True, text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"
    return f"{sha} (dirty)" if dirty else sha


def write(doc: dict, path: Path) -> None:
    """Write ``doc`` after validating it; ValueError lists every schema problem."""
    errors = validate(doc)
    if errors:
        raise ValueError("results.json does not match its schema:\n  " + "\n  ".join(errors))
    from basesense_io.outputs import write_text

    write_text(path, json.dumps(doc, indent=2, sort_keys=False) + "\n")


def load(path: Path) -> dict:
    """A results.json read back; ValueError listing every schema problem."""
    doc = json.loads(Path(path).read_text())
    errors = validate(doc)
    if errors:
        raise ValueError(f"{path} does not match the results schema:\n  " + "\n  ".join(errors))
    return doc
