"""The stamp join without DDS: orderings, tolerance, duplicates, late and stale messages, restarts
(time going back in either order), capacity overflow, timeouts, optional streams, 2 and 3 streams."""
import itertools

import pytest

from basesense_ros.stamp_join import CAPACITY, DUPLICATE, LATE, STALE, StampJoin

MS = 1_000_000
JS, W, EST = "joint_states", "base_wrench", "estimated_joint_torque"


def offer_all(join, messages, now=0.0):
    """Offer (stream, stamp, payload) messages; returns every Joined, in release order."""
    out = []
    for stream, stamp, payload in messages:
        out += join.offer(stream, stamp, payload, now).joined
    return out


def test_capacity_is_the_loop_qos_depth():
    """A stream held beyond what DDS keeps for one reader would only hold lost samples' partners."""
    from basesense_ros.qos import LOOP_DEPTH

    assert CAPACITY == LOOP_DEPTH
    assert StampJoin((W, JS)).capacity == CAPACITY


def test_two_streams_pair_within_tolerance_once_per_sample_in_order():
    j = StampJoin((W, JS), tolerance_ns=1 * MS)
    got = []
    for k in range(5):
        got += j.offer(JS, k * 8 * MS, f"js{k}").joined
        got += j.offer(W, k * 8 * MS + 200_000, f"w{k}").joined  # 0.2 ms later: within tolerance
    assert [(x.stamp, x.values[JS], x.values[W]) for x in got] == [
        (k * 8 * MS + 200_000, f"js{k}", f"w{k}") for k in range(5)]
    assert all(x.complete for x in got)
    # the sample first, then its partner
    assert j.offer(W, 40 * MS, "w5").joined == []
    assert [x.values[W] for x in j.offer(JS, 40 * MS, "js5").joined] == ["w5"]
    assert j.counters.joined == 6 and j.counters.unpaired == {W: 0, JS: 0}


def test_the_closest_message_within_tolerance_is_taken_the_earlier_on_a_tie():
    j = StampJoin((W, JS), tolerance_ns=2 * MS)
    j.offer(JS, 7 * MS, "early")
    j.offer(JS, 9 * MS, "close")
    (x,) = j.offer(W, 9 * MS + 100_000, "w").joined
    assert x.values[JS] == "close" and j.counters.unpaired[JS] == 1, "the earlier one can never be taken"
    j = StampJoin((W, JS), tolerance_ns=2 * MS)
    j.offer(JS, 7 * MS, "before")
    j.offer(JS, 9 * MS, "after")
    assert j.offer(W, 8 * MS, "w").joined[0].values[JS] == "before"


@pytest.mark.parametrize("order", list(itertools.permutations([JS, W, EST])))
def test_three_streams_release_one_sample_in_any_arrival_order(order):
    j = StampJoin((JS, W, EST))
    got = []
    for k in range(3):
        for stream in order:
            got += j.offer(stream, k * 8 * MS, (stream, k)).joined
    assert [x.stamp for x in got] == [0, 8 * MS, 16 * MS]
    assert all(x.values == {s: (s, k) for s in (JS, W, EST)} for k, x in enumerate(got))
    assert j.waiting == 0 and j.counters.joined == 3


def test_an_input_ahead_of_its_sample_waits_and_an_earlier_one_still_joins():
    """A controller's estimate for a later stamp does not release the waiting sample; the estimate of
    that sample, arriving after it, does (the later one is kept for its own sample)."""
    j = StampJoin((JS, EST))
    assert j.offer(JS, 0, "js0").joined == []
    assert j.offer(EST, 8 * MS, "e8").joined == [] and j.holds(EST, 8 * MS)
    (x,) = j.offer(EST, 0, "e0").joined
    assert (x.stamp, x.values[EST]) == (0, "e0")
    (y,) = j.offer(JS, 8 * MS, "js8").joined
    assert y.values[EST] == "e8" and j.counters.restarts == 0


