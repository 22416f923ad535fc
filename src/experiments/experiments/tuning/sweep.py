"""The sweep of one integral gain to 75 % of its instability limit (procedure step 2 in
:mod:`experiments.tuning`): the comparison's set-up, one trial, the sweep and the merge of parts."""
from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from experiments import twin
from experiments.paths import config_root
from experiments.tuning.comparisons import EXPERIMENTS, Candidate, Experiment, motion_frequency
from experiments.tuning.criterion import (DIVERGENCE_FACTOR, OSC_COUNTS, SATURATION_FRACTION, judge,
                                         oscillation, _tracking_error)
from joint_controllers import outer_loop
from joint_controllers.laws import ArmController, Gains, JointConfig
from joint_controllers.trajectories import Setpoint, build


MAX_REVERIFY = 4  # further 75 % steps when the verification trial is unstable


class CachedTrajectory:
    """A trajectory sampled once per time (every trial samples the same k·T in the same order, so the
    circle's inverse kinematics runs once per sweep instead of once per trial)."""

    def __init__(self, trajectory):
        self.trajectory = trajectory
        self.cache: dict[float, Setpoint] = {}

    def sample(self, t: float) -> Setpoint:
        """The setpoint at ``t`` (s), computed once per time and copied out."""
        sp = self.cache.get(t)
        if sp is None:
            sp = self.cache[t] = self.trajectory.sample(t)
        return Setpoint(sp.position.copy(), sp.velocity.copy(), sp.torque.copy())


@dataclass
class Trial:
    """One tuning trial: the swept gain (physical units), verdict and reason, max encoder error and RMS true error
    (deg; torque tracking N·m, see ``unit``), the fraction of samples at the effort limit, and per joint the
    output reversals, their frequency (Hz) and the swept gain."""

    gain: float  # the swept gain of the first joint under test (physical units)
    verdict: str  # "stable" | "unstable"
    reason: str
    max_error_deg: float  # encoder tracking error (torque tracking: N·m, see unit)
    rms_error_deg: float  # true tracking error (torque tracking: τ_des − transmitted, N·m)
    at_limit: float  # fraction of samples with the command at the effort limit
    reversals: dict = field(default_factory=dict)  # joint -> reversals of its output in the window
    osc_hz: dict = field(default_factory=dict)  # joint -> reversals / (2 window)
    gains: dict = field(default_factory=dict)  # joint -> swept gain value
    unit: str = "deg"


@dataclass
class Sweep:
    """One candidate's sweep: law, outer loop, swept gain, every trial, the instability limit and the tuned gain of
    the first joint under test, whether the tuned gain was verified, the candidate's label."""

    law: str
    outer: str
    gain: str
    trials: list[Trial] = field(default_factory=list)
    limit: float | None = None  # first joint under test (the others: scaled, see Setup.per_joint)
    tuned: float | None = None
    verified: bool | None = None
    label: str = ""


