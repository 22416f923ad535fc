"""The run plan of one controller of an experiment: the parameters of every node and the sim time.

A plan is what the DDS runner (``basesense experiment``) launches and what the offline twin
(:mod:`experiments.twin`) computes, so both read the same params files the same way.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import yaml

from basesense_io.outputs import write_text


class ExperimentError(ValueError):
    """A plan or an analysis cannot be made; the message says which file, field or run and why."""


@dataclass
class RunPlan:
    """What one controller's run needs: the parameters of every node and the sim time to run."""

    controller: str
    duration: float  # s of sim time
    params: dict[str, dict]  # node name -> ros__parameters


def load_params(path: Path, node: str) -> dict:
    """The ros__parameters of ``node`` in a params file."""
    doc = yaml.safe_load(Path(path).read_text()) or {}
    if node not in doc:
        raise ExperimentError(f"{path} has no section for node {node!r} (it has {sorted(doc)})")
    return dict(doc[node]["ros__parameters"])


def merge(base: dict, overrides: dict) -> dict:
    """Nested merge of parameter trees; dotted override keys address nested entries."""
    out = {k: (dict(v) if isinstance(v, dict) else v) for k, v in base.items()}
    for key, value in overrides.items():
        head, _, rest = key.partition(".")
        if rest:
            out[head] = merge(out.get(head, {}) if isinstance(out.get(head), dict) else {}, {rest: value})
        elif isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = merge(out[key], value)
        else:
            out[key] = value
    return out


def write_params(folder: Path, plan: RunPlan) -> dict[str, Path]:
    """One ``<node>.yaml`` params file per node of ``plan`` in ``folder``; node name -> path."""
    folder.mkdir(parents=True, exist_ok=True)
    files = {}
    for node, params in plan.params.items():
        path = folder / f"{node}.yaml"
        write_text(path, yaml.safe_dump({node: {"ros__parameters": params}}, sort_keys=False))
        files[node] = path
    return files


def expected_samples(plan: RunPlan) -> int:
    """Samples of each loop topic the run needs: round(duration / T) periods and the next sample (the
    sim publishes at t = 0, T, 2T, ...)."""
    period = float(plan.params["arm_sim"].get("control_period", 0.008))
    return int(round(plan.duration / period)) + 1