def test_duplicates_late_and_too_old_messages_are_dropped_and_counted():
    j = StampJoin((W, JS), tolerance_ns=1 * MS, capacity=3)
    j.offer(JS, 0, "js0")
    j.offer(JS, 8 * MS, "js1")
    (x,) = j.offer(W, 8 * MS, "w1").joined  # js0 lost its wrench
    assert x.values[JS] == "js1" and j.counters.unpaired[JS] == 1
    res = j.offer(W, 8 * MS, "w1 again")
    assert (res.joined, res.kind, res.dropped) == ([], DUPLICATE, "duplicate stamp 0.008000000 s on base_wrench")
    assert j.offer(JS, 8 * MS, "js1 again").kind == DUPLICATE, "its last message taken"
    j.offer(W, 16 * MS, "w2")
    assert j.offer(W, 16 * MS, "w2 again").kind == DUPLICATE, "a message it holds"
    assert j.offer(JS, 19 * MS, "js3").joined == []  # 3 ms off: w2 waits, js3 is kept for a later one
    (y,) = j.offer(W, 19 * MS + 500_000, "w3").joined
    assert y.values[JS] == "js3"
    assert j.counters.unpaired[W] == 1, "w2 was superseded by the later complete sample"
    assert j.counters.duplicates == 3


def test_a_message_arriving_after_its_sample_was_released_is_late():
    j = StampJoin((JS, EST))
    j.offer(JS, 0, "js0")
    j.offer(EST, 0, "e0")
    j.offer(JS, 8 * MS, "js1", now=1.0)
    (x,) = j.expire(now=2.0, timeout=0.5)
    assert (x.stamp, x.missing, x.complete) == (8 * MS, (EST,), False)
    res = j.offer(EST, 8 * MS, "e1 late")
    assert res.kind == LATE and "released" in res.dropped and res.joined == []
    assert j.counters.unpaired[EST] == 1 and j.counters.incomplete == 1 and j.counters.restarts == 0
    j.offer(JS, 16 * MS, "js2")
    assert j.offer(EST, 16 * MS, "e2").joined[0].complete


def test_capacity_overflow_drops_the_oldest_and_reports_lost_samples():
    j = StampJoin((JS, EST), capacity=4)
    for k in range(6):
        res = j.offer(JS, k * 8 * MS, k)
    assert j.waiting == 4 and res.lost == (8 * MS,) and j.counters.unpaired[JS] == 2
    for k in range(6):
        j.offer(EST, 100 * MS + k, k)  # inputs that never find their samples overflow too
    assert j.counters.unpaired[EST] == 2


@pytest.mark.parametrize("first", [JS, W])
def test_time_going_back_restarts_whatever_the_arrival_order(first):
    """A simulator reset: stamps restart at 0. Whichever stream goes back first restarts the join;
    leftovers of the old run on the other stream are stale until it goes back too, and the new run
    joins again (a lockstep loop restarts instead of deadlocking)."""
    j = StampJoin((W, JS))
    offer_all(j, [(s, k * 8 * MS, "old") for k in range(3) for s in (JS, W)])
    assert j.counters.joined == 3
    other = W if first == JS else JS
    res = j.offer(first, 0, "new")
    assert res.restarted and res.joined == [] and j.counters.restarts == 1
    stale = j.offer(other, 24 * MS, "old")  # a late message of the old run
    assert stale.kind == STALE and stale.dropped.startswith("stale")
    (x,) = j.offer(other, 0, "new").joined
    assert x.values == {W: "new", JS: "new"} and j.counters.restarts == 1
    got = offer_all(j, [(s, 8 * MS, "new") for s in (JS, W)])
    assert [g.stamp for g in got] == [8 * MS]