@dataclass
class Setup:
    """Simulator, model and the shared outer loop of one comparison at one control period."""

    experiment: Experiment
    sim: object
    model: object
    period: float
    design_period: float
    delay: int
    q0: np.ndarray
    joints: list  # indices of the joints under test
    outer: list  # outer_loop.OuterLoop per joint
    effort_limit: np.ndarray
    resolution: np.ndarray  # encoder rad per count
    amplitude: dict  # joint index -> the motion's amplitude (rad; N·m for torque)
    frequency: float  # Hz, the motion's
    sim_overrides: dict = field(default_factory=dict)
    _motion: object = None

    @property
    def joint(self) -> int:
        """Index of the first joint under test."""
        return self.joints[0]

    def scale(self, cand: Candidate, j: int) -> float:
        """Gain unit of the dimensionless sweep on joint j: 1/T for K_int, Kp_j/T for Ki."""
        if cand.gain == "k_int":
            return 1.0 / self.period
        return self.outer[j].kp / self.period

    def per_joint(self, cand: Candidate, value: float | None) -> dict[int, dict]:
        """Gains of every joint under test when the first one's swept gain is ``value``."""
        out = {}
        for j in self.joints:
            g = dict(cand.fixed)
            if cand.gain and value is not None:
                g[cand.gain] = value * self.scale(cand, j) / self.scale(cand, self.joint)
            out[j] = g
        return out

    def controller(self, law: str, outer: str = "pd", per_joint: dict | None = None, **gains) -> ArmController:
        """Law ``law`` on the joints under test (gains ``per_joint[j]``, or ``gains`` for all), the
        shared PD (+ gravity feed-forward) holding the others."""
        configs = []
        for i, name in enumerate(self.model.joint_names):
            o = self.outer[i]
            if i in self.joints:
                extra = per_joint[i] if per_joint is not None else gains
                g = Gains(kp=o.kp, kd=o.kd, **extra)
                configs.append(JointConfig(law, g, self.period, float(self.effort_limit[i]), outer, name=name))
            else:
                configs.append(JointConfig("pd", Gains(kp=o.kp, kd=o.kd), self.period,
                                           float(self.effort_limit[i]), name=name))
        return ArmController(configs)

    def motion(self):
        """The test motion, built like the node does: about the first encoder sample (cached)."""
        if self._motion is None:
            base = self.sim.reset(self.q0).position
            self._motion = CachedTrajectory(build(self.experiment.motion, base, self.model.joint_names,
                                                  self.model))
        return self._motion

    def hysteresis(self, j: int) -> float:
        """Reversal hysteresis of joint j's output: OSC_COUNTS encoder counts (torque: Kp_j times that)."""
        h = OSC_COUNTS * (self.resolution[j] if self.resolution[j] > 0 else 1e-5)
        return h * self.outer[j].kp if self.experiment.measure == "torque" else h


def _amplitudes(experiment: Experiment, model, q0, joints) -> dict[int, float]:
    """Amplitude of the motion per joint under test: half the range of the desired joint position over
    one period (torque tracking: the torque wave's amplitude)."""
    m = experiment.motion
    if experiment.measure == "torque":
        amp = np.broadcast_to(np.abs(np.asarray(m.amplitude, dtype=float)), (len(joints),))
        return {j: float(a) for j, a in zip(joints, amp)}
    f = motion_frequency(m)
    traj = build(m, q0, model.joint_names, model)
    n = 2000
    ts = np.linspace(0.0, 1.0 / f if f > 0 else experiment.test_duration, n + 1)
    q = np.array([traj.sample(t).position for t in ts])
    return {j: float(0.5 * (q[:, j].max() - q[:, j].min())) for j in joints}


def make_setup(experiment: Experiment, period: float | None = None, design_period: float | None = None,
               sim_params: str | None = None, joint: str | None = None,
               sim_overrides: dict | None = None) -> Setup:
    """The Setup of ``experiment``: the simulator from ``sim_params`` (default the experiment's, config/<robot>.yaml
    unless it names another) with the
    experiment's and the given overrides, the shared outer loop designed at ``design_period`` (default the control
    period) and q0, and the motion's amplitude and frequency; ``joint`` moves a one-joint experiment to another
    joint."""
    from arm_sim.config import offline_config
    from arm_sim.simulator import ArmSimulator

    sim_params = sim_params or str(config_root() / experiment.sim_params)
    overrides = dict(experiment.sim_overrides)
    overrides.update(sim_overrides or {})
    if period is not None:
        overrides["control_period"] = period
    cfg, model = offline_config(sim_params, **overrides)
    if joint is not None and (joint,) != experiment.joints:
        if len(experiment.joints) != 1:
            raise ValueError(f"experiment {experiment.name} moves {list(experiment.joints)}; --joint is for "
                             "one-joint experiments")
        m = experiment.motion
        experiment = replace(experiment, joints=(joint,), motion=replace(m, joints=(joint,)),
                             description=experiment.description + f" (on {joint})")
    period = cfg.control_period
    design_period = design_period or period
    q0 = np.asarray(cfg.initial_positions, dtype=float)
    lag = float(np.max(cfg.valve.time_constant)) if cfg.valve is not None else 0.0
    outer = [outer_loop.design(outer_loop.effective_inertia(model, q0, i), design_period, cfg.command_delay, lag)
             for i in range(len(model.joint_names))]
    joints = [model.joint_names.index(j) for j in experiment.joints]
    return Setup(experiment, ArmSimulator(cfg), model, period, design_period, cfg.command_delay, q0, joints,
                 outer, np.asarray(cfg.effort_limit, dtype=float), np.asarray(cfg.encoder_resolution, dtype=float),
                 _amplitudes(experiment, model, q0, joints), motion_frequency(experiment.motion), overrides)


