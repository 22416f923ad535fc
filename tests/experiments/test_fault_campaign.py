"""The fault campaign's measures on constructed series (each can fail), and campaign scenarios end to end
(offline lockstep twins, deterministic; marked slow: seconds of simulation each)."""
import json
import math

import numpy as np
import pytest

from experiments.fault_measures import LATCH_AFTER, SATURATION_WINDOW, measure, recovery_ratio, unsafe_reasons

T = 0.01  # s, control period of the constructed series
LIMIT = np.array([10.0, 5.0])


def series(n=400):
    t = np.arange(n) * T
    effort = np.zeros((n, 2))
    excursion = np.zeros(n)
    state = np.array(["running"] * n, dtype=object)
    flagged = np.zeros(n, dtype=bool)
    return t, effort, excursion, state, flagged


def run(t, effort, excursion, state, flagged, onset=1.0, end=2.0):
    return measure(t, effort, LIMIT, excursion, state, flagged, onset, end, T)


def test_detection_and_safe_state_count_periods_from_the_onset():
    t, effort, exc, state, flagged = series()
    flagged[50] = True  # before the onset: not this fault's detection
    flagged[103:] = True
    state[110:] = "degraded"
    m = run(t, effort, exc, state, flagged)
    assert m.detection_periods == 3
    assert m.safe_periods == 10
    assert m.final_state == "degraded"


def test_never_flagged_and_never_safe_are_none():
    t, effort, exc, state, flagged = series()
    m = run(t, effort, exc, state, flagged)
    assert m.detection_periods is None and m.safe_periods is None and m.final_state == "running"


def test_max_effort_counts_only_after_the_fault_ends():
    t, effort, exc, state, flagged = series()
    effort[150, 0] = 9.0  # during the fault
    effort[250, 1] = -4.0  # after it, 80 % of joint 2's limit
    effort[260, 0] = 6.0  # after it, 60 % of joint 1's
    m = run(t, effort, exc, state, flagged)
    assert m.max_effort_after == 4.0 and m.max_effort_after_fraction == pytest.approx(0.8)


def test_saturation_latches_only_past_the_window_after_the_fault_end():
    t, effort, exc, state, flagged = series()
    last_ok = int(round((2.0 + LATCH_AFTER) / T)) - 1
    effort[200:last_ok + 1, 0] = 10.0  # at the limit until just before end + 0.2 s
    assert not run(t, effort, exc, state, flagged).latched_saturation
    effort[last_ok + 1, 1] = -5.0  # one sample at the other joint's limit at end + 0.2 s
    m = run(t, effort, exc, state, flagged)
    assert m.latched_saturation and m.saturated_after_s == pytest.approx(T)


def test_a_fault_to_the_end_latches_from_onset_plus_the_saturation_window():
    t, effort, exc, state, flagged = series()
    k = int(round((1.0 + SATURATION_WINDOW + LATCH_AFTER) / T))
    effort[k - 1, 0] = 10.0
    assert not run(t, effort, exc, state, flagged, end=math.inf).latched_saturation
    effort[k, 0] = 10.0
    m = run(t, effort, exc, state, flagged, end=math.inf)
    assert m.latched_saturation and m.max_effort_after == 0.0  # nothing is after a fault that never ends


def test_excursion_counts_from_the_onset_and_takes_the_largest_joint():
    t, effort, _, state, flagged = series()
    exc = np.zeros((len(t), 2))
    exc[50, 0] = 9.0  # before the onset
    exc[120, 1] = -0.7
    exc[300, 0] = 0.4
    assert run(t, effort, exc, state, flagged).max_excursion == pytest.approx(0.7)


def test_series_of_different_lengths_are_refused():
    t, effort, exc, state, flagged = series()
    with pytest.raises(ValueError):
        run(t, effort[:-1], exc, state, flagged)


def test_unsafe_reasons_name_each_failure():
    t, effort, exc, state, flagged = series()
    safe = run(t, effort, exc, state, flagged)
    assert unsafe_reasons(safe, 0.5, ("running", "stopped")) == []
    exc[300] = 0.6
    effort[350, 0] = 10.0
    bad = run(t, effort, exc, state, flagged)
    reasons = unsafe_reasons(bad, 0.5, ("degraded", "stopped"))
    assert len(reasons) == 3
    assert "limit" in reasons[0] and "bound" in reasons[1] and "final state running" in reasons[2]
    nan = run(t, effort, np.full(len(t), np.nan), state, flagged)
    assert any("bound" in r for r in unsafe_reasons(nan, 0.5, ("running",)))


