"""The pure fault injector: each fault class does what the scenario docstring says, on the samples of its
window only, driven by the stamps, seeded and deterministic; faults compose in file order; a clock restart
replays the scenario."""
import math

import numpy as np
import pytest

from fault_injection import AXES, FAULT_CLASSES, FaultInjector, scenario_from_dict

T = 8_000_000  # ns, the PUMA's control period
N = 100
RNG = np.random.default_rng(42)
WRENCHES = RNG.normal(0.0, 30.0, (N, 6))  # an arbitrary input stream
MZ, FZ = AXES.index("torque.z"), AXES.index("force.z")


def run(faults, seed=0, stamps=None, wrenches=WRENCHES, command_length=None):
    """The injector's Steps over the stream (stamps k·T unless given)."""
    inj = FaultInjector(scenario_from_dict({"seed": seed, "faults": faults}), command_length)
    stamps = [k * T for k in range(len(wrenches))] if stamps is None else stamps
    return [inj.step(s, w) for s, w in zip(stamps, wrenches)]


def window(k0, k1):
    """Sample indices k0 <= k < k1."""
    return [k for k in range(N) if k0 <= k < k1]


def fault(kind, onset=0.2, duration=0.1, **kw):
    return {"class": kind, "onset": onset, "duration": duration, **kw}


# onset 0.2 s = sample 25, end 0.3 s = sample 37.5: samples 25..37 are in the window
IN = window(25, 38)


def outside(steps, k_in):
    """Samples outside the window are relayed bit for bit with their own stamp."""
    for k, s in enumerate(steps):
        if k not in k_in:
            assert s.stamp == k * T and np.array_equal(s.wrench, WRENCHES[k]), k


def test_no_fault_relays_every_sample_unchanged():
    steps = run([])
    outside(steps, [])
    assert not any(s.commands or s.active for s in steps)


def test_offset_adds_its_size_on_its_axis_in_its_window_only():
    steps = run([fault("offset", axis="torque.z", size=50.0)])
    outside(steps, IN)
    for k in IN:
        expect = WRENCHES[k].copy()
        expect[MZ] += 50.0
        assert np.array_equal(steps[k].wrench, expect) and steps[k].stamp == k * T
    assert [f.name for f in steps[25].started] == ["offset-0"] and [f.name for f in steps[38].ended] == ["offset-0"]
    assert not steps[24].active and steps[37].active


def test_spike_of_duration_zero_hits_exactly_one_sample_the_first_at_or_after_onset():
    steps = run([fault("spike", onset=0.203, duration=0.0, axis=["force.x", "torque.z"], size=-7.5)])
    outside(steps, [26])  # 0.203 s lies between samples 25 (0.200) and 26 (0.208)
    d = steps[26].wrench - WRENCHES[26]
    assert np.allclose(d, [-7.5, 0, 0, 0, 0, -7.5], rtol=0, atol=1e-12)
    assert steps[26].started and steps[27].ended


def test_drift_grows_at_its_rate_from_onset_and_vanishes_after_the_end():
    steps = run([fault("drift", axis="force.z", size=4.0)])
    outside(steps, IN)
    for k in IN:
        assert steps[k].wrench[FZ] - WRENCHES[k][FZ] == pytest.approx(4.0 * (k - 25) * 0.008, abs=1e-9)


def test_stuck_repeats_the_reading_of_the_sample_before_onset():
    steps = run([fault("stuck")])
    outside(steps, IN)
    for k in IN:
        assert np.array_equal(steps[k].wrench, WRENCHES[24]) and steps[k].stamp == k * T
    one = run([fault("stuck", axis="torque.z")])
    for k in IN:
        expect = WRENCHES[k].copy()
        expect[MZ] = WRENCHES[24][MZ]
        assert np.array_equal(one[k].wrench, expect)


def test_dropout_relays_nothing_in_its_window():
    steps = run([fault("dropout")])
    outside(steps, IN)
    assert [k for k, s in enumerate(steps) if s.dropped] == IN


@pytest.mark.parametrize("value", ["nan", "inf", "-inf"])
def test_nan_sets_its_axes_to_the_non_finite_value(value):
    steps = run([fault("nan", axis=["force.z", "torque.z"], value=value)])
    outside(steps, IN)
    for k in IN:
        w = steps[k].wrench
        assert all(str(w[i]) == str(float(value)) for i in (FZ, MZ))
        assert np.array_equal(np.delete(w, [FZ, MZ]), np.delete(WRENCHES[k], [FZ, MZ]))


def test_out_of_range_sets_its_axis_to_the_size():
    steps = run([fault("out_of_range", axis="force.z", size=-1e7)])
    outside(steps, IN)
    assert all(steps[k].wrench[FZ] == -1e7 for k in IN)


