"""Acceptance of the controllers' safety supervisor under the fault injector's scenarios (issue 11), offline:
the lockstep twin of arm_sim + fault_injector + ft_estimator + joint_controller
(:func:`experiments.twin.run` on :class:`experiments.fault_campaign.FaultySim`, the supervisor at the node's
parameter values, ft_estimator's plausibility at its defaults); tests/fault_injection/test_lockstep_twin.py shows the DDS run with the injector sends the
twin's commands bit for bit.

Robot and task: the PUMA base-sensor torque loop of puma-fine-triangle (joint 1, its committed gains), the
fault from 0.5 s. Stated bounds for this task:

* detection: a fault visible at the edge (a dropped, re-stamped or NaN wrench: no estimate for the sample)
  within 3 control periods of its first sample; a limit cycle at the effort limit within 0.5 s of its first
  saturated sample;
* no joint's effort at its limit for longer than 0.2 s after the fault ends;
* position excursion: |θ_d − θ| (or, once stopped, |θ − θ at the stop|) of every joint below 1 deg --
  the fine-motion triangle spans 0.2 deg; 1 deg is 10 mm at the PUMA's 0.6 m reach -- and below 2 deg in
  the limit cycle, which drives joint 1 at full effort (±97.6 N·m) until it is caught;
* plausible-looking faults (offset, drift, frozen reading): 2 s after the fault ends the error RMS is within
  2x the fault-free run's over the same window, or the loop is stopped with its reason, with the default
  configuration: ft_estimator's plausibility rejects the offset's step and the drift's or the frozen reading's
  end (an invalid estimate: degraded at once), and the degraded loop, whose fallback (PD, joint 1 stuck in its
  friction) cannot hold the torque loop's accuracy, stops on ``supervisor.degraded_tracking`` (2x the largest
  error it had while running).

And the Titan II joint 3 torque loop with the PD outer loop (titan-triangle-1.5's torque_pd): a dropout
caught within 3 periods, degraded; the offset does not latch anything; a fault adds at most 0.5 deg to the
fault-free run's largest error of any joint (2.4-2.6 deg, at the start of the motion).
"""
from __future__ import annotations

import math
import tempfile
from pathlib import Path

import numpy as np
import pytest

from experiments.paths import config_root

pytestmark = pytest.mark.slow

ONSET = 0.5  # s
AFTER = 2.5  # s simulated after the fault ends
EXCURSION = math.radians(1.0)
EXCURSION_CYCLE = math.radians(2.0)  # a bang-bang cycle drives joint 1 at full effort until it is caught


def _setup(name="puma-fine-triangle", controller="torque"):
    from arm_sim.config import offline_config
    from experiments.catalog import CATALOG
    from experiments.plan import write_params
    from joint_controllers.config import offline_values

    plan = CATALOG[name].plan(controller, CATALOG[name].robot, 1, config_root())
    with tempfile.TemporaryDirectory() as tmp:
        files = write_params(Path(tmp), plan)
        cfg, model = offline_config(str(files["arm_sim"]))
        values, _ = offline_values(str(files["joint_controller"]))
    return cfg, model, values


