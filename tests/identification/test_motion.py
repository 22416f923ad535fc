"""The identification node's motion program (pure, no ROS): quintic moves and their timing, segments
run on sample time, the rest gate of the settling segments, and the programs the two modes plan."""
from __future__ import annotations

import math

import numpy as np
import pytest


def test_quintic_moves_and_their_duration():
    from identification.motion import move_duration, quintic

    q0, q1 = np.array([0.0, 1.0]), np.array([0.5, 0.0])
    D = move_duration(q1 - q0, max_speed=0.5, max_acceleration=2.0, min_time=0.1)
    assert D == pytest.approx(1.875 * 1.0 / 0.5)  # the speed limit binds for 1 rad
    t = np.linspace(0, D, 2001)
    q = np.array([quintic(q0, q1, D, x)[0] for x in t])
    v = np.array([quintic(q0, q1, D, x)[1] for x in t])
    assert np.allclose(q[0], q0) and np.allclose(q[-1], q1) and np.allclose(v[[0, -1]], 0)
    assert np.abs(v).max() <= 0.5 + 1e-9 and np.abs(np.diff(v, axis=0) / np.diff(t)[:, None]).max() <= 2.0 + 1e-3
    assert np.allclose(np.gradient(q, t, axis=0)[5:-5], v[5:-5], atol=1e-5), "velocity = d/dt position"
    assert move_duration(np.zeros(2), 0.5, 2.0, 0.7) == 0.7
    assert move_duration(np.array([0.01]), 10.0, 2.0, 0.0) == pytest.approx(math.sqrt(5.7735 * 0.01 / 2.0))


def test_program_runs_segments_on_sample_time():
    from identification.motion import NS, Program, Sample, Segment

    T = 0.008
    a, b = np.zeros(2), np.array([0.1, -0.2])
    prog = Program([Segment("move", 0.4, a, b, label="move"), Segment("hold", 0.2, b, tag=("settle", 0)),
                    Segment("hold", 0.1, b, tag=("stop", 0), label="avg")])
    assert prog.total == pytest.approx(0.7)
    out, percents = [], []
    for k in range(200):
        sample = Sample(int(round((5.0 + k * T) * NS)), np.zeros(2), None, np.zeros(6))
        d = prog.step(sample, T)
        if d is None:
            break
        out.append(d)
        percents.append(prog.percent(sample.stamp))
    done = [(seg.tag, len(samples)) for seg, samples in prog.completed]
    assert done == [((), 50), (("settle", 0), 25), (("stop", 0), 13)]
    assert prog.done and k == 88
    assert np.allclose(out[0][0], a) and np.allclose(out[1][0], quintic_at(a, b, 0.4, T)), "the program's time"
    assert np.allclose(out[60][0], b) and not out[60][1].any()
    assert percents == sorted(percents) and percents[-1] > 95


def test_settling_waits_for_the_moving_joints_to_be_still():
    """rest_gate: settle_time first, then rest_time below rest_speed on the gated joints only (the
    wrist, not gated, may chatter); a settling segment with it ends early or times out."""
    from identification.motion import NS, Program, Sample, Segment, rest_gate

    T = 0.008
    gate = rest_gate([0], settle_time=0.2, rest_time=0.1, rest_speed=1e-4)

    def samples(speed_of_joint_0, n, t0=0.0):
        return [Sample(int(round((t0 + k * T) * NS)), np.zeros(2), np.array([speed_of_joint_0(k), 0.01]),
                       np.zeros(6)) for k in range(n)]

    assert not gate(samples(lambda k: 0.0, 20)), "settle_time not over"
    assert gate(samples(lambda k: 0.0, 27)), "still for 0.2 s; the wrist (not gated) moves"
    assert not gate(samples(lambda k: 1e-3 if k > 20 else 0.0, 40)), "joint 0 still creeping"
    assert gate(samples(lambda k: 1e-3 if k < 20 else 0.0, 40)), "still over the last 0.1 s"
    assert not gate(samples(lambda k: 1e-3 if k < 29 else 0.0, 40))
    assert not gate(samples(lambda k: 0.0, 27), 0.08) and gate(samples(lambda k: 0.0, 37), 0.08), \
        "the arm follows the program 0.08 s later: settle_time counts from then"
    prog = Program([Segment("hold", 5.0, np.zeros(2), tag=("settle", 0), until=gate, expected=0.2),
                    Segment("hold", 0.05, np.zeros(2), tag=("stop", 0))])
    assert prog.total == pytest.approx(0.25)
    for s in samples(lambda k: 1e-3 if k < 50 else 0.0, 200):
        if prog.step(s, T) is None:
            break
    (settle, a), (_, b) = prog.completed
    assert len(a) == 50 + 13 and not settle.timed_out and len(b) == 7
    prog = Program([Segment("hold", 0.3, np.zeros(2), until=gate, expected=0.2)])
    for s in samples(lambda k: 1e-3, 100):
        if prog.step(s, 2 * T) is None:
            break
    assert prog.completed[0][0].timed_out and len(prog.completed[0][1]) == 40, "limit: duration + lead"


