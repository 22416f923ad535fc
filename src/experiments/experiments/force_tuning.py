"""Fair, automated tuning of the force laws (one documented rule for every law), offline, no ROS.

The rule, the same for every law:

1. Gains that are not integral gains come from documented rules, never from a search on the result:
   - the implicit laws' Kp, Kd: the shared outer loop of :mod:`joint_controllers.outer_loop`
     (largest bandwidth with 30 deg phase margin and gain margin 2 on the discrete frictionless
     loop; zeta = 0.7), the same for PD with and without the torque loop;
   - the damping law's D (eq 3.7): damping ratio zeta = 0.7 of the contact mode with D alone,
     D = 2·zeta·sqrt(k_c·J_eff), k_c = r²·K_env (the surface stiffness at the joint, r the lever),
     J_eff = M_11(q0) + rotor inertia;
   - the dominant pole a = 1.43 rad/s (thesis ch. 3.4.3), for the pole law and the explicit law;
   - the explicit law's blend frequency omega_b = a: the loop answers to the measured contact force
     on the time scale of the commanded response and to the joint torque above it.
2. Each law's integral gain (K_int of the torque loops, in 1/s; the explicit law's is its own) is
   set at 75 % of its instability limit, found by a sweep with the procedure of :mod:`experiments.tuning`
   (the position controllers', so every controller of the project is tuned alike; :func:`sweep` here),
   with the same budget for every law: start at the dimensionless gain g·T = 0.01, multiply by 4 until a
   trial is unstable (divide by 4 while the first is), then bisect geometrically between the highest
   stable and the lowest unstable value for the rest of the ``BUDGET`` trials; limit = the lowest
   unstable value, tuned = 0.75·limit, and one more trial verifies the tuned value is stable.
3. A trial (:class:`~force_control.schedules.TrialSchedule`) is 0 -> 10 N at 0.1 s, a
   sine 10 ± 5 N at 0.5 Hz from 2 s to 5 s (the joint keeps sliding: the torque loop's instability
   only grows while the joint moves, a stuck joint opens the loop), then 5 N at 5 s and 15 N at 6 s,
   ending at 7 s, from rest touching the surface (the set-up of
   :mod:`experiments.force_bench`). It is *unstable* if (a) a command is not finite,
   (b) the joint-1 command is at the effort limit on >= 1 % of the samples (the torque loop's
   instability grows at the sample rate and ends in saturation), or (c) it diverges: the contact
   force exceeds 75 N (5 × the largest level) or the joint runs away more than 0.02 rad from q0
   (3 mm at the tool: it left the surface). Anything else, including a bouncing, hunting or slow
   response, is stable (the thesis calls Fig 3.7 "stable"): the sweep finds the *stability* limit,
   the experiments measure performance.

A stick-slip system is not guaranteed to be monotone in the gain; the record keeps every trial so a
non-monotone case is visible. Gains and records go to ``config/controllers/puma550_force.yaml``.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from force_control.schedules import TrialSchedule
from experiments.force_bench import Bench, ForceSetup, divergence, run
from force_control.cycle import THESIS_POLE

BUDGET = 12  # sweep trials per integral gain (+1 verification), as experiments.tuning
START = 0.01  # dimensionless g·T of the first trial
FRACTION = 0.75
ZETA = 0.7
TRIAL = TrialSchedule()
TRIAL_DURATION = TRIAL.duration
TRIAL_FORCE_MAX = 75.0


@dataclass
class Sweep:
    """The record of one integral-gain sweep (module docstring, item 2): law, swept gain, the fixed gains, the gain
    unit of the dimensionless sweep (1/T, 1/s), every trial (gain, stable, reason), the lowest unstable gain, the
    highest stable one, the tuned gain (0.75·limit) and its verification."""

    law: str
    gain: str
    fixed: dict
    scale: float  # 1/s per unit of the dimensionless gain (1/T)
    trials: list[tuple[float, bool, str]] = field(default_factory=list)  # (gain, stable, reason)
    limit: float = math.nan  # the lowest unstable gain
    highest_stable: float = math.nan
    tuned: float = math.nan
    verified: bool | None = None

    def as_dict(self) -> dict:
        """The record as plain values for the gains file."""
        return {"law": self.law, "gain": self.gain, "fixed": self.fixed, "start": START * self.scale,
                "budget": BUDGET, "limit": self.limit, "highest_stable": self.highest_stable,
                "tuned": self.tuned, "fraction": FRACTION, "verified": self.verified,
                "trials": [[float(g), "stable" if s else "unstable", r] for g, s, r in self.trials]}


def trial(bench: Bench, law: str, gains: dict) -> tuple[bool, str]:
    """Verdict of one trial (module docstring, item 3); stops as soon as it cannot change."""
    steps = int(round(TRIAL_DURATION / bench.period))
    max_sat = 0.01 * steps
    limit = float(bench.effort[bench.setup.joint]) * (1 - 1e-9)
    diverging = divergence(bench, TRIAL_FORCE_MAX)
    count = {"sat": 0}

    def abort(k, f_true, command, dq):
        count["sat"] += abs(command) >= limit
        if count["sat"] >= max_sat:
            return "command at the effort limit on >= 1 % of samples"
        why = diverging(k, f_true, 0.0, dq)
        return f"diverged ({why})" if why else ""

    r = run(bench, bench.cycle(law, gains), TRIAL, TRIAL_DURATION, abort=abort)
    return (not r.aborted), r.aborted


def sweep(bench: Bench, law: str, gain: str, fixed: dict, budget: int = BUDGET, log=None) -> Sweep:
    """75 % of the instability limit of ``gain`` (module docstring, item 2)."""
    scale = 1.0 / bench.period
    rec = Sweep(law, gain, dict(fixed), scale)
    stable = unstable = None
    g = START
    for k in range(budget):
        if stable is not None and unstable is not None:
            g = math.sqrt(stable * unstable)
        ok, why = trial(bench, law, {**fixed, gain: g * scale})
        rec.trials.append((g * scale, ok, why))
        if log:
            log(f"  {law} {gain} trial {k + 1}/{budget}: {g * scale:.6g} -> {'stable' if ok else 'unstable: ' + why}")
        if ok:
            stable = g if stable is None else max(stable, g)
            if unstable is None:
                g *= 4.0
        else:
            unstable = g if unstable is None else min(unstable, g)
            if stable is None:
                g /= 4.0
    if unstable is None:
        raise RuntimeError(f"{law}: no instability of {gain} found up to {stable * scale:.6g}")
    rec.limit = unstable * scale
    rec.highest_stable = stable * scale if stable is not None else math.nan
    rec.tuned = FRACTION * rec.limit
    ok, why = trial(bench, law, {**fixed, gain: rec.tuned})
    rec.trials.append((rec.tuned, ok, why))
    rec.verified = ok
    if log:
        log(f"  {law} {gain}: limit {rec.limit:.6g}, tuned {rec.tuned:.6g} -> {'stable' if ok else 'UNSTABLE ' + why}")
    return rec


def damping_rule(bench: Bench, zeta: float = ZETA) -> float:
    """D = 2·zeta·sqrt(r²·K_env·J_eff) (N·m·s/rad)."""
    k_c = bench.geometry.lever**2 * bench.setup.k_env
    return 2.0 * zeta * math.sqrt(k_c * bench.contact_inertia())


def tune(setup: ForceSetup = ForceSetup(), log=print) -> dict:
    """Run every sweep; returns {"gains": {law: {...}}, "sweeps": {law: Sweep.as_dict()}, "rules": ...}."""
    bench = Bench(setup)
    t0 = time.time()
    try:
        o = bench.outer[setup.joint]
        D = damping_rule(bench)
        sweeps = {}
        log("sweep integral")
        sweeps["integral"] = sweep(bench, "integral", "k_int", {}, log=log)
        log("sweep damping")
        sweeps["damping"] = sweep(bench, "damping", "k_int", {"damping": D}, log=log)
        log("sweep pole")
        sweeps["pole"] = sweep(bench, "pole", "k_int", {"pole": THESIS_POLE}, log=log)
        log("sweep explicit")
        sweeps["explicit"] = sweep(bench, "explicit", "k_int", {"blend": THESIS_POLE, "pole": THESIS_POLE}, log=log)
        log("sweep implicit_torque")
        sweeps["implicit_torque"] = sweep(bench, "implicit_torque", "k_int", {}, log=log)
    finally:
        bench.close()
    gains = {
        "integral": {"k_int": sweeps["integral"].tuned},
        "damping": {"k_int": sweeps["damping"].tuned, "damping": D},
        "pole": {"k_int": sweeps["pole"].tuned, "pole": THESIS_POLE},
        "explicit": {"k_int": sweeps["explicit"].tuned, "blend": THESIS_POLE, "pole": THESIS_POLE},
        "implicit_pd": {"kp": o.kp, "kd": o.kd},
        "implicit_torque": {"kp": o.kp, "kd": o.kd, "k_int": sweeps["implicit_torque"].tuned},
    }
    rules = {
        "outer_loop": {"kp": o.kp, "kd": o.kd, "omega": o.omega, "inertia": o.inertia, "zeta": 0.7,
                       "phase_margin_deg": o.phase_margin_deg, "gain_margin": float(o.gain_margin)},
        "damping": {"zeta": ZETA, "lever": bench.geometry.lever, "k_env": setup.k_env,
                    "inertia": bench.contact_inertia(), "D": D},
        "pole": THESIS_POLE,
        "explicit_blend": THESIS_POLE,
        "sweep": {"budget": BUDGET, "start_gT": START, "fraction": FRACTION,
                  "procedure": "x4 from g*T = 0.01 until unstable, then geometric bisection; limit = lowest unstable; "
                               "tuned = 0.75 limit; +1 verification trial",
                  "trial": {"level": TRIAL.level, "sine_amplitude": TRIAL.amplitude, "sine_frequency": TRIAL.frequency,
                            "sine_start": TRIAL.sine_start, "sine_time": TRIAL.sine_time,
                            "then": "level/2 for 1 s, 1.5 level for 1 s"},
                  "trial_duration": TRIAL_DURATION,
                  "unstable_if": "non-finite command, command at the effort limit on >= 1 % of samples, contact "
                                 "force > 75 N, or |q1 - q1(0)| > 0.02 rad"},
    }
    log(f"tuning took {time.time() - t0:.0f} s")
    return {"gains": gains, "sweeps": {k: v.as_dict() for k, v in sweeps.items()}, "rules": rules}


def _plain(x):
    if isinstance(x, dict):
        return {str(k): _plain(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_plain(v) for v in x]
    if isinstance(x, (np.floating, float)):
        x = float(x)
        return x if math.isfinite(x) else str(x)
    if isinstance(x, (np.integer,)):
        return int(x)
    if isinstance(x, np.bool_):
        return bool(x)
    return x


HEADER = """\
# Force-control gains for PUMA 550 joint 1 pressing the eq 3.1 surface (K_env = 50 kN/m,
# b_env = 100 N s/m) from theta = (0, 0, 90 deg, 0, 0), control period 8 ms, one-period command delay.
# GENERATED by experiments.force_tuning.tune (do not edit by hand):
#   python -m experiments.force_report tune
# Rule (see force_tuning.py): every integral gain at 75 % of its instability limit from a sweep of the
# same budget (experiments.tuning's procedure: 12 trials + 1 verification); the other gains from
# documented rules (outer loop: 30 deg / 6 dB margins, zeta 0.7; damping: zeta 0.7 on the contact mode;
# pole a = 1.43 rad/s; explicit blend frequency = a).
# Units: k_int 1/s; damping, kd N m s/rad; kp N m/rad; pole, blend rad/s.
"""


def write(result: dict, path, setup: ForceSetup = ForceSetup()) -> None:
    """Write the gains file: HEADER, then the set-up, the gains per law, the rules and the sweep records of a
    :func:`tune` result, under the key ``force_control``."""
    import yaml

    doc = {"force_control": {
        "setup": {"q0": list(setup.q0), "joint": setup.joint, "frame": setup.frame, "k_env": setup.k_env,
                  "b_env": setup.b_env, "control_period": setup.control_period},
        "gains": result["gains"], "rules": result["rules"], "sweeps": result["sweeps"]}}
    from basesense_io.outputs import atomic_output

    with atomic_output(path, "w") as f:
        f.write(HEADER)
        yaml.safe_dump(_plain(doc), f, sort_keys=False, default_flow_style=None, width=110)


def load(path) -> dict:
    """{law: gains dict} from a file written by :func:`write`."""
    import yaml

    with open(path) as f:
        doc = yaml.safe_load(f)
    return {k: dict(v) for k, v in doc["force_control"]["gains"].items()}