def trial(setup: Setup, cand: Candidate, value: float | None, duration: float) -> Trial:
    """One closed-loop run with the swept gain of the first joint under test at ``value``."""
    per_joint = setup.per_joint(cand, value)
    ctrl = setup.controller(cand.law, cand.outer, per_joint)
    joints, torque = setup.joints, setup.experiment.measure == "torque"
    bounds = {j: DIVERGENCE_FACTOR * setup.amplitude[j] for j in joints}
    counts = {j: 0 for j in joints}
    max_sat = SATURATION_FRACTION * duration / setup.period

    def abort(k, sample, outs):  # stop as soon as the verdict cannot change
        for j in joints:
            counts[j] += abs(outs[j].command) >= setup.effort_limit[j] * (1 - 1e-9)
            if counts[j] > max_sat + 1 or (not torque and abs(outs[j].error) > 2 * bounds[j]):
                return True
        return False

    rec = twin.run(setup.sim, setup.model, ctrl, setup.motion(), duration, q0=setup.q0, abort=abort)
    verdict, reason = judge(setup, rec, duration)
    if verdict == "stable" and rec.t.size < round(duration / setup.period):
        verdict, reason = "unstable", "aborted early (diverging)"
    j = setup.joint
    frac = max(float(np.mean(np.abs(rec.command[:, i]) >= setup.effort_limit[i] * (1 - 1e-9))) for i in joints)
    names = setup.model.joint_names
    if torque:
        e_seen = np.abs(_tracking_error(setup, rec, j))
        e_true = rec.tau_des[:, j] - rec.transmitted[:, j]
        mx, rms, unit = float(np.nanmax(e_seen)), float(np.sqrt(np.mean(e_true**2))), "N·m"
    else:
        mx = max(float(np.degrees(np.max(np.abs(rec.qd[:, i] - rec.q[:, i])))) for i in joints)
        rms, unit = max(rec.stats_deg(i)[0] for i in joints), "deg"
    osc = oscillation(setup, rec, duration) if rec.t.size and rec.t[-1] >= duration / 2 else {}
    return Trial(float(value) if value is not None else math.nan, verdict, reason, mx, rms, frac,
                 {names[i]: v[0] for i, v in osc.items()}, {names[i]: round(v[1], 4) for i, v in osc.items()},
                 {names[i]: g.get(cand.gain, math.nan) for i, g in per_joint.items()} if cand.gain else {}, unit)


def natural_scale(setup: Setup, cand: Candidate) -> float:
    """Gain unit of the dimensionless sweep (first joint under test): 1/T for K_int, Kp/T for Ki."""
    return setup.scale(cand, setup.joint)