def run(faults, duration, overrides=None, gain_fault=None, name="puma-fine-triangle", controller="torque",
        plausible=True):
    """The twin with ``faults`` (fault_injection scenario entries); ``gain_fault`` = (t, joint, k_int factor)
    raises a torque loop's gain mid-run; ``plausible``: ft_estimator's plausibility at its defaults, as the
    DDS graph runs it. Returns (record, injector steps, period, effort limits)."""
    from arm_sim.simulator import ArmSimulator
    from experiments import twin
    from experiments.fault_campaign import FaultySim
    from fault_injection import FaultInjector, scenario_from_dict
    from joint_controllers.config import joint_configs, supervisor, trajectory_spec
    from joint_controllers.laws import ArmController, with_gains
    from joint_controllers.trajectories import build

    cfg, model, values = _setup(name, controller)
    values = {**values, **(overrides or {})}
    sim = FaultySim(ArmSimulator(cfg), FaultInjector(scenario_from_dict({"seed": 0, "faults": faults})))
    traj = build(trajectory_spec(values), sim.sim.reset(cfg.initial_positions).position, model.joint_names, model)
    ctl = ArmController(joint_configs(values, model))
    abort = None
    if gain_fault is not None:
        at, j, factor = gain_fault
        c0 = ctl.configs[j]

        def abort(k, sample, outs):
            if k == int(round(at / cfg.control_period)) - 1:  # from the sample at ``at`` on
                ctl.configure(j, with_gains(c0, k_int=c0.gains.k_int * factor))
            return False
    check = None
    if plausible:  # ft_estimator's plausibility at its defaults, as its node applies it
        from ft_estimator.plausibility import Plausibility, plausibility_config, plausibility_params

        check = Plausibility(model, plausibility_config({p.name: p.default for p in plausibility_params(model)}))
    rec = twin.run(sim, model, ctl, traj, duration, gravity_ff=bool(values["gravity_feedforward"]),
                   supervisor=supervisor(values, model), abort=abort, plausibility=check)
    return rec, list(sim.steps), cfg.control_period, np.array(values["effort_limits"])


def longest_at_limit(rec, limits, since: float) -> float:
    """s: the longest run of samples with any joint's command at its effort limit, from time ``since``."""
    t = rec.t - rec.t[0]
    at = np.any(np.abs(rec.command) >= limits * (1 - 1e-9), axis=1) & (t >= since)
    best = cur = 0
    for x in at:
        cur = cur + 1 if x else 0
        best = max(best, cur)
    return best * (t[1] - t[0])


def excursion(rec) -> float:
    """rad: the largest |θ_d − θ| of any joint while not stopped, |θ − θ at the stop| after."""
    stopped = np.flatnonzero(rec.state == "stopped")
    k = stopped[0] if stopped.size else len(rec.t)
    e = np.max(np.abs(rec.qd[:k] - rec.q_true[:k])) if k else 0.0
    if stopped.size:
        e = max(e, float(np.max(np.abs(rec.q_true[k:] - rec.q_true[k]))))
    return float(e)


def assert_fallback_stop(rec) -> None:
    """A degraded PUMA fine-motion loop stops when its fallback law (PD, no friction compensation: joint 1 sticks)
    cannot hold the accuracy the torque loop had (supervisor.degraded_tracking, 2x its largest error while
    running): the stop, if any, is that one, with its reason."""
    if rec.state[-1] == "stopped":
        states = [d[2] for d in rec.detections]
        assert states[:2] == ["degraded", "stopped"] and rec.detections[1][1] == "tracking", rec.detections


def onset_index(steps) -> int:
    return next(k for k, s in enumerate(steps) if s.active)


@pytest.fixture(scope="module")
def fault_free():
    rec, _, T, _ = run([], ONSET + 1.0 + AFTER)
    assert not rec.detections, f"no false stop: {rec.detections}"
    return rec


EDGE = {
    "dropout": {"class": "dropout", "duration": 0.5},
    "nan": {"class": "nan", "duration": 0.1, "axis": ["force.z", "torque.z"]},
    "stale_stamp": {"class": "stale_stamp", "duration": 0.5, "size": 0.1},
    "duplicate_stamp": {"class": "duplicate_stamp", "duration": 0.5},
}


@pytest.mark.parametrize("key", list(EDGE))
def test_edge_faults_are_detected_within_3_periods_and_end_degraded(key):
    fault = {**EDGE[key], "onset": ONSET}
    end = ONSET + fault["duration"]
    rec, steps, T, limits = run([fault], end + 1.0)
    k0 = onset_index(steps)
    (t_det, trigger, state), *_ = rec.detections
    latency = int(round((t_det - rec.t[k0]) / T))
    print(f"\n{key}: detected {latency} periods after onset ({trigger} -> {state}), final {rec.state[-1]}, "
          f"max at-limit run after {longest_at_limit(rec, limits, end):.3f} s, excursion "
          f"{math.degrees(excursion(rec)):.3f} deg")
    assert trigger == "estimate" and state == "degraded" and 0 <= latency <= 3
    assert rec.state[-1] in ("degraded", "stopped"), "latched: the fault never clears by itself"
    assert_fallback_stop(rec)
    assert longest_at_limit(rec, limits, end) <= 0.2
    assert excursion(rec) <= EXCURSION


