"""Safe contact (force_control.safety): torque clip, force-limit stop, contact-loss stop, latching."""
import math

import numpy as np
import pytest

from force_control.safety import ContactSupervisor, SafetyLimits

T = 0.008


def feed(sup, forces, command=(2.0,), ff=(0.3,), t0=0.0):
    outs = []
    for k, f in enumerate(forces):
        outs.append(sup.update(t0 + k * T, f, np.array(command), np.array(ff)))
    return outs


def test_torque_limit_clips_without_stopping():
    sup = ContactSupervisor(SafetyLimits(torque_limit=1.5))
    out = feed(sup, [5.0], command=(2.0,))[0]
    assert out.command[0] == 1.5 and out.limited[0] and not out.stopped


def test_force_limit_stops_and_zeroes_to_feedforward():
    sup = ContactSupervisor(SafetyLimits(force_limit=20.0))
    outs = feed(sup, [5.0, 10.0, 25.0, 5.0])
    assert [o.stopped for o in outs] == [False, False, True, True]
    assert outs[2].reason == "force_limit"
    assert outs[2].command[0] == 0.3  # the feed-forward alone
    assert outs[3].stopped  # latched
    sup.reset()
    assert not feed(sup, [5.0])[0].stopped


def test_force_limit_with_dwell_time():
    sup = ContactSupervisor(SafetyLimits(force_limit=20.0, over_time=0.02))
    outs = feed(sup, [25.0, 25.0, 5.0, 25.0, 25.0, 25.0, 25.0])
    assert [o.stopped for o in outs] == [False, False, False, False, False, False, True]


def test_contact_loss_after_loss_time_only_once_established():
    lim = SafetyLimits(contact_threshold=0.5, loss_time=0.05)
    sup = ContactSupervisor(lim)
    # before contact is established a zero force is not a loss
    outs = feed(sup, [0.0] * 20)
    assert not any(o.stopped for o in outs)
    outs = feed(sup, [3.0] * 5 + [0.1] * 6 + [3.0] + [0.1] * 8, t0=1.0)
    stops = [o.stopped for o in outs]
    # 6 samples below = 0.04 s < 0.05: no stop; the contact comes back; then 8 samples (0.056 s > 0.05)
    assert not any(stops[:12])
    assert stops[-1] and outs[-1].reason == "contact_lost"
    assert sum(stops) == 1


def test_hold_action_repeats_last_command():
    sup = ContactSupervisor(SafetyLimits(force_limit=20.0, stop_action="hold"))
    sup.update(0.0, 5.0, np.array([1.25]))
    out = sup.update(T, 30.0, np.array([9.0]))
    assert out.stopped and out.command[0] == 1.25


def test_no_contact_within_acquire_time_and_nan_force():
    sup = ContactSupervisor(SafetyLimits(acquire_time=0.02))
    outs = feed(sup, [0.0] * 4)
    assert outs[-1].stopped and outs[-1].reason == "no_contact"
    sup = ContactSupervisor(SafetyLimits())
    assert sup.update(0.0, math.nan, np.array([1.0])).reason == "force_limit"


def test_in_contact_at_start():
    sup = ContactSupervisor(SafetyLimits(loss_time=0.01, in_contact_at_start=True))
    outs = feed(sup, [0.0, 0.0, 0.0])
    assert outs[-1].stopped and outs[-1].reason == "contact_lost"


def test_limits_validation():
    with pytest.raises(ValueError):
        SafetyLimits(stop_action="brake")
    with pytest.raises(ValueError):
        SafetyLimits(force_limit=0.0)
    with pytest.raises(ValueError):
        SafetyLimits(torque_limit=(1.0, -1.0))


def test_supervisor_stops_a_runaway_in_the_simulator():
    """A force law that keeps pushing after the surface is taken away: the stop ends it."""
    from force_control.cycle import Context, ForceCycle
    from experiments.force_bench import Bench, ForceSetup, run
    from force_control.schedules import StepSchedule

    class PushThenPull:  # presses, then pulls away (contact lost)
        def reset(self, model, q0):
            pass

        def __call__(self, c: Context):
            u = 8.0 if c.t < 1.0 else -8.0
            return np.array([u]), np.array([u])

    bench = Bench(ForceSetup())
    try:
        sup = ContactSupervisor(SafetyLimits(force_limit=200.0, contact_threshold=0.5, loss_time=0.1))
        cycle = ForceCycle(bench.model, PushThenPull(), {}, bench.task, bench.effort, bench.period,
                           bench.contact_config())
        r = run(bench, cycle, StepSchedule(0.0), 2.0, supervisor=sup)
    finally:
        bench.close()
    assert r.reason == "contact_lost"
    k = int(np.argmax(r.stopped))
    assert 1.0 < r.t[k] < 1.3
    np.testing.assert_allclose(r.command[r.stopped], 0.0, atol=1e-12)  # joint 1: no gravity torque, the stop sends ~0
