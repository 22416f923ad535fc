"""The comparison run with the gains of a params file (``--evaluate``): every controller on the test
motion, every measure."""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from experiments import twin
from experiments.circle_fit import circle_fit
from experiments.tuning.comparisons import EXPERIMENTS, DEFAULT_EXPERIMENT, Candidate
from experiments.tuning.gains_file import MAIN_SECTION, experiment_of, load_gains, sections
from experiments.tuning.sweep import Setup, make_setup
from joint_controllers import outer_loop


# ------------------------------------------------------------------ evaluation
@dataclass
class Result:
    """One candidate's comparison run: law and outer loop, the gains of the first joint under test, its RMS and max
    error (deg; torque tracking N·m) and RMS error through the encoder (torque: as the controller saw it), every
    measure by name and, if kept, the run's Record."""

    law: str
    outer: str
    gains: dict  # of the first joint under test
    rms_deg: float  # first joint under test, desired − true (torque tracking: N·m, τ_des − transmitted)
    max_deg: float
    rms_enc_deg: float
    name: str = ""
    metrics: dict = field(default_factory=dict)  # every measure: rms_deg_<joint>, radial_rms_mm, ...
    record: object = None


def circle_errors(model, frame: str, radius: float, qd: np.ndarray, q: np.ndarray) -> dict:
    """Radial error (mm) of ``frame`` about the desired circle (centre and plane fitted to the desired
    points by :func:`experiments.circle_fit.circle_fit`, as the experiment's analysis does) and
    the path error."""
    des = np.array([model.frame_placement(row, frame).translation for row in qd])
    act = np.array([model.frame_placement(row, frame).translation for row in q])
    centre, normal, _ = circle_fit(des)
    rel = act - centre
    in_plane = rel - np.outer(rel @ normal, normal)
    radial = (np.linalg.norm(in_plane, axis=1) - radius) * 1e3
    path = np.linalg.norm(act - des, axis=1) * 1e3
    return {"radial_rms_mm": float(np.sqrt(np.mean(radial**2))), "radial_max_mm": float(np.max(np.abs(radial))),
            "path_rms_mm": float(np.sqrt(np.mean(path**2))), "path_max_mm": float(np.max(path))}


def run_candidate(setup: Setup, cand: Candidate, gains: dict[int, dict], duration: float,
                  keep: bool = False) -> Result:
    """One comparison run of ``cand`` with ``gains`` per joint under test; every measure."""
    ctrl = setup.controller(cand.law, cand.outer, gains)
    rec = twin.run(setup.sim, setup.model, ctrl, setup.motion(), duration, q0=setup.q0)
    names = setup.model.joint_names
    m = {}
    j0 = setup.joint
    if setup.experiment.measure == "torque":
        for j in setup.joints:
            err = rec.tau_des[:, j] - rec.transmitted[:, j]
            m[f"rms_nm_{names[j]}"] = float(np.sqrt(np.mean(err**2)))
            m[f"max_nm_{names[j]}"] = float(np.max(np.abs(err)))
            seen = rec.tau_des[:, j] - rec.tau_est[:, j]
            m[f"rms_seen_nm_{names[j]}"] = float(np.sqrt(np.nanmean(seen**2)))
        rms, mx, enc = m[f"rms_nm_{names[j0]}"], m[f"max_nm_{names[j0]}"], m[f"rms_seen_nm_{names[j0]}"]
    else:
        for j in setup.joints:
            r, x = rec.stats_deg(j)
            m[f"rms_deg_{names[j]}"], m[f"max_deg_{names[j]}"] = r, x
            m[f"rms_enc_deg_{names[j]}"] = float(np.sqrt(np.mean(np.degrees(rec.qd[:, j] - rec.q[:, j]) ** 2)))
        rms, mx, enc = m[f"rms_deg_{names[j0]}"], m[f"max_deg_{names[j0]}"], m[f"rms_enc_deg_{names[j0]}"]
        spec = setup.experiment.motion
        if spec.type == "circle":
            m.update(circle_errors(setup.model, spec.circle_frame, spec.circle_radius, rec.qd, rec.q_true))
    return Result(cand.law, cand.outer, {"kp": setup.outer[j0].kp, "kd": setup.outer[j0].kd, **gains[j0]},
                  rms, mx, enc, cand.name, m, rec if keep else None)