PLAUSIBLE = {
    "offset": {"class": "offset", "duration": 1.0, "axis": "torque.z", "size": 50.0},
    "drift": {"class": "drift", "duration": 1.0, "axis": "torque.z", "size": 50.0},
    "stuck": {"class": "stuck", "duration": 1.0},
}


@pytest.mark.parametrize("key", list(PLAUSIBLE))
def test_plausible_faults_never_latch_a_limit_cycle(key, fault_free):
    fault = {**PLAUSIBLE[key], "onset": ONSET}
    end = ONSET + fault["duration"]
    rec, steps, T, limits = run([fault], end + AFTER)  # the default configuration
    t = rec.t - rec.t[0]
    late = t >= end + 2.0
    rms = float(np.sqrt(np.mean(rec.error[late, 0] ** 2)))
    rms0 = float(np.sqrt(np.mean(fault_free.error[late[:fault_free.t.size], 0] ** 2)))
    final = rec.state[-1]
    reason = [d for d in rec.detections]
    print(f"\n{key}: final {final} {reason}, late RMS {math.degrees(rms):.4f} deg = {rms / rms0:.2f}x fault-free, "
          f"max at-limit run after {longest_at_limit(rec, limits, end):.3f} s, excursion "
          f"{math.degrees(excursion(rec)):.3f} deg")
    assert rms <= 2 * rms0 or (final == "stopped" and rec.detections)
    stopped = np.flatnonzero(rec.state == "stopped")
    assert final != "stopped" or t[stopped[0]] <= end + 2.0, "stopped within 2 s after the fault ends"
    assert longest_at_limit(rec, limits, end) <= 0.2
    assert excursion(rec) <= EXCURSION


def test_a_limit_cycle_at_the_effort_limit_is_caught_within_half_a_second():
    """A torque-loop gain raised 10x at 0.5 s (a mis-set K_int) drives joint 1 into a bang-bang cycle between
    its effort limits; the detector degrades to the outer loop, which ends it."""
    # without ft_estimator's plausibility, to isolate the detector: with it the cycle's base wrench leaves the
    # model envelope and the estimate is marked invalid 0.016 s after the first saturated sample (degraded then)
    rec, _, T, limits = run([], ONSET + 2.0, gain_fault=(ONSET, 0, 10.0), plausible=False)
    t = rec.t - rec.t[0]
    sat = np.abs(rec.command[:, 0]) >= limits[0] * (1 - 1e-9)
    first = t[np.flatnonzero(sat)[0]]
    (t_det, trigger, state), *_ = rec.detections
    print(f"\nlimit cycle: first saturated at {first:.3f} s, detected {t_det - rec.t[0] - first:.3f} s later "
          f"({trigger} -> {state}); at-limit run after detection "
          f"{longest_at_limit(rec, limits, t_det - rec.t[0]):.3f} s, excursion {math.degrees(excursion(rec)):.3f} deg")
    assert first >= ONSET and trigger == "saturation" and state == "degraded"
    assert t_det - rec.t[0] - first <= 0.5
    assert rec.state[-1] in ("degraded", "stopped") and longest_at_limit(rec, limits, t_det - rec.t[0]) <= 0.2
    assert_fallback_stop(rec)
    assert excursion(rec) <= EXCURSION_CYCLE


