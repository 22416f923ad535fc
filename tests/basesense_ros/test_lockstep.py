"""The lockstep answering shared by joint_controller and force_controller, without DDS: one answer
per sample once its inputs are in (either order), repeats dropped with a warning, late inputs
ignored, timeouts, restarts and the previous sample (backward differences)."""
import itertools

import pytest

from basesense_ros.lockstep import Lockstep

MS = 1_000_000
JS, W, EST = "joint_states", "base_wrench", "estimated_joint_torque"


def test_a_sample_needing_no_input_is_answered_on_arrival_with_its_predecessor():
    ls = Lockstep([EST])
    ls.require([])
    a = [ls.offer(JS, k * 8 * MS, f"q{k}", now=0.0).answers for k in range(3)]
    assert [[x.stamp for x in step] for step in a] == [[0], [8 * MS], [16 * MS]]
    assert [step[0].previous for step in a] == [None, "q0", "q1"]
    step = ls.offer(JS, 16 * MS, "q2 again", now=0.0)
    assert step.answers == [] and "repeated joint_states sample at 0.016000 s" in step.warning
    assert ls.answered == 3


@pytest.mark.parametrize("order", list(itertools.permutations([JS, W, EST])))
def test_each_sample_is_answered_once_when_all_its_inputs_are_in(order):
    ls = Lockstep([W, EST])
    answers = []
    for k in range(3):
        for stream in order:
            step = ls.offer(stream, k * 8 * MS, (stream, k), now=0.0)
            assert step.warning is None and not step.restarted
            answers += step.answers
    assert [a.stamp for a in answers] == [0, 8 * MS, 16 * MS]
    assert [a.inputs for a in answers] == [{W: (W, k), EST: (EST, k)} for k in range(3)]
    assert [a.previous for a in answers] == [None, (JS, 0), (JS, 1)]
    for stream in (W, EST):  # inputs of an answered sample again: ignored without a warning
        step = ls.offer(stream, 16 * MS, "again", now=0.0)
        assert step.answers == [] and step.warning is None


def test_a_timeout_answers_with_what_the_sample_has_and_a_late_input_is_ignored():
    ls = Lockstep([EST])
    ls.offer(JS, 0, "q0", now=10.0)
    assert ls.expire(now=10.4, timeout=0.5) == [] and ls.expire(now=99.0, timeout=0.0) == []
    (a,) = ls.expire(now=10.5, timeout=0.5)
    assert (a.stamp, a.sample, a.inputs, a.missing) == (0, "q0", {}, (EST,)) and ls.timeouts == 1
    step = ls.offer(EST, 0, "late", now=10.6)
    assert step.answers == [] and step.warning is None
    ls.offer(JS, 8 * MS, "q1", now=10.6)
    (b,) = ls.offer(EST, 8 * MS, "e1", now=10.6).answers
    assert b.inputs == {EST: "e1"} and not b.missing and b.previous == "q0"
    assert ls.answered == 2


@pytest.mark.parametrize("first", [JS, EST])
def test_time_going_back_restarts_and_the_first_sample_has_no_predecessor(first):
    ls = Lockstep([EST])
    for k in range(3):
        ls.offer(JS, k * 8 * MS, f"old{k}", now=0.0)
        ls.offer(EST, k * 8 * MS, "e", now=0.0)
    steps = [ls.offer(first, 0, "new", now=0.0), ls.offer({JS: EST, EST: JS}[first], 0, "new", now=0.0)]
    assert steps[0].restarted and not steps[1].restarted
    (a,) = steps[1].answers
    assert a.sample == "new" and a.previous is None and a.inputs == {EST: "new"}


def test_a_sample_overtaken_by_a_later_complete_one_is_lost_not_answered_out_of_order():
    ls = Lockstep([EST])
    ls.offer(JS, 0, "q0", now=0.0)
    ls.offer(JS, 8 * MS, "q1", now=0.0)
    step = ls.offer(EST, 8 * MS, "e1", now=0.0)
    assert [a.stamp for a in step.answers] == [8 * MS] and step.lost == (0,) and ls.lost == 1
    assert step.answers[0].previous == "q0", "the previous sample received, answered or not"
    assert ls.expire(now=9.0, timeout=0.5) == [] and ls.waiting == 0


def test_requiring_fewer_inputs_answers_the_waiting_sample():
    ls = Lockstep([EST])
    ls.offer(JS, 0, "q0", now=0.0)
    assert ls.waiting == 1
    (a,) = ls.require([])
    assert a.stamp == 0 and ls.waiting == 0