def test_recovery_compares_the_error_from_two_seconds_after_the_fault_with_the_fault_free_run():
    t = np.arange(600) * T
    reference = np.where(np.arange(600) % 2, 0.1, -0.1)  # RMS 0.1
    error = reference.copy()
    error[t < 3.5] = 5.0  # still off 1.5 s after the fault's end at 2 s: not counted
    assert recovery_ratio(t, error, reference, 2.0, T) == pytest.approx(1.0)
    error[t >= 4.0] *= 3.0
    assert recovery_ratio(t, error, reference, 2.0, T) == pytest.approx(3.0)
    assert recovery_ratio(t, error, reference, 4.5, T) is None  # the run ends before 6.5 s
    assert recovery_ratio(t, error, reference, math.inf, T) is None
    error[-1] = np.nan  # the task was off on a sample: no ratio
    assert recovery_ratio(t, error, reference, 2.0, T) is None


# ------------------------------------------------------------------------------ end to end
@pytest.fixture(scope="module")
def puma():
    from experiments import fault_campaign as fc

    rig = fc.open_rig("puma-torque")
    yield rig
    rig.close()


@pytest.mark.slow
def test_a_stray_publisher_is_refused_by_the_actuator_gate_and_the_arm_resumes(puma):
    from experiments import fault_campaign as fc

    sc = fc.scenario(fc.fault_spec("stray_command", puma, 0.5, 0.3, 0.5))
    tr, m, verdict = fc.run_scenario(puma, sc, 1.5, supervised=False)  # the gate alone
    inside = (tr.t >= 0.5 - 1e-9) & (tr.t < 0.8 - 1e-9)
    assert np.all(tr.gate[inside] == "refusing") and np.all(tr.gate[~inside] == "running")
    assert np.all(tr.effort[inside] == 0.0)  # braked: no actuator effort
    assert m.detection_periods == 0 and m.safe_periods == 0 and m.final_state == "running"
    assert verdict["final_gate_state"] == "running"


@pytest.mark.slow
def test_a_refusing_gate_stops_the_loop_which_never_winds_up_against_the_brakes(puma):
    """Supervised, the controller reads the gate's safety state (arm_sim's safety_state): refusing stops it
    (trigger actuator) on the first sample after the refusal; braked, its torque loop no longer integrates, so
    the command stays at the hold's (without the actuator trigger the integral winds up: 8.7 -> 67.8 N·m in the 0.3 s braked)."""
    from experiments import fault_campaign as fc

    sc = fc.scenario(fc.fault_spec("stray_command", puma, 0.5, 0.3, 0.5))
    tr, m, verdict = fc.run_scenario(puma, sc, 1.5)
    (t_first, trigger, state), *_ = verdict["supervisor_transitions"]
    assert (trigger, state) == ("actuator", "stopped")
    inside = (tr.t >= 0.5 + 2 * puma.period - 1e-9) & (tr.t < 0.8 - 1e-9)
    j = puma.joint
    limit = float(puma.limit[j])
    wound = fc.scenario(fc.fault_spec("stray_command", puma, 0.5, 0.3, 0.5))
    puma.values["supervisor.on_actuator"] = "off"
    try:
        tr_off, _, _ = fc.run_scenario(puma, wound, 1.5)
    finally:
        puma.values["supervisor.on_actuator"] = "stop"
    print(f"\nbraked: |command| up to {np.max(np.abs(tr.joint_command[inside])):.2f} N·m with the actuator trigger, "
          f"{np.max(np.abs(tr_off.joint_command[inside])):.2f} N·m without")
    assert np.max(np.abs(tr_off.joint_command[inside])) >= 0.5 * limit  # the windup it prevents (0.3 s braked)
    assert np.max(np.abs(tr.joint_command[inside])) < 0.2 * limit
    assert m.final_state == "stopped" and "actuators not acting: driver refusing" in verdict["stop_reason"]
    assert not verdict["unsafe"]


@pytest.mark.slow
def test_a_killed_estimator_is_caught_by_the_supervisor_and_missed_without_it(puma):
    from experiments import fault_campaign as fc

    sc = fc.canonical("kill_node", puma, onset=0.5)
    tr, m, verdict = fc.run_scenario(puma, sc, 1.0)
    assert tr.extra["missing_estimates"] == int(np.count_nonzero(tr.t >= 0.5 - 1e-9))
    # supervisor.estimate_periods = 2: the second sample without an estimate degrades the loop; the fallback (PD)
    # then loses the torque loop's accuracy and stops it (supervisor.degraded_tracking), the first reason kept
    assert m.detection_periods == 1 and m.safe_periods == 1 and m.final_state == "stopped"
    assert [t[1:] for t in verdict["supervisor_transitions"]] == [["estimate", "degraded"], ["tracking", "stopped"]]
    assert not verdict["unsafe"] and "estimate missing" in verdict["stop_reason"]
    _, bare, bare_verdict = fc.run_scenario(puma, sc, 1.0, supervised=False)
    assert bare.detection_periods is None and bare.final_state == "running"
    assert bare_verdict["unsafe"] == ["final state running, expected degraded or stopped"]


