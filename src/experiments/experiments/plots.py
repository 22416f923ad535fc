"""PNG plots of the quantities the thesis plots: desired vs actual, error, torque, force, paths."""
from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from basesense_io.outputs import save_figure

STYLES = ["-", "--", "-.", ":"]


def _save(fig, path: Path) -> str:
    fig.tight_layout()
    save_figure(fig, path, dpi=110)
    plt.close(fig)
    return path.name


def tracking(path: Path, title: str, runs: dict[str, dict], unit: str = "deg", scale: float = 180 / np.pi) -> str:
    """Desired vs actual (top) and error (bottom) per controller; ``runs[name]`` has t, desired, actual."""
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    first = next(iter(runs.values()))
    top.plot(first["t"], first["desired"] * scale, "k", lw=1.0, label="desired")
    for k, (name, run) in enumerate(runs.items()):
        style = STYLES[k % len(STYLES)]
        top.plot(run["t"], run["actual"] * scale, style, lw=1.2, label=name)
        bottom.plot(run["t"], (run["desired"] - run["actual"]) * scale, style, lw=1.0, label=name)
    top.set_ylabel(f"position [{unit}]")
    bottom.set_ylabel(f"error [{unit}]")
    bottom.set_xlabel("time [s]")
    top.set_title(title)
    top.legend(loc="best", fontsize=8)
    bottom.legend(loc="best", fontsize=8)
    for ax in (top, bottom):
        ax.grid(alpha=0.3)
    return _save(fig, path)


def torque(path: Path, title: str, t: np.ndarray, curves: dict[str, np.ndarray], unit: str = "N·m") -> str:
    """Torque (or force) curves on one axis, e.g. desired, estimated and commanded (thesis Fig 2.8)."""
    fig, ax = plt.subplots(figsize=(8, 4))
    for k, (name, values) in enumerate(curves.items()):
        ax.plot(t, values, STYLES[k % len(STYLES)], lw=1.2, label=name)
    ax.set_xlabel("time [s]")
    ax.set_ylabel(f"[{unit}]")
    ax.set_title(title)
    ax.grid(alpha=0.3)
    ax.legend(loc="best", fontsize=8)
    return _save(fig, path)


def path_xy(path: Path, title: str, desired: np.ndarray, runs: dict[str, np.ndarray]) -> str:
    """End-effector paths in a plane (2 columns, m), plotted in mm (thesis Figs 2.13, 2.22)."""
    fig, ax = plt.subplots(figsize=(6, 6))
    ax.plot(desired[:, 0] * 1e3, desired[:, 1] * 1e3, "k", lw=1.0, label="desired")
    for k, (name, pts) in enumerate(runs.items()):
        ax.plot(pts[:, 0] * 1e3, pts[:, 1] * 1e3, STYLES[k % len(STYLES)], lw=1.2, label=name)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("[mm]")
    ax.set_ylabel("[mm]")
    ax.set_title(title)
    ax.grid(alpha=0.3)
    ax.legend(loc="best", fontsize=8)
    return _save(fig, path)
