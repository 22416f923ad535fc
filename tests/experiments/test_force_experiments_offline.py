"""The three force experiments of thesis ch. 3 on the offline harness, with the committed gains.

Fast: the gains file follows the tuning rule. Slow (``-m slow``): the targets, measured by the same
functions ``python -m experiments.force_report`` uses. A target the honest run does not reach
is marked xfail(strict) with the measured number, so it is visible and a change that reaches it is
noticed.
"""
import math

import numpy as np
import pytest

from experiments import force_bench as fx
from experiments import force_tuning
from experiments.force_report import GAINS_FILE
from force_control.cycle import THESIS_POLE
from support.shared_runs import Run

GAINS = force_tuning.load(GAINS_FILE)
XFAIL_RESOLUTION = ("measured 1-2 N with the committed gains (thesis simulation: 0.1 N): with true stiction and "
                    "the Stribeck drop every breakaway slips the contact by 0.3-0.5 N before the 8 ms loop (2-period "
                    "delay) reacts, so steps below ~1 N land at random within that band")


def _sweeps():
    import yaml

    with open(GAINS_FILE) as f:
        return yaml.safe_load(f)["force_control"]


def test_gains_file_follows_the_rule():
    doc = _sweeps()
    for law, sw in doc["sweeps"].items():
        assert sw["tuned"] == pytest.approx(0.75 * sw["limit"]), law
        assert sw["verified"] is True, law
        verdicts = {g: v for g, v, _ in sw["trials"][:-1]}
        assert verdicts[sw["limit"]] == "unstable", law
        assert all(v == "stable" for g, v in verdicts.items() if g < sw["limit"] and g <= sw["highest_stable"]), law
        assert len(sw["trials"]) == sw["budget"] + 1, law  # the same budget for every law
    g = doc["gains"]
    assert g["integral"]["k_int"] == doc["sweeps"]["integral"]["tuned"]
    assert g["pole"]["pole"] == THESIS_POLE
    assert g["explicit"]["blend"] == g["explicit"]["pole"] == THESIS_POLE
    assert g["implicit_pd"]["kp"] == g["implicit_torque"]["kp"]  # one shared outer loop


def test_gains_rules_reproduce():
    bench = fx.Bench(fx.ForceSetup())
    try:
        o = bench.outer[0]
        assert GAINS["implicit_pd"]["kp"] == pytest.approx(o.kp, rel=1e-3)
        assert GAINS["implicit_pd"]["kd"] == pytest.approx(o.kd, rel=1e-3)
        assert GAINS["damping"]["damping"] == pytest.approx(force_tuning.damping_rule(bench), rel=1e-9)
    finally:
        bench.close()


# ---------------------------------------------------------------------------------- slow
def _coupled() -> fx.ForceSetup:
    """The base sensor's Mz channel 10 % low."""
    coupling = np.eye(6)
    coupling[5, 5] = 0.9
    return fx.ForceSetup(extra=(("sensor.coupling", coupling.ravel().tolist()),))


# every slow run of this file, the longest first: one pool of 2 processes (this machine has 2 cores) for all
RUNS = {
    **{("resolution", name): Run(fx.force_resolution, (name, GAINS[name]), {"signals": ("true",)})
       for name in ("implicit_pd", "implicit_torque")},
    **{("step", name): Run(fx.force_step, (name, GAINS[name])) for name in ("integral", "pole", "explicit")},
    **{("coupled", name): Run(fx.force_step, (name, GAINS[name], _coupled())) for name in ("pole", "explicit")},
}


@pytest.fixture(scope="module")
def runs(shared_runs):
    out = shared_runs.run_all(RUNS)
    for key, r in out.items():
        if isinstance(r, Exception):
            raise r
    return out


@pytest.fixture(scope="module")
def steps(runs):
    return {name: r for (kind, name), r in runs.items() if kind == "step"}


@pytest.mark.slow
def test_pure_integral_oscillates_like_fig_3_7(steps):
    m = steps["integral"]["metrics"]
    assert not steps["integral"]["aborted"]
    assert m["oscillates"] and m["overshoot_pct"] > 50.0


@pytest.mark.slow
def test_dominant_pole_step_overshoot_under_10_percent_and_no_sustained_oscillation(steps):
    r = steps["pole"]
    assert not r["aborted"]
    m = r["metrics"]
    assert m["overshoot_pct"] < 10.0
    assert not m["oscillates"]
    assert abs(m["steady_state_error_pct"]) < 1.0
    # rise time of the 1.43 rad/s pole: 10-90 % of a first-order lag is ln 9 / a = 1.54 s
    assert 0.5 * math.log(9) / 1.43 < m["rise_time"] < 2.0 * math.log(9) / 1.43


@pytest.mark.slow
def test_explicit_force_control_steady_state_error_under_1_percent(steps):
    r = steps["explicit"]
    assert not r["aborted"]  # stable against the 50 kN/m surface for the whole run
    assert abs(r["metrics"]["steady_state_error_pct"]) < 1.0
    assert r["metrics"]["overshoot_pct"] < 10.0
    # the base-sensor estimate it closes on agrees with the true force
    assert abs(r["metrics_measured"]["steady_state_error_pct"] - r["metrics"]["steady_state_error_pct"]) < 0.3


@pytest.mark.slow
def test_explicit_control_is_immune_to_a_torque_estimate_error(runs):
    """The base sensor's Mz channel 10 % low: torque control pushes ~11 % too hard, explicit control
    still regulates the contact force (its DC feedback is the six-axis contact estimate)."""
    pole, explicit = runs[("coupled", "pole")], runs[("coupled", "explicit")]
    assert pole["metrics"]["steady_state_error_pct"] > 5.0
    assert abs(explicit["metrics"]["steady_state_error_pct"]) < 1.0


@pytest.fixture(scope="module")
def resolutions(runs):
    """The two laws' staircases (side by side in the pool)."""
    return {name: r for (kind, name), r in runs.items() if kind == "resolution"}


@pytest.mark.slow
def test_torque_feedback_resolution_at_least_10x_finer_than_pd(resolutions):
    pd = resolutions["implicit_pd"]["true"]["resolution"]
    tf = resolutions["implicit_torque"]["true"]["resolution"]
    assert math.isfinite(tf)
    assert 10 * tf <= pd


@pytest.mark.slow
@pytest.mark.xfail(strict=True, reason=XFAIL_RESOLUTION)
def test_torque_feedback_resolution_at_most_0_1_newton(resolutions):
    assert resolutions["implicit_torque"]["true"]["resolution"] <= 0.1
