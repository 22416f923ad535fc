"""The actuator side's command gate (watchdog, publisher refusal, emergency stop latch) and the brake
model, without ROS. The brake is checked against the closed form of a Coulomb brake on one joint with
Pinocchio's joint-space inertia (an independent model of the arm)."""
import numpy as np
import pytest

from arm_sim.actuator_gate import (BRAKE_SOLVER_ITERATIONS, ERROR, OK, REFUSING, RUNNING, STOPPED, WAITING,
                                   CommandGate, braked)
from arm_sim.config import offline_config
from arm_sim.simulator import ArmSimulator

T = 0.008


def test_waiting_until_the_first_command_then_the_watchdog_latches_after_the_timeout():
    gate = CommandGate(0.1)
    assert gate.state == WAITING and gate.safe and gate.status.level == OK
    assert not gate.tick(1.0), "no watchdog before the first command: nothing to stop yet"
    assert gate.command(1.0) and gate.state == RUNNING and not gate.safe
    for k in range(1, 13):  # 12 periods = 0.096 s without a command: still running
        assert not gate.tick(1.0 + k * T)
    assert gate.tick(1.0 + 13 * T)  # 0.104 s > 0.1 s
    assert gate.state == STOPPED and gate.safe and gate.status.level == ERROR
    assert "no valid effort_command for 0.104 s" in gate.status.reason and "last at t = 1.000 s" in gate.status.reason
    assert gate.status.since == pytest.approx(1.104)
    assert not gate.command(1.2) and gate.state == STOPPED, "latched: a late command does not clear it"
    ok, text = gate.rearm(1.3)
    assert ok and gate.state == WAITING and gate.safe and "watchdog" in text
    assert not gate.tick(5.0), "re-armed: the watchdog waits for a fresh command"
    assert gate.command(5.0) and gate.state == RUNNING


def test_lockstep_has_no_watchdog():
    gate = CommandGate(None)
    gate.command(0.0)
    assert not gate.tick(100.0) and gate.state == RUNNING


def test_a_second_publisher_is_an_error_and_commands_are_refused_until_one_is_left():
    gate = CommandGate(0.1)
    gate.command(0.0)
    assert gate.publishers(2, ["/joint_controller", "/stray"], 0.5)
    assert gate.state == REFUSING and gate.safe and gate.status.level == ERROR
    assert gate.status.reason.startswith("2 publishers on effort_command (/joint_controller, /stray)")
    assert not gate.command(0.6)
    assert not gate.tick(5.0), "refusing is not running: the watchdog does not stop a refusing arm"
    assert gate.publishers(1, [], 1.0) and gate.state == WAITING and gate.status.level == OK
    assert gate.command(1.1) and gate.state == RUNNING


def test_a_name_told_after_the_match_changes_the_words_not_the_start_of_the_refusal():
    gate = CommandGate(0.1)
    gate.command(0.0)
    gate.publishers(2, ["/joint_controller", "_NODE_NAMESPACE_UNKNOWN_/_NODE_NAME_UNKNOWN_"], 0.5)
    assert gate.publishers(2, ["/joint_controller", "/stray"], 0.7), "the new words are a change to publish"
    assert gate.state == REFUSING and gate.status.since == 0.5
    assert gate.status.reason.startswith("2 publishers on effort_command (/joint_controller, /stray)")
    assert not gate.publishers(2, ["/joint_controller", "/stray"], 0.8)
    assert gate.publishers(3, ["/a", "/b", "/c"], 0.9) and gate.status.since == 0.9


def test_without_refusal_several_publishers_are_reported_at_error_and_commands_applied():
    gate = CommandGate(0.1, refuse_multiple=False)
    gate.command(0.0)
    gate.publishers(3, ["/a", "/b", "/c"], 0.1)
    assert gate.state == RUNNING and gate.status.level == ERROR and "3 publishers" in gate.status.reason
    assert gate.command(0.2)
    gate.publishers(1, [], 0.3)
    assert gate.status.level == OK