def sweep(setup: Setup, cand: Candidate, budget: int = 12, duration: float | None = None,
          progress=None) -> Sweep:
    """75 % of the instability limit of ``cand.gain`` (module docstring, step 2)."""
    duration = duration or setup.experiment.test_duration
    result = Sweep(cand.law, cand.outer, cand.gain, label=cand.name)
    scale = natural_scale(setup, cand)
    stable, unstable = None, None
    g = 0.01
    for k in range(budget):
        if stable is not None and unstable is not None:
            g = math.sqrt(stable * unstable)
        t = trial(setup, cand, g * scale, duration)
        result.trials.append(t)
        if progress:
            progress(f"{cand.name}/{cand.gain} trial {k + 1}/{budget}: {t.gain:.6g} -> {t.verdict}"
                     f"{' (' + t.reason + ')' if t.reason else ''}, max err {t.max_error_deg:.4g} {t.unit}, "
                     f"reversals {t.reversals}")
        if t.verdict == "stable":
            stable = g if stable is None else max(stable, g)
            if unstable is None:
                g *= 4.0
        else:
            unstable = g if unstable is None else min(unstable, g)
            if stable is None:
                g /= 4.0
    if unstable is None:
        if progress:
            progress(f"{cand.name}/{cand.gain}: no instability found up to {stable * scale:.6g}")
        return result
    result.limit = unstable * scale
    for k in range(1 + MAX_REVERIFY):
        if k:  # the last tuned value was unstable: it is the lowest unstable value found
            result.limit = result.tuned
        result.tuned = 0.75 * result.limit
        t = trial(setup, cand, result.tuned, duration)
        result.trials.append(t)
        result.verified = t.verdict == "stable"
        if progress:
            progress(f"{cand.name}/{cand.gain}: limit {result.limit:.6g}, tuned 75 % = {result.tuned:.6g} -> "
                     f"{t.verdict}{' (' + t.reason + ')' if t.reason else ''} (verification trial {k + 1})")
        if result.verified:
            break
    return result


@dataclass
class Tuning:
    """A complete tuning: its Setup, the sweeps of the swept candidates, the budget and the command line that ran it."""

    setup: Setup
    sweeps: list[Sweep]
    budget: int
    command: str


def tune(experiment: Experiment, period=None, design_period=None, budget: int = 12, sim_params=None,
         joint=None, duration=None, progress=None, command: str = "", only=None) -> Tuning:
    """Every swept candidate of ``experiment`` (or those named in ``only``: a part of the tuning, to be
    merged, see :func:`merge`)."""
    setup = make_setup(experiment, period, design_period, sim_params, joint)
    sweeps = [sweep(setup, c, budget, duration, progress) for c in setup.experiment.candidates
              if c.gain and (only is None or c.name in only)]
    return Tuning(setup, sweeps, budget, command)


def merge(records: list[str], command: str = "") -> Tuning:
    """One tuning from the sweep records (.sweep.yaml) of runs of ``--candidates`` parts of the same
    experiment, period, budget and test motion. Each candidate's sweep depends only on its own trials
    (every trial starts from the same reset), so the merged file is the one a single run writes."""
    import yaml

    docs = [yaml.safe_load(Path(r).read_text()) for r in records]
    keys = ("experiment", "control_period", "design_period", "budget_per_controller", "test_duration",
            "sim_overrides", "joints")
    for d, r in zip(docs[1:], records[1:]):
        diff = [k for k in keys if d.get(k) != docs[0].get(k)]
        if diff:
            raise ValueError(f"{r} differs from {records[0]} in {diff}: not parts of one tuning")
    exp = EXPERIMENTS[docs[0]["experiment"]]
    setup = make_setup(exp)  # as the parts ran it, unless they were given --period / --design-period
    if setup.period != docs[0]["control_period"] or setup.design_period != docs[0]["design_period"]:
        setup = make_setup(exp, docs[0]["control_period"], docs[0]["design_period"])
    by_name = {}
    for d, r in zip(docs, records):
        for sw in d["sweeps"]:
            name = sw["label"] or sw["law"]
            if name in by_name:
                raise ValueError(f"candidate {name} is swept in two records ({r})")
            by_name[name] = Sweep(sw["law"], sw["outer"], sw["gain"], [Trial(**t) for t in sw["trials"]],
                                  sw["limit"], sw["tuned"], sw["verified"], sw["label"])
    missing = [c.name for c in exp.candidates if c.gain and c.name not in by_name]
    if missing:
        raise ValueError(f"no sweep of {missing} in {records}")
    sweeps = [by_name[c.name] for c in exp.candidates if c.gain]
    return Tuning(setup, sweeps, int(docs[0]["budget_per_controller"]) - 1, command)
