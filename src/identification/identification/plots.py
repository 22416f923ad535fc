"""PNG plots of identification results (matplotlib, Agg backend)."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from basesense_io.outputs import save_figure

LABELS = ("Fx [N]", "Fy [N]", "Fz [N]", "Mx [N·m]", "My [N·m]", "Mz [N·m]")


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def plot_mass_validation(validation: dict, path: str | Path, title: str = "") -> None:
    """Figs 4.2-4.3: measured and predicted Mx, My over the stops, and their difference."""
    plt = _plt()
    meas, pred = validation["_measured"], validation["_predicted"]
    k = np.arange(1, len(meas) + 1)
    fig, ax = plt.subplots(2, 2, figsize=(11, 6.5), sharex=True)
    for col, (i, name) in enumerate(((3, "Mx"), (4, "My"))):
        ax[0, col].plot(k, meas[:, i], "o", ms=4, label="measured")
        ax[0, col].plot(k, pred[:, i], "-", label="predicted")
        ax[0, col].set_ylabel(f"{name} [N·m]")
        ax[0, col].legend()
        err = meas[:, i] - pred[:, i]
        ax[1, col].plot(k, err, ".-")
        ax[1, col].axhline(0, color="k", lw=0.5)
        rms = validation["rms_error"][name.lower()]
        mx = validation["max_error"][name.lower()]
        ax[1, col].set_title(f"error: RMS {rms:.4f}, max {mx:.4f} N·m", fontsize=9)
        ax[1, col].set_ylabel(f"{name} error [N·m]")
        ax[1, col].set_xlabel("stop")
    fig.suptitle(title or "Mass parameters: measured vs predicted base moments (thesis Figs 4.2-4.3)")
    fig.tight_layout()
    save_figure(fig, path, dpi=110)
    plt.close(fig)


def plot_inertial_validation(validation: dict, path: str | Path, title: str = "") -> None:
    """Fig 4.9: measured (solid) and predicted (dashed) filtered wrench, six axes."""
    plt = _plt()
    t, meas, pred = validation["_time"], validation["_measured"], validation["_predicted"]
    fig, ax = plt.subplots(3, 2, figsize=(12, 8), sharex=True)
    rel = validation.get("relative_rms_error", {})
    for i in range(6):
        a = ax[i % 3, i // 3]
        a.plot(t, meas[:, i], "-", lw=1.2, label="measured")
        a.plot(t, pred[:, i], "--", lw=1.0, label="predicted")
        a.set_ylabel(LABELS[i])
        key = ("fx", "fy", "fz", "mx", "my", "mz")[i]
        if key in rel:
            a.set_title(f"RMS error {100 * rel[key]:.2f} % of measured", fontsize=9)
    ax[0, 0].legend()
    ax[2, 0].set_xlabel("time [s]")
    ax[2, 1].set_xlabel("time [s]")
    fig.suptitle(title or "Inertial parameters: filtered base wrench, measured vs predicted (thesis Fig 4.9)")
    fig.tight_layout()
    save_figure(fig, path, dpi=110)
    plt.close(fig)


def plot_trajectory(t, q, joint_names, path: str | Path, title: str = "") -> None:
    """Figs 4.5-4.8: joint trajectories."""
    plt = _plt()
    fig, ax = plt.subplots(len(joint_names), 1, figsize=(9, 2.2 * len(joint_names)), sharex=True)
    ax = np.atleast_1d(ax)
    for j, name in enumerate(joint_names):
        ax[j].plot(t, np.degrees(q[:, j]))
        ax[j].set_ylabel(f"{name} [deg]")
    ax[-1].set_xlabel("time [s]")
    fig.suptitle(title)
    fig.tight_layout()
    save_figure(fig, path, dpi=110)
    plt.close(fig)

