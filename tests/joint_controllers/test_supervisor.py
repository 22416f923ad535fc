"""The safety supervisor's state machine and what each state sends (pure, hand-checked values)."""
import math

import numpy as np
import pytest

from joint_controllers.laws import ArmController, Gains, JointConfig
from joint_controllers.supervisor import (DEGRADED, EST_INVALID, EST_MISSING, EST_OK, RUNNING, STOPPED,
                                          SampleCheck, SupervisedArm, Supervisor, SupervisorConfig,
                                          fallback_config)

T = 0.01
G = Gains(kp=100.0, kd=10.0, k_int=20.0)


def arm(law="torque", limit=50.0, **cfg):
    ctl = ArmController([JointConfig(law=law, gains=G, period=T, effort_limit=limit, name="j1")])
    cfg = {"tracking_limit": math.inf, "limit_margin": 0.0, "degraded_tracking": 0.0, **cfg}
    sup = Supervisor(SupervisorConfig(period=T, **cfg), ["j1"], [-1.0], [1.0])
    return SupervisedArm(ctl, sup)


def step(a, k, est=EST_OK, q=0.0, qd=0.0, tau=0.0, age=0.0):
    return a.update(SampleCheck(k * T, est, age), [q], [0.0], [qd], [0.0], tau_est=[tau], tau_ff=[0.0])


def test_estimate_fault_after_estimate_periods_consecutive_samples_then_latched():
    a = arm(estimate_periods=2)
    step(a, 0)
    _, s = step(a, 1, EST_MISSING)
    assert s.state == RUNNING  # one missing sample: integral held, no fault yet
    _, s = step(a, 2, EST_MISSING)
    assert s.state == DEGRADED and s.trigger == "estimate" and s.level == 2
    assert "estimate missing for 2 periods (since t = 0.010 s)" in s.reason and s.since == pytest.approx(0.02)
    for k in range(3, 50):  # good estimates again: the fault does not clear by itself
        _, s = step(a, k)
    assert s.state == DEGRADED
    ok, _ = a.rearm(0.5)
    assert ok and a.supervisor.state == RUNNING and "re-armed by ~/rearm" in a.supervisor.status.reason


def test_one_invalid_estimate_is_the_estimate_fault_by_default():
    """An invalid estimate (an implausible wrench) is the fault on its first sample (invalid_periods 1): the
    +50 N·m offset step is rejected on its first sample and accepted from the next on (the rate check compares
    with the last plausible sample), so waiting for a second one let the loop act on the offset."""
    a = arm(estimate_periods=2)
    step(a, 0)
    _, s = step(a, 1, EST_INVALID)
    assert s.state == DEGRADED and "estimate invalid for 1 period (since t = 0.010 s)" in s.reason
    a = arm(estimate_periods=2, invalid_periods=2)
    step(a, 0)
    _, s = step(a, 1, EST_INVALID)
    assert s.state == RUNNING
    _, s = step(a, 2, EST_INVALID)
    assert s.state == DEGRADED and "estimate invalid for 2 periods" in s.reason


def test_the_transferred_integral_is_its_slow_part():
    """transfer_filter: a steady integral is transferred whole (the command continuous); what a fault drove into
    it within the last samples before the switch only by its low-pass share."""
    a = arm(transfer_time=0.05, estimate_periods=1, transfer_filter=0.05)
    a.controller.joints[0].state.integral = 7.0  # e.g. friction compensation, steady for 4 s
    for k in range(400):
        outs, _ = step(a, k, qd=0.1, tau=10.0)  # tau_des = 100·0.1 = tau_est: the integral stays
    before = outs[0].command
    assert outs[0].integral == pytest.approx(7.0)
    outs, s = step(a, 400, EST_INVALID, qd=0.1)
    assert s.state == DEGRADED and outs[0].command == pytest.approx(before)  # no bump: 10 + 7
    b = arm(transfer_time=0.05, estimate_periods=1, transfer_filter=0.05)
    for k in range(200):  # the integral steady at 0
        outs, _ = step(b, k, qd=0.1, tau=10.0)
    for k in range(200, 203):  # a fault drives it by T·20·(10 - (-40)) = 10 N·m per sample
        outs, _ = step(b, k, qd=0.1, tau=-40.0)
    assert outs[0].integral == pytest.approx(30.0)
    outs, _ = step(b, 203, EST_INVALID, qd=0.1)
    alpha, slow = 1 - math.exp(-T / 0.05), 0.0
    for x in (10.0, 20.0, 30.0):  # the low-pass of the integral's samples
        slow += alpha * (x - slow)
    assert outs[0].command == pytest.approx(10.0 + slow) and slow < 12.0  # not the 30 N·m the fault made