def test_emergency_stop_latches_until_rearm_and_rearm_refuses_while_two_publish():
    gate = CommandGate(0.1)
    gate.command(0.0)
    assert gate.emergency_stop(0.5, "emergency stop (test)").startswith("stopped at t = 0.500 s")
    assert gate.state == STOPPED and gate.status.reason == "emergency stop (test); latched until ~/rearm"
    assert gate.emergency_stop(0.6).startswith("already stopped: emergency stop (test)")
    gate.publishers(2, [], 0.7)
    assert gate.state == STOPPED, "a stop stays a stop whatever else happens"
    ok, _ = gate.rearm(0.8)
    assert ok and gate.state == REFUSING
    assert gate.rearm(0.9) == (False, "nothing to re-arm: state refusing")


def test_a_reset_of_the_clock_restarts_the_watchdog_window():
    gate = CommandGate(0.1)
    gate.command(5.0)
    gate.clock_restarted(0.0)
    assert not gate.tick(0.05) and gate.tick(0.11)


def _puma(**overrides):
    cfg, model = offline_config("config/puma550.yaml", encoder_resolution=[0.0] * 5, **overrides)
    return ArmSimulator(cfg), model


STRETCHED = [0.0, -0.5, -1.0, 0.3, 0.2]  # joints 2-5 loaded by gravity


def test_zero_effort_lets_the_loaded_arm_fall_and_the_brakes_hold_it():
    fallen, _ = _puma(initial_positions=STRETCHED, **{"payload.mass": 5.0, "payload.attached": True})
    held, model = _puma(initial_positions=STRETCHED, **{"payload.mass": 5.0, "payload.attached": True})
    held.set_solver_iterations(BRAKE_SOLVER_ITERATIONS)
    held.config.friction = braked(held.config.friction, [j.effort for j in model.joints])
    for _ in range(125):  # 1 s
        a, b = fallen.advance(np.zeros(5)), held.advance(np.zeros(5))
    assert np.abs(a.true_position - STRETCHED).max() > 0.5, "without brakes the arm falls"
    assert np.abs(b.true_position - STRETCHED).max() < 1e-8
    assert np.abs(b.true_velocity).max() < 1e-8


def test_a_brake_slows_a_moving_joint_as_a_coulomb_torque_on_its_inertia():
    """Joint 1 at 2 rad/s, frictionless, brake 20 N·m, the other joints braked: w(t) = w0 - T t / I with
    I = M11(q) + rotor inertia from Pinocchio's mass matrix; then it stays stopped."""
    sim, model = _puma(initial_positions=STRETCHED, **{f"friction.joint_{i}.model": "none" for i in range(1, 6)})
    torque = np.array([20.0, 200.0, 200.0, 50.0, 50.0])
    sim.set_solver_iterations(BRAKE_SOLVER_ITERATIONS)
    sim.config.friction = braked(sim.config.friction, torque)
    w0 = 2.0
    sim.world.reset(np.array(STRETCHED), np.array([w0, 0, 0, 0, 0]))
    inertia = model.mass_matrix(np.array(STRETCHED))[0, 0] + model.joints[0].rotor_inertia
    stop_time = w0 * inertia / torque[0]  # 0.49 s
    for k in range(1, 50):
        s = sim.advance(np.zeros(5))
        assert s.true_velocity[0] == pytest.approx(w0 - torque[0] * k * T / inertia, rel=1e-9)
        assert np.abs(s.true_velocity[1:]).max() < 1e-12
    for _ in range(int(stop_time / T) + 10 - 49):
        s = sim.advance(np.zeros(5))
    assert s.true_velocity[0] == 0.0
    # semi-implicit Euler (position from the new velocity) travels w0·dt/2 less than the exact
    # w0²·I/(2T); the last step, where the brake's stiction takes over, is good to a·dt²
    dt = sim.config.physics_dt
    travel = s.true_position[0] - STRETCHED[0]
    assert travel == pytest.approx(w0 ** 2 * inertia / (2 * torque[0]) - w0 * dt / 2, abs=torque[0] / inertia * dt ** 2)