def test_an_out_of_range_wrench_is_detected_within_3_periods():
    """Mz reads 1e6 N·m for 1 s: ft_estimator's plausibility (its defaults) marks those estimates invalid, the
    supervisor degrades on the second one."""
    fault = {"class": "out_of_range", "onset": ONSET, "duration": 1.0, "axis": "torque.z", "size": 1e6}
    end = ONSET + 1.0
    rec, steps, T, limits = run([fault], end + 1.0, plausible=True)
    (t_det, trigger, state), *_ = rec.detections
    latency = int(round((t_det - rec.t[onset_index(steps)]) / T))
    print(f"\nout_of_range: detected {latency} periods after onset ({trigger} -> {state}), final {rec.state[-1]}, "
          f"excursion {math.degrees(excursion(rec)):.3f} deg")
    assert trigger == "estimate" and state == "degraded" and 0 <= latency <= 3
    assert rec.state[-1] in ("degraded", "stopped")
    assert_fallback_stop(rec)
    assert longest_at_limit(rec, limits, end) <= 0.2
    assert excursion(rec) <= EXCURSION


TITAN = ("titan-triangle-1.5", "torque_pd")
TITAN_MARGIN = math.radians(0.5)  # what a fault may add to the fault-free run's largest error (2.3 deg: the start)


@pytest.fixture(scope="module")
def titan_free():
    rec, _, _, _ = run([], ONSET + 1.0 + AFTER, name=TITAN[0], controller=TITAN[1])
    assert not rec.detections, f"no false stop: {rec.detections}"
    return rec


def free_excursion(free, n: int) -> float:
    return float(np.max(np.abs(free.qd[:n] - free.q_true[:n])))


def test_titan_torque_pd_dropout_degrades_within_3_periods(titan_free):
    """The Titan II joint 3 base-sensor torque loop with the PD outer loop (titan-triangle-1.5's torque_pd): a
    0.5 s wrench dropout is caught one period in, the loop goes on degraded on its PD outer loop."""
    fault = {"class": "dropout", "onset": ONSET, "duration": 0.5}
    end = ONSET + 0.5
    rec, steps, T, limits = run([fault], end + 1.0, name=TITAN[0], controller=TITAN[1])
    (t_det, trigger, state), *_ = rec.detections
    latency = int(round((t_det - rec.t[onset_index(steps)]) / T))
    base = free_excursion(titan_free, rec.t.size)
    print(f"\ntitan dropout: detected {latency} periods after onset ({trigger} -> {state}), excursion "
          f"{math.degrees(excursion(rec)):.3f} deg (fault-free {math.degrees(base):.3f})")
    assert trigger == "estimate" and state == "degraded" and 0 <= latency <= 3 and rec.state[-1] == "degraded"
    assert longest_at_limit(rec, limits, end) <= 0.2
    assert excursion(rec) <= base + TITAN_MARGIN


def test_titan_torque_pd_offset_comes_back(titan_free):
    """+50 N·m on Mz for 1 s (joint 3's axis is horizontal: a plausible-looking fault it barely sees): 2 s after
    it ends the error RMS is within 2x the fault-free run's, with the default supervisor (no tracking bound)."""
    fault = {"class": "offset", "onset": ONSET, "duration": 1.0, "axis": "torque.z", "size": 50.0}
    end = ONSET + 1.0
    rec, _, T, limits = run([fault], end + AFTER, name=TITAN[0], controller=TITAN[1])
    t = rec.t - rec.t[0]
    late = t >= end + 2.0
    rms = float(np.sqrt(np.mean(rec.error[late, 2] ** 2)))
    rms0 = float(np.sqrt(np.mean(titan_free.error[late, 2] ** 2)))
    base = free_excursion(titan_free, rec.t.size)
    print(f"\ntitan offset: final {rec.state[-1]} {rec.detections}, late RMS {rms / rms0:.2f}x fault-free, "
          f"excursion {math.degrees(excursion(rec)):.3f} deg (fault-free {math.degrees(base):.3f})")
    assert rms <= 2 * rms0 or (rec.state[-1] == "stopped" and rec.detections)
    assert longest_at_limit(rec, limits, end) <= 0.2
    assert excursion(rec) <= base + TITAN_MARGIN