def test_degrade_drops_the_torque_loop_without_a_bump_and_ramps_the_integral_to_zero():
    a = arm(transfer_time=0.05, estimate_periods=1, transfer_filter=0.0)
    for k in range(10):  # tau_des = 100·0.1 = 10, tau_est 0: the integral grows by 20·T·10 = 2 per sample
        outs, _ = step(a, k, qd=0.1)
    i0 = outs[0].integral
    assert i0 == pytest.approx(20.0)
    before = outs[0].command
    outs, s = step(a, 10, EST_INVALID, qd=0.1)  # torque loop off from this sample
    assert s.state == DEGRADED
    assert outs[0].command == pytest.approx(10.0 + i0)  # the pd outer loop + the integral on its ramp (1.0)
    assert abs(outs[0].command - before) < 1e-9 + 0.0  # no bump
    outs, _ = step(a, 12, EST_OK, qd=0.1, tau=-1e6)  # the estimate is no longer used
    assert outs[0].command == pytest.approx(10.0 + i0 * (1 - 0.02 / 0.05))
    outs, _ = step(a, 20, EST_OK, qd=0.1, tau=-1e6)
    assert outs[0].command == pytest.approx(10.0)  # exactly the outer loop (eq 2.15) on the same gains
    assert a.controller.joints[0].state.integral == 0.0


def test_limit_cycle_detector_counts_net_saturated_time():
    a = arm(limit=5.0, saturation_time=0.1, saturation_fraction=0.4)  # 4 of the last 10 samples
    k = 0
    for k in range(40):  # saturated 1 of every 2 samples
        _, s = step(a, k, qd=1.0 if k % 2 else 0.0, q=0.0)
        if s.state != RUNNING:
            break
    assert s.state == DEGRADED and s.trigger == "saturation" and "j1 saturated on 4 of the last 10 periods" in s.reason
    assert k == 7  # samples 1, 3, 5, 7 saturated
    for k2 in range(k + 1, k + 5):  # steadily saturated on the fallback: 4 samples, stop
        _, s = step(a, k2, qd=1.0)
        assert s.state == (STOPPED if k2 == k + 4 else DEGRADED)
    assert s.trigger == "saturation" and "after: j1 saturated" in s.reason


def test_stop_holds_the_position_where_it_began_and_zero_mode_ramps_to_zero():
    a = arm(law="pd", tracking_limit=0.5, stop_mode="zero", zero_after=0.05, transfer_time=0.02)
    step(a, 0, q=0.1, qd=0.0)
    _, s = step(a, 1, q=0.2, qd=0.8)  # error 0.6 > 0.5 rad
    assert s.state == STOPPED and s.trigger == "tracking" and "j1 tracking error 0.6 rad > 0.5 rad" in s.reason
    outs, _ = step(a, 2, q=0.25, qd=0.8)  # held at 0.25 on pd: the desired motion is ignored
    assert outs[0].error == 0.0 and outs[0].command == pytest.approx(0.0)
    outs, _ = step(a, 3, q=0.24, qd=0.8)
    assert outs[0].command == pytest.approx(100 * 0.01 + 10 * 0.0)
    outs, _ = step(a, 7, q=0.24)  # held from t = 0.02: zero_after reached at t = 0.07, full command still
    assert outs[0].command == pytest.approx(1.0)
    outs, _ = step(a, 8, q=0.24)
    assert outs[0].command == pytest.approx(0.5)
    outs, _ = step(a, 9, q=0.24)
    assert outs[0].command == 0.0


def test_stale_sample_and_joint_limit_stop_emergency_stop_latches():
    a = arm(max_sample_age=0.1)
    _, s = step(a, 0, age=0.1)
    assert s.state == RUNNING
    _, s = step(a, 1, age=0.15)
    assert s.state == STOPPED and s.trigger == "stale_sample" and "0.150 s old > max_sample_age 0.1 s" in s.reason
    b = arm(limit_margin=0.05)
    _, s = step(b, 0, q=0.96)
    assert s.state == STOPPED and s.trigger == "joint_limit" and "within 0.05 rad of its limit 1" in s.reason
    c = arm()
    assert "stopped at" in c.supervisor.emergency_stop(0.0)
    assert c.supervisor.state == STOPPED and "already stopped" in c.supervisor.emergency_stop(0.1)
    assert c.supervisor.rearm(0.2)[0] and not c.supervisor.rearm(0.3)[0]


def test_rearm_window_clears_degraded_only_after_plausible_inputs():
    a = arm(estimate_periods=1, rearm_window=0.05)
    step(a, 0, EST_INVALID)
    assert a.supervisor.state == DEGRADED
    for k in range(1, 5):
        _, s = step(a, k)
    assert s.state == DEGRADED  # 0.03 s of good inputs
    _, s = step(a, 6)
    assert s.state == RUNNING and "re-armed after 0.05 s of plausible inputs" in s.reason
    b = arm(max_sample_age=0.1, rearm_window=0.01)
    step(b, 0, age=1.0)
    for k in range(1, 10):
        _, s = step(b, k)
    assert s.state == STOPPED  # a stop never re-arms by itself