def test_noise_is_seeded_zero_mean_with_its_sigma_and_the_same_whatever_came_before():
    long = N * 50
    wrenches = np.zeros((long, 6))
    steps = run([fault("noise", onset=0.0, duration=math.inf, axis=["torque.x", "torque.z"], size=2.0)],
                seed=3, wrenches=wrenches)
    w = np.array([s.wrench for s in steps])
    assert np.all(w[:, [0, 1, 2, 4]] == 0.0)
    for i in (3, 5):
        assert abs(w[:, i].mean()) < 4 * 2.0 / math.sqrt(long) and w[:, i].std() == pytest.approx(2.0, rel=0.05)
    again = run([fault("noise", onset=0.0, duration=math.inf, axis=["torque.x", "torque.z"], size=2.0)],
                seed=3, wrenches=wrenches)
    assert np.array_equal(w, [s.wrench for s in again])  # deterministic
    other = run([fault("noise", onset=0.0, duration=math.inf, axis=["torque.x", "torque.z"], size=2.0)],
                seed=4, wrenches=wrenches)
    assert not np.array_equal(w, [s.wrench for s in other])  # the seed matters
    # the draw of a sample depends on its stamp alone: the same sample after a dropped prefix
    tail = run([fault("noise", onset=0.0, duration=math.inf, axis=["torque.x", "torque.z"], size=2.0)],
               seed=3, wrenches=wrenches[10:], stamps=[k * T for k in range(10, long)])
    assert np.array_equal(w[10:], [s.wrench for s in tail])


def test_stale_stamp_lags_the_stamp_and_keeps_the_values():
    steps = run([fault("stale_stamp", size=0.1)])
    outside(steps, IN)
    for k in IN:
        assert steps[k].stamp == k * T - 100_000_000 and np.array_equal(steps[k].wrench, WRENCHES[k])


def test_duplicate_stamp_freezes_the_stamp_of_the_sample_before_onset():
    steps = run([fault("duplicate_stamp")])
    outside(steps, IN)
    for k in IN:
        assert steps[k].stamp == 24 * T and np.array_equal(steps[k].wrench, WRENCHES[k])


def test_stray_commands_at_their_rate_of_sample_time_with_size_on_the_joint():
    steps = run([fault("stray_command", size=20.0, joint=1, rate=50.0, length=3)])
    sent = [(k, c.tolist()) for k, s in enumerate(steps) for c in s.commands]
    # 50 Hz from 0.2 s to before 0.3 s: due at 0.20, 0.22, ..., 0.28 -> the first samples at or after each
    assert [k for k, _ in sent] == [25, 28, 30, 33, 35]
    assert all(c == [0.0, 20.0, 0.0] for _, c in sent)
    outside(steps, [])  # the wrench stream is untouched
    # faster than the samples: every due command goes out, none twice
    fast = run([fault("stray_command", size=1.0, rate=500.0, length=2)])
    assert sum(len(s.commands) for s in fast) == 50  # 0.1 s at 500 Hz
    # no length given and none known: nothing is sent; the length of the topic's commands otherwise
    assert not any(s.commands for s in run([fault("stray_command", size=1.0)]))
    known = run([fault("stray_command", size=1.0)], command_length=5)
    assert {len(c) for s in known for c in s.commands} == {5}


def test_kill_node_is_announced_at_onset_and_leaves_the_stream_alone():
    steps = run([{"class": "kill_node", "onset": 0.2, "node": "ft_estimator"}])
    outside(steps, [])
    assert [k for k, s in enumerate(steps) if s.started] == [25]
    assert steps[25].started[0].node == "ft_estimator" and all(s.active for s in steps[25:])


def test_faults_compose_in_file_order():
    offset_then_stuck = run([fault("offset", axis="torque.z", size=50.0, onset=0.0, duration=math.inf),
                             fault("stuck", axis="torque.z")])
    stuck_then_offset = run([fault("stuck", axis="torque.z"),
                             fault("offset", axis="torque.z", size=50.0, onset=0.0, duration=math.inf)])
    for k in IN:  # either way the frozen reading includes the offset: it was there before onset too
        assert offset_then_stuck[k].wrench[MZ] == WRENCHES[24][MZ] + 50.0
        assert stuck_then_offset[k].wrench[MZ] == WRENCHES[24][MZ] + 50.0
    dropped = run([fault("dropout"), fault("offset", axis="torque.z", size=1.0)])
    assert all(dropped[k].dropped for k in IN)


def test_a_clock_restart_replays_the_scenario_from_the_new_first_sample():
    stamps = [k * T for k in range(50)] + [k * T for k in range(50)]
    steps = run([fault("offset", axis="torque.z", size=1.0)], stamps=stamps)
    hit = [k for k, s in enumerate(steps) if s.active]
    assert hit == window(25, 38) + [50 + k for k in window(25, 38)]


def test_time_is_relative_to_the_first_stamp_not_the_wall_clock():
    """A real sensor stamps with epoch time: onset counts from its first sample."""
    epoch = 1_750_000_000 * 10**9 + 123
    steps = run([fault("dropout")], stamps=[epoch + k * T for k in range(N)])
    assert [k for k, s in enumerate(steps) if s.dropped] == IN


def test_a_negative_stamp_is_stepped_like_any_other():
    steps = run([fault("noise", onset=0.0, duration=math.inf, axis="force.x", size=1.0)],
                stamps=[-5 * T + k * T for k in range(N)])
    assert all(np.isfinite(s.wrench).all() for s in steps) and steps[0].wrench[0] != WRENCHES[0][0]


def test_every_class_is_covered_here():
    names = {"spike", "offset", "drift", "stuck", "dropout", "nan", "out_of_range", "noise", "stale_stamp",
             "duplicate_stamp", "stray_command", "kill_node"}
    assert set(FAULT_CLASSES) == names