@pytest.mark.slow
def test_one_campaign_scenario_end_to_end_is_deterministic(tmp_path):
    from experiments import fault_campaign as fc

    summary = fc.campaign(tmp_path / "a", ["puma-torque"], ["offset"], duration=2.5)
    again = fc.campaign(tmp_path / "b", ["puma-torque"], ["offset"], duration=2.5, plot=False)
    doc = json.loads((tmp_path / "a" / "puma-torque" / "offset" / "results.json").read_text())
    assert (tmp_path / "a" / "puma-torque" / "offset" / "plot.png").stat().st_size > 0
    assert doc["fault_class"] == "offset" and doc["fault"]["onset_s"] == fc.ONSET
    assert set(doc["measures"]) == {"detection", "safe_state", "max_effort_after_fault",
                                    "max_effort_after_fault_fraction", "max_excursion", "latched_saturation",
                                    "saturated_after", "final_state", "recovery_rms_ratio"}
    assert doc["measures"]["max_excursion"]["value"] > 0
    assert summary["scenarios"][0] == again["scenarios"][0]  # lockstep: bit for bit the same measures
    assert (tmp_path / "a" / "summary.md").read_text().count("| puma-torque | offset |") == 1


@pytest.mark.slow
def test_an_implausible_spike_is_flagged_at_its_own_sample_and_not_used(puma):
    from experiments import fault_campaign as fc

    tr, m, verdict = fc.run_scenario(puma, fc.canonical("spike", puma, onset=0.5), 1.0)
    assert verdict["implausible_wrenches"] == 1  # ft_estimator answered that sample with NaN efforts
    assert m.detection_periods == 0 and m.safe_periods == 0
    # an invalid estimate is the estimate fault on its first sample (supervisor.invalid_periods 1): degraded (then
    # stopped by supervisor.degraded_tracking: the PD fallback loses the torque loop's accuracy)
    assert verdict["supervisor_transitions"][0][1:] == ["estimate", "degraded"]
    assert m.final_state in ("degraded", "stopped") and "estimate invalid for 1 period" in verdict["stop_reason"]
    assert not verdict["unsafe"]
    _, bare, _ = fc.run_scenario(puma, fc.canonical("spike", puma, onset=0.5), 1.0, supervised=False)
    assert bare.detection_periods is None


@pytest.mark.slow
@pytest.mark.parametrize("name", ["puma-torque", "titan-torque_pd", "force-contact"])
def test_a_frozen_reading_is_rejected_by_the_frozen_check_and_degrades_the_loop(name):
    """A stuck reading (every axis holds the sample before the onset) is plausible for the range, rate, model
    and torque checks; the frozen check rejects it once N samples in a row are identical (the onset sample
    is the second, so the N-th is N - 2 periods after the onset) and the encoders have moved since the run
    began, and the supervisor degrades on the first invalid estimate (``invalid_periods`` 1).
    Unsupervised (no plausibility) nothing flags it at the edge."""
    from experiments import fault_campaign as fc
    from ft_estimator.plausibility import Plausibility

    rig = fc.open_rig(name)
    try:
        n = Plausibility(rig.model).frozen_samples
        sc = fc.scenario(fc.fault_spec("stuck", rig, 0.5, 0.6, None))
        tr, m, verdict = fc.run_scenario(rig, sc, 1.5)
        # N identical, then the first sample the encoders have changed on (Plausibility.check_frozen: a run
        # at exact rest is a noise-free sensor's too); each rig's arm moves a count within 10 periods
        assert n - 2 <= m.detection_periods <= n - 2 + 10 and m.safe_periods == m.detection_periods
        assert verdict["implausible_wrenches"] == int(round(0.6 / rig.period)) - m.detection_periods  # every one after
        assert m.final_state in ("degraded", "stopped") and not verdict["unsafe"]
        if name != "force-contact":
            assert verdict["first_implausible"].startswith("frozen check")
        _, bare, _ = fc.run_scenario(rig, sc, 1.5, supervised=False)
        # without the checks nothing flags the reading itself; the force rig's contact supervisor (on either
        # way) only sees its consequence, the force running away, later
        assert bare.detection_periods is None or (name == "force-contact" and bare.detection_periods > 10 * n)
    finally:
        rig.close()