def quintic_at(q0, q1, D, t):
    from identification.motion import quintic

    return quintic(q0, q1, D, t)[0]


def test_quintic_path_is_the_quintic_with_its_acceleration():
    """The vectorised form (used by the simulated driven stops) equals the node's quintic sample by
    sample, and its velocity and acceleration are the derivatives of its position."""
    from identification.motion import quintic, quintic_path

    q0, q1, D = np.array([0.2, -1.0, 0.0]), np.array([-0.3, 0.5, 0.0]), 1.7
    t = np.linspace(-0.2, D + 0.2, 4001)
    q, v, a = quintic_path(q0, q1, D, t)
    ref = np.array([np.concatenate(quintic(q0, q1, D, x)) for x in t])
    assert np.abs(q - ref[:, :3]).max() < 1e-15 and np.abs(v - ref[:, 3:]).max() < 1e-15
    inside = (t > 0.01) & (t < D - 0.01)
    assert np.allclose(np.gradient(v, t, axis=0)[inside], a[inside], atol=1e-4)
    assert not a[t <= 0].any() and not a[t >= D].any() and not v[t >= D].any()
    assert np.allclose(a[np.argmin(np.abs(t - D / 2))], 0.0, atol=1e-3), "the acceleration changes sign mid-move"


def _values(**changes):
    from identification.node_params import node_params

    values = {p.name: p.default for p in node_params()}
    values.update(changes)
    return values


def test_mass_program_visits_the_planned_stops(puma):
    """Mode mass: per stop a move (the node's timing limits), a settling hold gated on rest and an
    averaging hold of mass.average_time, at the stops planned at check time."""
    from identification.motion import move_duration
    from identification.node_params import check_setup

    values = _values(**{"mass.stops": 8})
    exp = check_setup(puma, values)
    start = exp.rest_guess()
    plan = exp.plan(start)
    segs = plan.program.segments
    assert len(plan.poses) == 8 and len(segs) == 3 * 8
    assert [s.kind for s in segs[:3]] == ["move", "hold", "hold"]
    assert [s.tag for s in segs[1:3]] == [("settle", 0), ("stop", 0)]
    assert np.allclose(segs[0].q1, plan.poses[0]) and np.allclose(segs[3].q0, plan.poses[0])
    assert segs[0].duration == move_duration(plan.poses[0] - start, values["max_speed"], values["max_acceleration"],
                                             values["min_move_time"])
    assert segs[1].until is not None and segs[1].planned == values["settle_time"]
    assert segs[2].duration == values["mass.average_time"]
    lo, hi = exp.box(start)
    assert np.all(plan.poses >= lo - 1e-12) and np.all(plan.poses <= hi + 1e-12)
    assert np.allclose(plan.poses[:, 3:], 0.0), "the wrist is held at mass.held_positions"
    assert "8 stops, condition number" in plan.notes[0]


def test_inertial_program_from_an_excitation_file(puma, tmp_path):
    """Mode inertial with excitation.file: approach, settle, the excitation for inertial.periods periods,
    and the static pass's stops along its first period."""
    import yaml

    from identification.excitation import random_excitation
    from identification.node_params import check_setup
    from experiments.ident_thesis import thesis_setup

    moving, fixed, _, _ = thesis_setup(puma)
    traj = random_excitation(puma, moving, fixed, amplitude=0.5, period=5.0, harmonics=3, seed=2)
    path = tmp_path / "exc.yaml"
    path.write_text(yaml.safe_dump({"method": {"excitation": traj.to_dict()}}))
    values = _values(mode="inertial", **{"excitation.file": str(path), "inertial.periods": 3,
                                         "inertial.static_pass": "stops", "inertial.static_stops": 4})
    plan = check_setup(puma, values).plan(np.zeros(5))
    kinds = [(s.kind, s.tag[:1]) for s in plan.program.segments]
    assert kinds[:3] == [("move", ()), ("hold", ("settle",)), ("follow", ("motion",))]
    follow = plan.program.segments[2]
    assert follow.duration == pytest.approx(15.0) and follow.trajectory is plan.trajectory
    assert np.allclose(follow.end, traj(np.array([15.0]))[0][0])
    assert sum(1 for s in plan.program.segments if s.tag[:1] == ("static",)) == 4