def test_off_reactions_and_disabled():
    a = arm(estimate_periods=1, on_estimate="off")
    _, s = step(a, 0, EST_INVALID)
    assert s.state == RUNNING
    b = arm(estimate_periods=1, enabled=False)
    _, s = step(b, 0, EST_INVALID)
    assert s.state == RUNNING


def test_fallback_laws_and_config_errors():
    c = JointConfig(law="torque", outer="p", gains=G, name="j")
    assert fallback_config(c).law == "p"
    assert fallback_config(JointConfig(law="torque_tracking", name="j")).law == "pd"
    assert fallback_config(JointConfig(law="pid", name="j")).law == "pid"
    with pytest.raises(ValueError, match="on_estimate = 'panic'"):
        SupervisorConfig(on_estimate="panic")
    with pytest.raises(ValueError, match="stop_mode"):
        SupervisorConfig(stop_mode="coast")
    with pytest.raises(ValueError, match="tracking_limit"):
        SupervisorConfig(tracking_limit=-1.0)
    with pytest.raises(ValueError, match="max_sample_age"):
        SupervisorConfig(max_sample_age=math.nan)


def test_actuators_not_acting_stop_the_loop_and_freeze_its_integrators():
    """The driver's safety state refusing / stopped (arm_sim's brakes on): the loop stops with the reason; the
    torque integral no longer grows although the arm (braked) never reaches the desired position."""
    a = arm(transfer_time=0.02, estimate_periods=1)
    for k in range(5):
        outs, _ = step(a, k, qd=0.1)  # integral grows 2 N·m per sample
    sup = a.supervisor
    assert not sup.actuators(0.05, "waiting") and not sup.actuators(0.05, "running") and sup.state == RUNNING
    assert sup.actuators(0.05, "refusing", "2 publishers on effort_command")
    assert sup.state == STOPPED and sup.status.trigger == "actuator"
    assert sup.status.reason == "actuators not acting: driver refusing (2 publishers on effort_command)"
    for k in range(5, 100):  # braked: q stays 0, the desired 0.1 rad
        outs, s = step(a, k, qd=0.1)
    assert s.state == STOPPED and a.controller.joints[0].state.integral == 0.0
    assert outs[0].command == pytest.approx(0.0) and outs[0].integral == 0.0  # held where it stopped, ramp over
    b = arm(on_actuator="off")
    assert not b.supervisor.actuators(0.0, "stopped") and b.supervisor.state == RUNNING


def test_a_degraded_loop_that_loses_its_accuracy_stops_on_the_bound_derived_from_its_running_error():
    """degraded_tracking: a torque-law joint whose error on the fallback law passes 2x the largest it had while
    running (samples older than saturation_time) stops the loop with the reason; running, no bound applies."""
    a = arm(estimate_periods=1, saturation_time=0.05, degraded_tracking=2.0)  # 5 samples of delay
    for k in range(20):  # running, error up to 0.01 rad (a large error running is no fault: no bound)
        _, s = step(a, k, q=0.0, qd=0.01 if k < 10 else 0.002)
    for k in range(20, 25):  # the fault's first samples raise no bound: 0.3 rad within saturation_time
        _, s = step(a, k, q=0.0, qd=0.3)
    assert s.state == RUNNING
    _, s = step(a, 25, EST_INVALID, q=0.0, qd=0.015)
    assert s.state == DEGRADED  # 0.015 <= 2 x 0.01
    _, s = step(a, 26, EST_OK, q=0.0, qd=0.021)
    assert s.state == STOPPED and s.trigger == "tracking"
    assert "j1 tracking error 0.021 rad on the fallback law > 2 x its largest while running (0.01 rad)" in s.reason
    b = arm(estimate_periods=1, degraded_tracking=0.0)
    step(b, 0)
    _, s = step(b, 1, EST_INVALID, qd=0.5)
    _, s = step(b, 2, EST_OK, qd=0.5)
    assert s.state == DEGRADED  # off
    c = arm(law="pd", estimate_periods=1, degraded_tracking=2.0)  # no torque law: the fallback is the law itself, not watched
    step(c, 0)
    c.supervisor.fault(0.01, "force", "degrade", "test")
    _, s = step(c, 2, qd=0.5)
    assert s.state == DEGRADED


def test_same_inputs_same_outputs():
    def run():
        a = arm(limit=20.0, saturation_time=0.05)
        rng = np.random.default_rng(3)
        out = []
        for k in range(100):
            est = EST_INVALID if 40 <= k < 45 else EST_OK
            outs, s = step(a, k, est, q=rng.normal(0, 0.1), qd=0.3, tau=rng.normal(0, 5))
            out.append((outs[0].command, s.state))
        return out
    assert run() == run()
