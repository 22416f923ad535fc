"""The tuning's output: the gains params file (``config/controllers/<stem>.yaml``, node sections and
a header saying how it was made) and its sweep record (``<stem>.sweep.yaml``)."""
from __future__ import annotations

from dataclasses import asdict
from pathlib import Path

import numpy as np

from experiments.tuning.comparisons import Candidate, Experiment
from experiments.tuning.criterion import (DIVERGENCE_FACTOR, OSC_FACTOR, OSC_MIN_REVERSALS, SATURATION_FRACTION,
                                         oscillation_threshold)
from experiments.tuning.sweep import Tuning
from joint_controllers.laws import TORQUE_LAWS
from joint_controllers.trajectories import TrajectorySpec


# ------------------------------------------------------------------ output
def _f(x: float) -> float:
    return float(f"{x:.6g}")


def _plain(x):
    if isinstance(x, dict):
        return {k: _plain(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_plain(v) for v in x]
    if isinstance(x, (float, np.floating)):
        return _f(float(x))
    if isinstance(x, np.integer):
        return int(x)
    return x


MAIN_SECTION = "joint_controller"


def _main_candidate(experiment: Experiment) -> Candidate:
    """The controller the params file selects: the torque loop if the comparison has one."""
    return next((c for c in experiment.candidates if c.law in TORQUE_LAWS and c.gain),
                experiment.candidates[0])


def sections(experiment: Experiment) -> dict[str, str]:
    """Candidate name -> node section of the gains file holding its gains. The main candidate and
    every candidate whose swept gain no earlier candidate of the main section sweeps share
    ``joint_controller``; a candidate sweeping a gain already held there (two torque loops, both
    k_int) gets ``joint_controller_<name>``."""
    main = _main_candidate(experiment)
    ordered = [main] + [c for c in experiment.candidates if c is not main]
    held, out = set(), {}
    for c in ordered:
        if c.gain and c.gain in held:
            out[c.name] = f"{MAIN_SECTION}_{c.name}"
        else:
            out[c.name] = MAIN_SECTION
            if c.gain:
                held.add(c.gain)
    return out


def trajectory_tree(spec: TrajectorySpec) -> dict:
    """The node's trajectory.* parameters for ``spec``."""
    traj = {"type": spec.type, "joints": list(spec.joints)}
    if spec.type == "circle":
        traj["circle"] = {"start_on_circle": spec.circle_centre is None, "radius": _f(spec.circle_radius),
                          "speed": _f(spec.circle_speed), "frame": spec.circle_frame}
        if spec.circle_centre is not None:
            traj["circle"]["centre"] = [_f(v) for v in spec.circle_centre]
        if spec.circle_normal is not None:
            traj["circle"]["normal"] = [_f(v) for v in spec.circle_normal]
        return traj
    traj["amplitude"] = [_f(a) for a in spec.amplitude]
    if spec.type in ("triangle", "torque_triangle") and any(spec.speed):
        traj["speed"] = [_f(v) for v in spec.speed]
    elif spec.type in ("triangle", "torque_triangle", "sine"):
        traj["frequency"] = [_f(v) for v in spec.frequency]
    if spec.type == "torque_triangle":
        traj["offset"] = [_f(v) for v in spec.offset]
    return traj


def tuned_gains(tuning: Tuning, section: str = MAIN_SECTION) -> dict[str, dict[str, float]]:
    """joint name -> tuned integral gains of the sweeps of the candidates of node ``section``."""
    s = tuning.setup
    where = sections(s.experiment)
    out = {s.model.joint_names[j]: {} for j in s.joints}
    for sw in tuning.sweeps:
        if sw.tuned is None or where.get(sw.label or sw.law, MAIN_SECTION) != section:
            continue
        cand = Candidate(sw.law, sw.outer, sw.gain)
        for j, g in s.per_joint(cand, sw.tuned).items():
            out[s.model.joint_names[j]][sw.gain] = _f(g[sw.gain])
    return out


def params_tree(tuning: Tuning) -> dict:
    """The params file: node section ``joint_controller`` (the main candidate selected) and one
    complete section per candidate with its own section (see :func:`sections`)."""
    s = tuning.setup
    tree = {MAIN_SECTION: {"ros__parameters": _section(tuning, MAIN_SECTION, _main_candidate(s.experiment))}}
    for name, section in sections(s.experiment).items():
        if section != MAIN_SECTION:
            cand = next(c for c in s.experiment.candidates if c.name == name)
            tree[section] = {"ros__parameters": _section(tuning, section, cand)}
    return tree


def _section(tuning: Tuning, section: str, main: Candidate) -> dict:
    s = tuning.setup
    gains = {}
    for i, name in enumerate(s.model.joint_names):
        gains[name] = {"kp": _f(s.outer[i].kp), "kd": _f(s.outer[i].kd)}
    for name, g in tuned_gains(tuning, section).items():
        gains[name].update(g)
    params = {
        "robot": s.experiment.robot,
        "control_period": s.period,
        "command_delay": s.delay,
        "gravity_feedforward": True,
        "anti_windup": "clamp",
        "controller": {j: main.law for j in s.experiment.joints},
        "outer_loop": {j: main.outer if main.law == "torque" else "pd" for j in s.experiment.joints},
        "gains": gains,
        "trajectory": trajectory_tree(s.experiment.motion),
    }
    return params


def sweep_tree(tuning: Tuning) -> dict:
    """The sweep record (``<stem>.sweep.yaml``): experiment, command, periods, budget, the instability criterion's
    numbers, the outer loop per joint and every trial of every sweep."""
    s = tuning.setup
    names = s.model.joint_names
    return _plain({
        "experiment": s.experiment.name, "description": s.experiment.description,
        "robot": s.experiment.robot, "joints": list(s.experiment.joints), "command": tuning.command,
        "used_by": list(s.experiment.used_by), "sim_overrides": s.sim_overrides,
        "control_period": s.period, "design_period": s.design_period, "command_delay": s.delay,
        "budget_per_controller": tuning.budget + 1, "test_duration": s.experiment.test_duration,
        "criterion": {
            "output": "base-sensor torque" if s.experiment.measure == "torque" else "encoder position",
            "motion_frequency_hz": s.frequency,
            "amplitude": {names[j]: a for j, a in s.amplitude.items()},
            "divergence_bound": {names[j]: DIVERGENCE_FACTOR * a for j, a in s.amplitude.items()},
            "reversal_hysteresis": {names[j]: s.hysteresis(j) for j in s.joints},
            "oscillation": f">= max({OSC_MIN_REVERSALS}, {OSC_FACTOR:g} x the motion's own) reversals over "
                           "the second half",
            "oscillation_threshold_reversals": oscillation_threshold(s, s.experiment.test_duration),
            "saturation_fraction": SATURATION_FRACTION},
        "outer_loop": {name: asdict(o) for name, o in zip(names, s.outer)},
        "sweeps": [{"law": sw.law, "label": sw.label, "outer": sw.outer, "gain": sw.gain,
                    "limit": sw.limit, "tuned": sw.tuned, "verified": sw.verified,
                    "trials": [asdict(t) for t in sw.trials]} for sw in tuning.sweeps],
    })


def header(tuning: Tuning) -> list[str]:
    """The gains file's header comment lines: what was tuned, the command that reproduces it, the procedure with its
    numbers and the sweep record in short."""
    s = tuning.setup
    e = s.experiment
    names = s.model.joint_names
    o = s.outer[s.joint]
    output = "base-sensor torque" if e.measure == "torque" else "encoder position"
    joints = ", ".join(e.joints)
    h = ", ".join(f"{names[j]} {s.hysteresis(j):.4g} {'N·m' if e.measure == 'torque' else 'rad'}" for j in s.joints)
    window = e.test_duration / 2
    lines = [
        f"# Tuned gains for the joint_controller node: {e.description}.",
        f"# Reproduce: {tuning.command}",
    ]
    if e.used_by:
        lines.append(f"# Used by: basesense experiment {', '.join(e.used_by)}.")
    if s.sim_overrides:
        lines.append(f"# arm_sim: {e.sim_params} with {s.sim_overrides} -- run the sim with the same.")
    elif e.sim_file:
        lines.append(f"# arm_sim: {e.sim_params} -- run the sim with the same.")
    lines += [
        "# Procedure (experiments.tuning): shared outer loop Kp = J_eff w^2, Kd = 2 zeta J_eff w,",
        "# zeta = 0.7, w = largest frequency with phase margin >= 30 deg and gain margin >= 2 on the",
        f"# frictionless discrete model (T = {s.design_period * 1e3:g} ms, delay {s.delay} period(s)) at the start",
        (f"# configuration; {names[s.joint]}: J_eff = {o.inertia:.4g} kg m^2, w = {o.omega:.4g} rad/s, "
         f"PM {o.phase_margin_deg:.1f} deg, GM {o.gain_margin:.2f}."),
        ("# Each integral gain = 75 % of its own instability limit: sweep of "
         f"{tuning.budget} trials + 1 verification on the same {e.test_duration:.4g} s"),
        f"# of the test motion, control period {s.period * 1e3:g} ms"
        + (f"; {joints} share one dimensionless sweep (Ki = g Kp_j / T, K_int = g / T)." if len(e.joints) > 1 else "."),
        "# Unstable if, on any joint under test: a non-finite command; the error the controller sees > 5x the",
        "# motion's amplitude; the command at the effort limit on >= 1 % of samples; or STRUCTURAL OSCILLATION:",
        f"# over the second half ({window:.4g} s) its {output} reverses direction (hysteresis 3 encoder counts:",
        (f"# {h}) >= max({OSC_MIN_REVERSALS}, {OSC_FACTOR:g}x as often as the motion, {s.frequency:.3g} Hz) = "
         f"{oscillation_threshold(s, e.test_duration):.3g} times."),
        "# (If 75 % of the limit is unstable, it becomes the limit and 75 % of it is verified, <= 4 times.)",
        "# Select the controller with controller.<joint>: "
        + ", ".join(c.name + (f" ({c.law}, {c.outer} outer)" if c.law == "torque" else
                              f" ({c.law}{', ' + ', '.join(f'{k} = {v:g}' for k, v in c.fixed) if c.fixed else ''})"
                              if c.name != c.law else "")
                    for c in e.candidates) + ".",
    ]
    own = {n: sec for n, sec in sections(e).items() if sec != MAIN_SECTION}
    if own:
        lines.append("# Node sections: joint_controller (" + ", ".join(
            n for n, sec in sections(e).items() if sec == MAIN_SECTION) + "); "
            + "; ".join(f"{sec} ({n}: its own {next(c.gain for c in e.candidates if c.name == n)}, "
                        f"selected)" for n, sec in own.items())
            + " -- each complete; run the node with -r __node:=<section> for another one.")
    lines.append("# Sweep record (value -> verdict); full record in the .sweep.yaml next to this file:")
    for sw in tuning.sweeps:
        lines.append(f"#   {sw.label or sw.law}/{sw.gain}: "
                     + ", ".join(f"{t.gain:.4g} {t.verdict[0].upper()}" for t in sw.trials)
                     + f"  -> limit {sw.limit and f'{sw.limit:.5g}'}, tuned {sw.tuned and f'{sw.tuned:.5g}'}"
                     f", verified {sw.verified}")
    return lines


def write(tuning: Tuning, out: Path) -> tuple[Path, Path]:
    """Write the gains params file ``out`` (header + :func:`params_tree`) and its sweep record next to it; returns
    both paths."""
    import yaml

    from basesense_io.outputs import write_text

    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    text = "\n".join(header(tuning)) + "\n" + yaml.safe_dump(params_tree(tuning), sort_keys=False,
                                                              default_flow_style=None, allow_unicode=True)
    write_text(out, text)
    record = out.with_name(out.name[:-5] + ".sweep.yaml" if out.name.endswith(".yaml") else out.name + ".sweep.yaml")
    write_text(record, f"# Sweep record of {out.name} (not a params file).\n"
                      + yaml.safe_dump(sweep_tree(tuning), sort_keys=False, default_flow_style=None,
                                       allow_unicode=True))
    return out, record


def load_gains(params_file: str, section: str = MAIN_SECTION) -> dict:
    """The ros__parameters of node section ``section`` of a gains params file."""
    import yaml

    return yaml.safe_load(Path(params_file).read_text())[section]["ros__parameters"]


def experiment_of(params_file: str) -> str | None:
    """The experiment a gains file was tuned for (from its .sweep.yaml), if known."""
    import yaml

    p = Path(params_file)
    rec = p.with_name(p.name[:-5] + ".sweep.yaml") if p.name.endswith(".yaml") else None
    if rec is not None and rec.exists():
        return (yaml.safe_load(rec.read_text()) or {}).get("experiment")
    return None