def test_time_going_back_with_three_streams_and_a_straggler_of_the_old_run():
    j = StampJoin((JS, W, EST))
    offer_all(j, [(s, k * 8 * MS, "old") for k in range(3) for s in (JS, W, EST)])
    assert j.offer(W, 0, "new").restarted
    assert j.offer(EST, 24 * MS, "old").kind == STALE
    assert j.offer(JS, 0, "new").joined == []
    (x,) = j.offer(EST, 0, "new").joined
    assert set(x.values.values()) == {"new"} and j.counters.restarts == 1 and j.counters.stale == 1


def test_going_back_to_the_same_first_stamp_is_not_a_duplicate():
    """A run of one sample, then a reset: the new run's first stamp equals the old run's last one on
    the streams that have not gone back yet; they join the new run instead of being duplicates."""
    j = StampJoin((JS, W, EST))
    offer_all(j, [(s, 0, "old") for s in (JS, W, EST)])
    j.offer(JS, 8 * MS, "old", now=0.0)
    j.offer(W, 8 * MS, "old")
    assert j.expire(now=1.0, timeout=0.5)[0].missing == (EST,)
    assert j.offer(JS, 0, "new").restarted
    j.offer(W, 0, "new")
    (x,) = j.offer(EST, 0, "new").joined
    assert set(x.values.values()) == {"new"}


def test_a_second_restart_leaves_a_stream_stale_until_it_goes_back_twice():
    j = StampJoin((W, JS))
    offer_all(j, [(s, k * 8 * MS, "run0") for k in range(3) for s in (JS, W)])
    assert j.offer(W, 0, "run1").restarted
    j.offer(W, 8 * MS, "run1")
    assert [x.stamp for x in j.expire(now=1.0, timeout=0.5)] == [0, 8 * MS]  # run 1 without joint_states
    assert j.offer(W, 0, "run2").restarted and j.run == 2
    assert j.offer(JS, 0, "run1").kind == STALE, "it went back once: into run 1, which is over"
    (x,) = j.offer(JS, 0, "run2").joined
    assert x.values == {W: "run2", JS: "run2"} and j.counters.restarts == 2


def test_before_anything_is_released_an_earlier_stamp_is_not_a_restart():
    j = StampJoin((W, JS))
    j.offer(JS, 16 * MS, "a")
    res = j.offer(JS, 8 * MS, "b")
    assert not res.restarted and res.kind is None
    assert j.offer(W, 8 * MS, "w").joined[0].values[JS] == "b"


def test_timeout_releases_with_what_the_sample_has_in_stamp_order():
    j = StampJoin((JS, W, EST))
    j.offer(JS, 0, "js0", now=0.0)
    j.offer(W, 0, "w0")
    j.offer(JS, 8 * MS, "js1", now=0.3)
    assert j.expire(now=0.49, timeout=0.5) == []
    (x,) = j.expire(now=0.5, timeout=0.5)
    assert (x.stamp, x.values, x.missing) == (0, {JS: "js0", W: "w0"}, (EST,))
    (y,) = j.expire(now=0.8, timeout=0.5)
    assert (y.stamp, y.missing) == (8 * MS, (W, EST))
    assert j.counters.incomplete == 2 and j.waiting == 0


def test_optional_streams_are_attached_when_present_never_waited_for():
    j = StampJoin((JS, EST))
    assert j.require([]) == []
    (x,) = j.offer(JS, 0, "js0").joined
    assert x.values == {JS: "js0"} and x.complete
    j.offer(EST, 8 * MS, "e1")
    (y,) = j.offer(JS, 8 * MS, "js1").joined
    assert y.values == {JS: "js1", EST: "e1"}
    j.require([EST])
    assert j.offer(JS, 16 * MS, "js2").joined == []
    (z,) = j.require([])  # no longer needed: the waiting sample goes
    assert z.stamp == 16 * MS and z.complete
    with pytest.raises(ValueError, match="unknown streams"):
        j.require(["sim/joint_states"])


def test_bad_construction_is_refused():
    for args in (((JS, JS),), ((),), ((JS, W), -1)):
        with pytest.raises(ValueError):
            StampJoin(*args)
