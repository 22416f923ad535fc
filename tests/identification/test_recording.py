"""What the identification node keeps of a run (pure, no ROS): stops from the averaging windows,
the checks of each finished segment."""
from __future__ import annotations

import numpy as np


def test_stops_from_windows():
    from identification.motion import NS, Sample
    from identification.recording import stops_from_windows

    rng = np.random.default_rng(0)
    windows = [[Sample(int((k + 0.008 * i) * NS), np.full(2, k) + 1e-6 * i, None, k + rng.normal(0, 0.1, 6))
                for i in range(20)] for k in range(3)]
    stops = stops_from_windows(windows, ["a", "b"], "test")
    assert len(stops) == 3 and np.all(stops.count == 20)
    assert np.allclose(stops.position[:, 0], [0, 1, 2], atol=1e-4)
    assert np.allclose(stops.wrench.mean(axis=1), [0, 1, 2], atol=0.1)
    assert np.all((stops.scatter > 0.03) & (stops.scatter < 0.2))
    assert np.allclose(stops.time[1], [1.0, 1.0 + 0.008 * 19])


def _samples(q, n=20, v=None, t0=0.0):
    from identification.motion import NS, Sample

    return [Sample(int(round((t0 + 0.008 * k) * NS)), np.asarray(q, float) if callable(q) is False else q(k),
                   v, np.zeros(6)) for k in range(n)]


def _record(**changes):
    from identification.node_params import node_params
    from identification.recording import RunRecord

    values = {p.name: p.default for p in node_params()}
    values.update(changes)
    return RunRecord(["a", "b", "c"], [0, 1], values, np.zeros(3))


def test_the_first_move_not_followed_fails_the_run():
    """The arm still at its start after the first move: the run fails with the reason (no controller
    following joint_setpoint); a later short reach only warns."""
    from identification.motion import Segment

    rec = _record()
    target = np.array([0.5, 0.0, 0.0])
    log, failure = rec.finish(Segment("hold", 1.0, target, tag=("settle", 0), label="stop 1/3: settling"),
                              _samples(np.zeros(3)))
    assert failure is not None and "did not follow joint_setpoint: a is still 0.5 rad" in failure
    log, failure = rec.finish(Segment("hold", 1.0, target, tag=("settle", 1), label="stop 2/3: settling"),
                              _samples([0.4, 0.0, 0.0]))
    assert failure is None and log == [("warn", "stop 2/3: a ended 0.1 rad from its setpoint (reach_tolerance 0.05 rad)")]


def test_stops_are_kept_and_checked_for_rest():
    from identification.motion import Segment

    rec = _record()
    rec.first_move_checked = True
    seg = Segment("hold", 0.5, np.zeros(3), tag=("stop", 0), label="stop 1/2: averaging")
    log, failure = rec.finish(seg, _samples(lambda k: np.array([0.0, 1e-4 * k, 0.0])))
    assert failure is None and rec.stops_done == 1
    assert log[0] == ("warn", "stop 1/2: b moved 0.0019 rad while the stop was averaged: not at rest "
                              "(increase settle_time?)")
    assert log[1][0] == "info" and "20 samples" in log[1][1]
    log, _ = rec.finish(Segment("hold", 0.5, np.zeros(3), label="moving"), _samples(np.zeros(3)))
    assert log == [] and rec.stops_done == 1, "untagged segments are not kept"


def test_a_held_joint_moving_during_the_excitation_is_reported():
    from identification.motion import Segment

    rec = _record()
    seg = Segment("follow", 1.0, np.zeros(3), tag=("motion",), label="excitation")
    log, _ = rec.finish(seg, _samples(lambda k: np.array([0.1 * k, 0.0, 0.002 * k])))
    assert log[0] == ("info", "excitation done: 20 samples over 0.2 s")
    assert log[1][0] == "warn" and log[1][1].startswith("held joint c moved 0.038 rad during the excitation")
    assert len(rec.windows["motion"]) == 20