def setup_from_file(params_file: str, experiment: str | None = None, period: float | None = None,
                    sim_params: str | None = None, sim_overrides: dict | None = None) -> Setup:
    """The comparison's setup with the outer loop of ``params_file`` (not a redesign)."""
    doc = load_gains(params_file)
    robot = doc.get("robot", "puma550")
    exp = EXPERIMENTS[experiment or experiment_of(params_file) or DEFAULT_EXPERIMENT[robot]]
    period = period or doc.get("control_period")
    controlled = tuple(doc["controller"])
    joint = controlled[0] if len(exp.joints) == 1 else None
    setup = make_setup(exp, period, None, sim_params, joint, sim_overrides)
    for i, name in enumerate(setup.model.joint_names):
        g = doc["gains"][name]
        setup.outer[i] = outer_loop.OuterLoop(float(g["kp"]), float(g["kd"]), math.nan, math.nan,
                                              math.nan, math.nan, math.nan)
    return setup


def file_gains(setup: Setup, params_file: str, cand: Candidate) -> dict[int, dict]:
    """Gains per joint under test of ``cand`` from ``params_file`` (its node section, see
    :func:`~experiments.tuning.gains_file.sections`): the swept gain read from the file, the fixed ones from the
    candidate."""
    doc = load_gains(params_file, sections(setup.experiment).get(cand.name, MAIN_SECTION))
    out = {}
    for j in setup.joints:
        g = dict(cand.fixed)
        if cand.gain:
            g[cand.gain] = float(doc["gains"][setup.model.joint_names[j]][cand.gain])
        out[j] = g
    return out


def evaluate(params_file: str, period: float | None = None, duration: float | None = None,
             experiment: str | None = None, sim_params: str | None = None, progress=None,
             sim_overrides: dict | None = None) -> list[Result]:
    """Run every controller of the comparison with the gains of ``params_file`` on its motion."""
    setup = setup_from_file(params_file, experiment, period, sim_params, sim_overrides)
    results = []
    for cand in setup.experiment.candidates:
        r = run_candidate(setup, cand, file_gains(setup, params_file, cand),
                          duration or setup.experiment.eval_duration)
        results.append(r)
        if progress:
            progress(f"{r.name}: " + ", ".join(f"{k} {v:.5g}" for k, v in r.metrics.items()))
    return results


def format_results(results: list[Result], period: float) -> str:
    """A printable table of :func:`evaluate`'s results: RMS, max, RMS seen through the encoder (or estimate) and RMS
    relative to the best, then every measure when there are more than three."""
    torque = any(k.startswith("rms_nm") for k in results[0].metrics)
    best = min(r.rms_deg for r in results) or math.nan
    what = "desired - transmitted torque (N·m)" if torque else "desired - true position (deg)"
    lines = [f"control period {period * 1e3:g} ms; error = {what}",
             (f"{'controller':<22}{'RMS':>10}{'max':>10}{'RMS seen' if torque else 'RMS enc':>10}"
              f"{'RMS / best':>12}  gains")]
    for r in results:
        name = (r.name or r.law) + (f" ({r.outer} outer)" if r.law == "torque" else "")
        gains = ", ".join(f"{k}={v:.5g}" for k, v in r.gains.items())
        lines.append(f"{name:<22}{r.rms_deg:>10.5f}{r.max_deg:>10.5f}{r.rms_enc_deg:>10.5f}"
                     f"{r.rms_deg / best:>12.1f}  {gains}")
    if len(results[0].metrics) > 3:  # several joints or a circle: every measure
        keys = list(results[0].metrics)
        lines.append(f"{'':<14}" + "".join(f"{k:>20}" for k in keys))
        for r in results:
            lines.append(f"{(r.name or r.law):<14}" + "".join(f"{r.metrics[k]:>20.5g}" for k in keys))
    return "\n".join(lines)
