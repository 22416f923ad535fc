"""The force-control experiments of ``basesense experiment`` (thesis ch. 3): ``force-step``,
``force-resolution`` and ``force-noise``, over DDS in lockstep with the ``force_controller`` node.

Set-up (the offline bench's, :mod:`experiments.force_bench`): PUMA 550 joint 1 presses
the eq 3.1 surface (K_env = 50 kN/m, b_env = 100 N·s/m) with tool0 from theta = (0, 0, 90°, 0, 0),
starting at rest touching it with zero force; the surface plane and the push direction come from
the same ``geometry()``. The graph: arm_sim (lockstep, surface on), ft_estimator (``tare`` mode,
``remove_gravity``: eqs 2.10-2.11, tared on its first sample) and force_controller (one law per
run, the gains of ``config/controllers/puma550_force.yaml``, the other joints held by the shared
outer loop). The contact force measured is the simulator's ground truth along the surface normal
(``sim/contact_force``); the base-sensor estimate the controller saw (``force_state`` f_meas) is
reported beside it.

The measures are :mod:`experiments.force_measures`' (the same functions as offline):
step_metrics for the 10 N step (Figs 3.7-3.9); for the resolution, ladder_result per size on one
staircase run per law (the ladders of the offline experiment back to back, smallest size first; a
size during or after which the safety supervisor stopped the task, or the command saturated, counts
as diverged and is left out, as offline; the sizes after it never ran and count as not resolved) and
resolution() over the sizes.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from . import metrics, plots
from .plan import RunPlan, load_params, merge
from force_control.contact import DEFAULT_SIGMA
from .series import read

from basesense_io.outputs import save_figure

FORCE_GAINS = "config/controllers/puma550_force.yaml"
FORCE_TOPICS = ["/clock", "joint_states", "base_wrench", "estimated_joint_torque", "effort_command", "force_state",
                "sim/joint_states", "sim/base_wrench", "sim/contact_force"]
STATE = ("stamp", "phase", "t", "f_des", "f_meas", "command", "tau_des", "tau_est", "q", "stopped", "limited")


def _num(x) -> float | None:
    """A metric value: finite float, or None (inf / NaN / 'inf' strings)."""
    try:
        x = float(x)
    except (TypeError, ValueError):
        return None
    return x if math.isfinite(x) else None


class _NotRun:
    """A ladder size the staircase never reached (an earlier size diverged): counted as not resolved,
    so a resolution is never claimed on a decade that was not measured."""

    resolved = False


NOT_RUN = _NotRun()


@dataclass
class ForceExperiment:
    """One force experiment of ``basesense experiment`` (module docstring): the laws run (one DDS run each), the task
    duration after the tare (s), the step (N, s) or the resolution staircase (sizes N smallest first, base N, hold
    s, holds, ramp s, start s), the base-sensor noise (N, N·m), the measurement filter cut-off (Hz), the headline
    signal and the thesis' numbers to compare with."""

    name: str
    description: str
    kind: str  # "step" or "resolution"
    controllers: list[str]  # force laws (force_control.cycle.FORCE_LAWS), one run each
    duration: float  # s of force task after the tare (step: the run; resolution: at most the staircase)
    robot: str = "puma550"
    gains_file: str = FORCE_GAINS
    step: float = 10.0  # N
    step_time: float = 0.1  # s
    sizes: tuple[float, ...] = ()  # N, resolution ladder sizes, smallest first
    base: float = 5.0  # N
    hold: float = 5.0  # s
    holds: int = 8
    ramp: float = 1.0  # s
    start: float = 3.0  # s
    noise_sigma: tuple[float, ...] = (0.0,) * 6
    cutoff: float = 2.0  # Hz, the measurement filter of the resolution measure
    signal: str = "true"  # the force signal of the headline resolution: "true" or "measured"
    thesis: dict = field(default_factory=dict)
    comparisons: list[tuple[str, str, str, str]] = field(default_factory=list)
    topics: list[str] = field(default_factory=lambda: list(FORCE_TOPICS))

    # ---------------------------------------------------------------- set-up
    def setup(self, seed: int, root: Path):
        """The offline bench's ForceSetup for this experiment (the checkout's robot params file under ``root``, this
        experiment's noise, ``seed``)."""
        from experiments import force_bench as fx

        return fx.ForceSetup(params_file=str(root / "config" / f"{self.robot}.yaml"),
                             noise_sigma=tuple(float(s) for s in self.noise_sigma), seed=int(seed))

    def staircase(self):
        """The StaircaseSchedule of the resolution experiment: the sizes whose ladders fit in ``duration``, smallest
        first; ValueError if not even one fits."""
        from force_control.schedules import StaircaseSchedule

        sched = StaircaseSchedule(tuple(self.sizes), self.base, self.ramp, self.start, self.hold, self.holds)
        fit = [s for i, s in enumerate(self.sizes) if sched.start + (i + 1) * sched.segment <= self.duration + 1e-9]
        if not fit:
            raise ValueError(f"{self.name}: --duration {self.duration} s holds no ladder (one needs "
                             f"{sched.start + sched.segment:g} s)")
        return StaircaseSchedule(tuple(fit), self.base, self.ramp, self.start, self.hold, self.holds)

    def task_time(self) -> float:
        """Force-task time of one run after the tare (s): ``duration`` for a step, the staircase's duration for a
        resolution experiment."""
        return self.duration if self.kind == "step" else self.staircase().duration

    def plan(self, controller: str, robot: str, seed: int, root: Path) -> RunPlan:
        """The RunPlan of law ``controller``: arm_sim in lockstep with the surface of the bench's geometry,
        ft_estimator in tare mode with remove_gravity, force_controller with the gains file's section of that law,
        the schedule and the safety limits; the sim time is the tare plus the task time."""
        from arm_description import urdf_path
        from arm_description.model import ArmModel
        from experiments import force_bench as fx
        from experiments import force_tuning

        setup = self.setup(seed, root)
        model = ArmModel.from_urdf(urdf_path(robot))
        geo = fx.geometry(model, setup)
        names = model.joint_names
        sim_yaml = load_params(root / "config" / f"{robot}.yaml", "arm_sim")
        sim = merge(sim_yaml, {"mode": "lockstep", "autostart": False,
                               **setup.sim_overrides(geo, names)})
        est = {"robot": robot, "mode": "tare", "remove_gravity": True}
        gains = force_tuning.load(root / self.gains_file)[controller]
        sigma = [float(s) if s > 0 else d for s, d in zip(setup.noise_sigma, DEFAULT_SIGMA)]
        ctrl = {"robot": robot, "control_period": float(sim_yaml["control_period"]),
                "command_delay": int(sim_yaml["command_delay"]), "law": controller,
                "task.joint": names[setup.joint], "task.direction": [float(x) for x in geo.direction],
                "k_env": float(setup.k_env), "tare_time": float(fx.TARE_TIME),
                "hold.at_first_sample": False, "hold.positions": [float(x) for x in setup.q0],
                "contact.static": "model_tare", "contact.solve": "normal", "contact.sigma": sigma,
                "estimate_timeout": 5.0}
        for key, value in gains.items():
            ctrl[f"gains.{key}"] = value if isinstance(value, str) else float(value)
        if self.kind == "step":
            ctrl.update({"force.schedule": "step", "force.step.size": float(self.step),
                         "force.step.time": float(self.step_time), "force.step.before": 0.0,
                         "safety.force_limit": 10.0 * abs(self.step)})
        else:
            s = self.staircase()
            ctrl.update({"force.schedule": "staircase", "force.staircase.sizes": [float(x) for x in s.sizes],
                         "force.staircase.base": float(s.base), "force.staircase.ramp": float(s.ramp),
                         "force.staircase.start": float(s.start), "force.staircase.hold": float(s.hold),
                         "force.staircase.holds": int(s.holds),
                         "safety.force_limit": 3.0 * (s.base + max(s.sizes)) + 20.0})
        duration = fx.TARE_TIME + self.task_time()  # every sample of it is analysed (tare + task)
        return RunPlan(controller, duration, {"arm_sim": sim, "ft_estimator": est, "force_controller": ctrl})

    # ---------------------------------------------------------------- analysis
    def _series(self, run_dir: Path, run: dict, normal: np.ndarray) -> dict:
        data = read(run_dir / run["bag"], ["force_state", "sim/contact_force"])
        from experiments.force_bench import TARE_TIME

        # the loop runs on while the graph is stopped: keep the run's samples, tare + force task
        rows = data["force_state"]["data"][: int(round((TARE_TIME + self.task_time()) / self._period))]
        samples = len(rows)
        rows = rows[rows[:, STATE.index("phase")] == 1.0]
        t = rows[:, STATE.index("t")]
        contact = data["sim/contact_force"].at(rows[:, 0], "wrench")[:, :3]
        col = lambda name: rows[:, STATE.index(name)]  # noqa: E731
        return {"t": t, "f_true": contact @ normal, "f_meas": col("f_meas"), "f_des": col("f_des"),
                "command": col("command"), "stopped": col("stopped") > 0, "samples": int(samples)}

    def analyse(self, run_dir: Path, runs: dict) -> dict:
        """results.json's experiment part from the recorded runs: per law the measures of
        :mod:`experiments.force_measures` (on the true contact force and on the controller's estimate), the plots,
        the comparisons and the parameters. ``runs``: controller -> {"bag": rosbag2 folder, "params_files":
        [...]}, both relative to ``run_dir``."""
        from arm_description import urdf_path
        from arm_description.model import ArmModel
        from experiments import force_bench as fx
        from experiments import force_measures as fm
        from experiments import force_tuning
        from .paths import config_root

        root = config_root()
        setup = self.setup(1, root)
        model = ArmModel.from_urdf(urdf_path(self.robot))
        geo = fx.geometry(model, setup)
        self._period = setup.control_period
        effort = float(model.joints[setup.joint].effort)
        gains = force_tuning.load(root / self.gains_file)
        controllers, details, plot_files = {}, {}, []
        for ctrl, run in runs.items():
            s = self._series(run_dir, run, geo.normal)
            if self.kind == "step":
                m, d = self._step(s, fm)
            else:
                m, d = self._resolution(s, fm, effort)
            controllers[ctrl] = {"metrics": m, "samples": s["samples"], "bag": run["bag"],
                                 "params_files": run["params_files"]}
            details[ctrl] = {"gains": gains[ctrl], "force_samples": int(len(s["t"])), **d}
            curves = {"F_des": s["f_des"], "contact force (true)": s["f_true"],
                      "base-sensor estimate": s["f_meas"]}
            plot_files.append(plots.torque(run_dir / f"force_{ctrl}.png", f"{self.name}: {ctrl} ({self.robot} "
                                           f"joint 1 on the 50 kN/m surface)", s["t"], curves, unit="N"))
            if self.kind == "resolution":
                plot_files.append(self._ladder_plot(run_dir / f"ladders_{ctrl}.png", ctrl, s, d["ladders"], fm))
        comparisons = {}
        for name, kind, a, b in self.comparisons:
            if a in controllers and b in controllers:
                key = "resolution" if self.kind == "resolution" else "steady_state_error_pct"
                ma, mb = controllers[a]["metrics"], controllers[b]["metrics"]
                comparisons[name] = metrics.ratio(ma[key], mb[key])
                if self.kind == "resolution" and ma[key]["value"] is None and mb[key]["value"] is not None:
                    # a resolved nothing: its resolution is coarser than the largest size, so the ratio
                    # is at least largest / b's resolution
                    comparisons[name + "_at_least"] = metrics.metric(
                        ma["resolution_bound"]["value"] / mb[key]["value"], "ratio (lower bound)")
        params = {"duration_s": self.duration, "task_time_s": self.task_time(), "tare_time_s": fx.TARE_TIME,
                  "gains_file": self.gains_file, "k_env": setup.k_env, "b_env": setup.b_env,
                  "noise_sigma": list(self.noise_sigma), "q0": list(setup.q0),
                  "surface_point": geo.point.tolist(), "surface_normal": geo.normal.tolist(),
                  "measures": "experiments.force_measures (module docstring)"}
        if self.kind == "step":
            params.update(step_N=self.step, step_time_s=self.step_time, band=fm.BAND)
        else:
            params.update(sizes=list(self.staircase().sizes), base_N=self.base, hold_s=self.hold, holds=self.holds,
                          cutoff_hz=self.cutoff, track_tol=fm.TRACK_TOL, distinguish=fm.DISTINGUISH,
                          headline_signal=self.signal)
        return {"controllers": controllers, "thesis": self.thesis, "comparisons": comparisons, "plots": plot_files,
                "parameters": params, "details": details}

    def _ladder_plot(self, path: Path, ctrl: str, s: dict, ladders: dict, fm) -> str:
        """One panel per ladder size, zoomed on it (Figs 3.15-3.17, 3.22 analogues): F_des, the true
        contact force and the 2 Hz Butterworth-filtered base-sensor estimate the measure reads."""
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        sched = self.staircase()
        filtered = fm.butterworth(s["f_meas"], self._period, self.cutoff)
        n = len(sched.sizes)
        cols = 2
        rows = (n + cols - 1) // cols
        fig, axes = plt.subplots(rows, cols, figsize=(11, 2.2 * rows), squeeze=False)
        for i, size in enumerate(sched.sizes):
            ax = axes[i // cols][i % cols]
            w = sched.windows(i)
            sel = (s["t"] >= w[0][0]) & (s["t"] < w[-1][1])
            t = s["t"][sel]
            ax.plot(t, s["f_des"][sel], "k--", lw=0.8, label="F_des")
            ax.plot(t, s["f_true"][sel], lw=0.8, label="contact force (true)")
            ax.plot(t, filtered[sel], lw=0.8, label=f"estimate, {self.cutoff:g} Hz Butterworth")
            ax.set_ylim(sched.base - 1.5 * size - 0.3, sched.base + 2.5 * size + 0.3)
            entry = ladders[str(size)]["true" if self.signal == "true" else "measured"]
            verdict = entry if isinstance(entry, str) else ("resolved" if entry["resolved"] else "not resolved")
            ax.set_title(f"{size:g} N: {verdict}", fontsize=8)
            ax.tick_params(labelsize=7)
        for j in range(n, rows * cols):
            axes[j // cols][j % cols].axis("off")
        axes[0][0].legend(fontsize=6, loc="upper left")
        fig.suptitle(f"{self.name}: {ctrl}, resolution ladders [N] vs time [s]", fontsize=9)
        fig.tight_layout()
        save_figure(fig, path, dpi=90)
        plt.close(fig)
        return path.name

    def _step(self, s: dict, fm) -> tuple[dict, dict]:
        true = fm.step_metrics(s["t"], s["f_true"], self.step, self.step_time)
        meas = fm.step_metrics(s["t"], s["f_meas"], self.step, self.step_time)
        m = {"overshoot_pct": metrics.metric(true.overshoot_pct, "%"),
             "rise_time": metrics.metric(_num(true.rise_time), "s"),
             "settling_time": metrics.metric(_num(true.settling_time), "s (null: not settled)"),
             "steady_state_error_pct": metrics.metric(true.steady_state_error_pct, "%"),
             "oscillates": metrics.metric(1.0 if true.oscillates else 0.0, "flag (1 = sustained oscillation)"),
             "alternations": metrics.metric(true.alternations, "count"),
             "peak_to_peak": metrics.metric(true.peak_to_peak, "N"),
             "steady_state_error_pct_measured": metrics.metric(meas.steady_state_error_pct, "%"),
             "stopped": metrics.metric(1.0 if s["stopped"].any() else 0.0, "flag (1 = safety stop)")}
        return m, {"metrics_true": true.as_dict(), "metrics_measured": meas.as_dict()}

    def _resolution(self, s: dict, fm, effort: float) -> tuple[dict, dict]:
        sched = self.staircase()
        t = s["t"]
        diverged = s["stopped"] | (np.abs(s["command"]) >= 0.99 * effort)
        out, pairs = {}, {"true": [], "measured": []}
        gone = False  # a size diverged: the later ladders of the staircase never ran
        for i, size in enumerate(sched.sizes):
            windows = sched.windows(i)
            begin, end = windows[0][0], windows[-1][1]
            if not gone and (bool(diverged[(t >= begin) & (t < end)].any()) or t[-1] < end - 2 * self._period):
                gone = True
                status = "diverged" if t[-1] >= end - 2 * self._period else "not recorded"
                for sig in pairs:
                    pairs[sig].append((size, None))  # as offline: a diverged size is left out of the decade check
                out[str(size)] = {sig: status for sig in pairs}
                continue
            for sig, f in (("true", s["f_true"]), ("measured", s["f_meas"])):
                res = NOT_RUN if gone else fm.ladder_result(t, f, windows, size, self._period, self.cutoff)
                pairs[sig].append((size, res))
            out[str(size)] = {sig: ("not run (an earlier size diverged)" if gone else pairs[sig][-1][1].as_dict())
                              for sig in pairs}
        res = {sig: fm.resolution(p) for sig, p in pairs.items()}
        other = "measured" if self.signal == "true" else "true"
        largest = max(sched.sizes)
        bound = _num(res[self.signal])
        m = {"resolution": metrics.metric(_num(res[self.signal]), "N (null: no size resolved)"),
             "resolution_bound": metrics.metric(largest if bound is None else bound,
                                                "N (the resolution; when none was resolved the largest size "
                                                "tried: the resolution is coarser than it)"),
             f"resolution_{other}": metrics.metric(_num(res[other]), "N (null: no size resolved)"),
             "diverged_sizes": metrics.metric(sum(1 for _, r in pairs["true"] if r is None), "count"),
             "not_run_sizes": metrics.metric(sum(1 for _, r in pairs["true"] if r is NOT_RUN), "count"),
             "stopped": metrics.metric(1.0 if s["stopped"].any() else 0.0, "flag (1 = safety stop)")}
        return m, {"ladders": out, "resolution": {k: _num(v) for k, v in res.items()}}


# N, smallest first: PD without torque feedback sticks (joint-1 static friction F(0) = 6.8 N·m, eq 2.12,
# is 44 N at the 0.156 m lever; its Coulomb part 5.05 N·m is 32 N) below ~10 N, so the ladder reaches
# 50 N to measure it too
LADDER = (0.05, 0.1, 0.2, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 50.0)
RESOLUTION_LAWS = ["implicit_pd", "implicit_torque", "explicit"]


def _ladder_time(sizes, hold, holds, start=3.0) -> float:
    return start + len(sizes) * hold * holds


FORCE_EXPERIMENTS = [
    ForceExperiment(
        name="force-step",
        description="PUMA joint 1 starting in contact with the 50 kN/m surface: a 10 N force step under pure "
                    "integral, integral + damping, integral + dominant pole torque control and explicit force "
                    "control (thesis Figs 3.7-3.9)",
        kind="step", controllers=["integral", "damping", "pole", "explicit"], duration=20.0,
        thesis={"source": "Figs 3.7-3.9 (simulation; no table): pure integral stable but oscillating; damping "
                          "reduces the oscillation; the dominant pole (a = 1.43 rad/s) is well damped with the "
                          "rise time of its time constant (10-90 % of a/(s+a): ln 9 / a = 1.54 s). Targets "
                          "(ours): pole overshoot < 10 %, no sustained oscillation; explicit steady-state "
                          "error < 1 %",
                "controllers": {"integral": {"oscillates": 1}, "pole": {"oscillates": 0, "rise_time": 1.54}}}),
    ForceExperiment(
        name="force-resolution",
        description="PUMA joint 1 in contact: the smallest tracked force increment (force_measures ladder "
                    "measure) for PD without torque feedback, PD with base-sensor torque feedback (implicit "
                    "force control, Figs 3.15-3.17) and explicit force control",
        kind="resolution", controllers=list(RESOLUTION_LAWS), sizes=LADDER, hold=4.0, holds=4,
        duration=_ladder_time(LADDER, 4.0, 4),
        thesis={"source": "ch. 3.5.2, Figs 3.15-3.17 (simulation): about 2 N for PD, about 0.1 N with torque "
                          "feedback. Target: with torque feedback <= 0.1 N and >= 10 times finer than PD",
                "controllers": {"implicit_pd": {"resolution": 2.0}, "implicit_torque": {"resolution": 0.1}},
                "comparisons": {"pd_over_torque_feedback": 20.0}},
        comparisons=[("pd_over_torque_feedback", "ratio", "implicit_pd", "implicit_torque")]),
    ForceExperiment(
        name="force-noise",
        description="force-resolution with base-sensor noise (0.5 N, 0.05 N·m per axis, seeded) and the "
                    "resolution read on the base-sensor force estimate through a 2nd-order 2 Hz Butterworth "
                    "filter (Figs 3.21-3.22)",
        kind="resolution", controllers=list(RESOLUTION_LAWS), sizes=LADDER, hold=4.0, holds=4,
        duration=_ladder_time(LADDER, 4.0, 4), noise_sigma=DEFAULT_SIGMA, signal="measured",
        thesis={"source": "ch. 3.5.3, Figs 3.21-3.22 (experiment, real sensor noise filtered by a 2nd-order "
                          "Butterworth): about 1.5 N for PD, about 0.5 N with torque feedback",
                "controllers": {"implicit_pd": {"resolution": 1.5}, "implicit_torque": {"resolution": 0.5}},
                "comparisons": {"pd_over_torque_feedback": 3.0}},
        comparisons=[("pd_over_torque_feedback", "ratio", "implicit_pd", "implicit_torque")]),
]
