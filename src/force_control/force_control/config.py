"""The force_controller node's parameters (specs with ranges, units and descriptions) and their
translation into a :class:`~force_control.session.SessionConfig`. No node here, so tests
and offline tools read a params YAML exactly as the node does.

Units: forces N, torques N·m, positions rad, times s, k_int 1/s, damping and kd N·m·s/rad, kp
N·m/rad, pole and blend rad/s, stiffness N/m. Per-joint arrays are in URDF joint order.
"""
from __future__ import annotations

import math

import numpy as np

from basesense_ros.param_spec import Param
from basesense_ros.robot import robot_description_params
from force_control.contact import DEFAULT_SIGMA, SOLVES, STATIC_MODES, ContactEstimatorConfig
from force_control.cycle import FORCE_LAWS, THESIS_POLE
from force_control.laws import POLE_ON, ForceTask
from force_control.safety import STOP_ACTIONS, SafetyLimits
from force_control.schedules import SCHEDULES, ConstantSchedule, StaircaseSchedule, StepSchedule
from force_control.session import SessionConfig
from ft_estimator.plausibility import plausibility_config, plausibility_params
from joint_controllers.config import supervisor_config, supervisor_params
from joint_controllers.outer_loop import design, effective_inertia

# the gains each law reads (force_control.cycle.make_law); the others are ignored
LAW_GAINS = {"integral": ("k_int",), "damping": ("k_int", "damping"), "pole": ("k_int", "pole", "pole_on"),
             "explicit": ("k_int", "blend", "pole", "damping"), "implicit_pd": ("kp", "kd"),
             "implicit_torque": ("kp", "kd", "k_int")}
LIVE = ("force.", "safety.", "supervisor.", "plausibility.", "gravity_feedforward",
        "estimate_timeout")  # act from the next sample


def _sizes(value):
    if any(not v > 0 for v in value):
        return f"force.staircase.sizes must all be > 0 N, got {list(value)}"
    return None


def base_params() -> list[Param]:
    """Parameters known before the robot is loaded."""
    return [
        *robot_description_params(),
        Param("control_period", 0.008, "control period T of the discrete laws (the simulator's control_period)",
              1e-4, 1.0, unit="s", read_only=True),
        Param("command_delay", 1, "computation delay in periods assumed by the hold joints' outer-loop rule "
              "(arm_sim command_delay)", 0, 100, read_only=True),
        Param("gravity_feedforward", True, "add the model's gravity torque g(q) to every joint's command"),
        Param("estimate_timeout", 1.0, "wall-clock seconds a joint_states sample waits for its base_wrench and "
              "estimated_joint_torque before it is answered with the last ones received (a warning each "
              "time); 0 = wait forever", 0.0, 3600.0, unit="s"),
        Param("law", "pole", "force law: integral (eq 2.13), damping (eq 3.7), pole (eq 3.8), "
              "explicit (closed on the base-sensor contact force, ch. 5.2), implicit_pd / implicit_torque "
              "(eqs 3.9-3.12 setpoint tracked by PD without / with the base-sensor torque loop)",
              choices=FORCE_LAWS),
        Param("gains.k_int", 100.0, "integral gain of the torque loop (eq 2.13; all laws but implicit_pd)",
              0.0, 1e5, unit="1/s"),
        Param("gains.damping", 0.0, "velocity damping D of eq 3.7 (damping, explicit)", 0.0, 1e5, unit="N·m·s/rad"),
        Param("gains.pole", THESIS_POLE, "dominant pole a of eq 3.8 on tau_des (pole, explicit; 0 = none)",
              0.0, 1e5, unit="rad/s"),
        Param("gains.pole_on", "desired", "pole law: filter tau_des for both terms (desired) or the "
              "feed-forward only (feedforward, eq 3.8 read literally)", choices=POLE_ON),
        Param("gains.blend", THESIS_POLE, "explicit law: below this frequency the loop is closed on the contact "
              "force, above it on the joint-torque estimate", 1e-3, 1e5, unit="rad/s"),
        Param("gains.kp", 0.0, "implicit laws' Kp (joint stiffness; 0 = the shared outer-loop rule at the "
              "start configuration)", 0.0, 1e7, unit="N·m/rad"),
        Param("gains.kd", 0.0, "implicit laws' Kd (0 = the shared outer-loop rule)", 0.0, 1e5, unit="N·m·s/rad"),
        Param("task.frame", "tool0", "the contact point (URDF frame origin)", read_only=True),
        Param("task.direction", [0.0, 0.0, 0.0], "unit vector the arm pushes along (= minus the surface normal), "
              "sensor frame; zeros = the task joint's Jacobian column at the hold positions", -1.0, 1.0, length=3),
        Param("k_env", 50e3, "environment stiffness estimate of the implicit laws (eqs 3.9-3.12)", 1.0, 1e9,
              unit="N/m"),
        Param("tare_time", 1.0, "tare phase before the force task: every joint held, the mean wrench and "
              "position of its second half are the contact estimate's tare", 0.016, 60.0, unit="s"),
        Param("hold.at_first_sample", True, "hold the non-task joints at the first measured position (false: "
              "at hold.positions)"),
        Param("contact.static", "model_tare", "how the arm's own static wrench is removed from the base wrench "
              "(force_control.contact)", choices=STATIC_MODES),
        Param("contact.solve", "auto", "contact force fit (auto = along the surface normal)", choices=SOLVES),
        Param("contact.sigma", list(DEFAULT_SIGMA), "per-axis base-sensor noise, weights of the fit (only ratios "
              "matter)", 1e-9, 1e6, length=6, unit="N, N·m"),
        Param("force.schedule", "step", "desired force: constant, step (Figs 3.7-3.9) or staircase (resolution "
              "ladders)", choices=SCHEDULES),
        Param("force.constant", 0.0, "constant desired force", -1e4, 1e4, unit="N"),
        Param("force.step.size", 10.0, "step: desired force after the step", -1e4, 1e4, unit="N"),
        Param("force.step.time", 0.1, "step: time of the step after the tare", 0.0, 1e6, unit="s"),
        Param("force.step.before", 0.0, "step: desired force before the step", -1e4, 1e4, unit="N"),
        Param("force.staircase.sizes", [0.1, 1.0], "staircase: ladder sizes in order, one ladder each", 1e-6, 1e4,
              unit="N", check=_sizes),
        Param("force.staircase.base", 5.0, "staircase: base level", 0.0, 1e4, unit="N"),
        Param("force.staircase.ramp", 1.0, "staircase: ramp time 0 -> base", 0.0, 1e4, unit="s"),
        Param("force.staircase.start", 3.0, "staircase: first ladder starts (>= ramp)", 0.0, 1e4, unit="s"),
        Param("force.staircase.hold", 5.0, "staircase: duration of each hold", 1e-3, 1e4, unit="s"),
        Param("force.staircase.holds", 8, "staircase: holds per ladder (base, base + size, ...)", 2, 1000),
        Param("safety.enabled", True, "safe contact: torque limit, stop on over-force, on "
              "contact lost and on no contact"),
        Param("safety.force_limit", 100.0, "stop when the contact force exceeds this", 1e-3, 1e5, unit="N"),
        Param("safety.over_time", 0.0, "for at least this long", 0.0, 1e3, unit="s"),
        Param("safety.torque_limit", 1e5, "clip every task-joint command at ±this", 1e-6, 1e5, unit="N·m"),
        Param("safety.contact_threshold", 0.5, "contact is a force at least this", 0.0, 1e4, unit="N"),
        Param("safety.loss_time", 1.0, "stop when contact (once established) is lost for longer than this",
              0.0, 1e4, unit="s"),
        Param("safety.acquire_time", 0.0, "stop if no contact within this after the tare (0 = never)", 0.0, 1e6,
              unit="s"),
        Param("safety.in_contact_at_start", False, "count contact as established from the start"),
        Param("safety.stop_action", "zero", "while stopped: zero = feed-forward only, hold = last command",
              choices=STOP_ACTIONS),
    ] + supervisor_params()


def robot_params(model) -> list[Param]:
    """Parameters that need the robot's model: the joint order and limits, the task joint, the hold
    positions, and the contact estimate's wrench plausibility ``plausibility.*`` (ft_estimator's
    parameters, :func:`ft_estimator.plausibility.plausibility_params`: the same names, ranges and
    defaults, the payload allowance's default this model's moving mass; ``plausibility.window`` is
    ft_estimator's diagnostics latch and unused here: the supervisor latches)."""
    return _robot_params(model) + [p for p in plausibility_params(model) if p.name != "plausibility.window"]


def _robot_params(model) -> list[Param]:
    """The parameters that need the robot model: joint order, effort limits (URDF order), the task joint and the hold
    positions, defaulted from the URDF."""
    names = model.joint_names
    n = len(names)
    effort = [j.effort for j in model.joints]
    q = [float(np.clip(0.0, j.lower, j.upper)) for j in model.joints]

    def positions(value):
        bad = [(nm, v) for nm, v, j in zip(names, value, model.joints) if not j.lower <= v <= j.upper]
        return f"hold.positions outside the URDF limits: {bad}" if bad else None

    return [
        Param("joint_order", list(names), "order of the values in effort_command (names of URDF joints)",
              length=n, read_only=True,
              check=lambda v: None if sorted(v) == sorted(names) else f"joint_order must be a permutation of {names}"),
        Param("effort_limits", effort, "output saturation per joint (URDF order)", 1e-6, 1e5, length=n, unit="N·m"),
        Param("task.joint", names[0], "the force-controlled joint", choices=tuple(names), read_only=True),
        Param("hold.positions", q, "hold positions (URDF order) when hold.at_first_sample is false; also the "
              "configuration of the outer-loop rule and of task.direction", -1e3, 1e3, length=n, unit="rad",
              check=positions),
    ]


def law_gains(values: dict) -> dict:
    """The gains dict of the selected law (force_control.cycle.make_law keys); kp/kd 0 left to the rule."""
    out = {}
    for key in LAW_GAINS[values["law"]]:
        v = values[f"gains.{key}"]
        if key in ("kp", "kd") and v == 0.0:
            continue
        out[key] = v
    return out


def schedule(values: dict):
    """The desired-force schedule the ``force.*`` parameter values describe (ConstantSchedule, StepSchedule or
    StaircaseSchedule)."""
    kind = values["force.schedule"]
    if kind == "constant":
        return ConstantSchedule(values["force.constant"])
    if kind == "step":
        return StepSchedule(values["force.step.size"], values["force.step.time"], values["force.step.before"])
    return StaircaseSchedule(tuple(float(s) for s in values["force.staircase.sizes"]), values["force.staircase.base"],
                             values["force.staircase.ramp"], values["force.staircase.start"],
                             values["force.staircase.hold"], int(values["force.staircase.holds"]))


def safety(values: dict) -> SafetyLimits | None:
    """The SafetyLimits of the ``safety.*`` parameter values, or None when ``safety.enabled`` is false (an
    ``acquire_time`` of 0 means never)."""
    if not values["safety.enabled"]:
        return None
    acquire = values["safety.acquire_time"]
    return SafetyLimits(force_limit=values["safety.force_limit"], torque_limit=values["safety.torque_limit"],
                        contact_threshold=values["safety.contact_threshold"], loss_time=values["safety.loss_time"],
                        over_time=values["safety.over_time"], acquire_time=acquire if acquire > 0 else math.inf,
                        in_contact_at_start=values["safety.in_contact_at_start"],
                        stop_action=values["safety.stop_action"])


def hold_gains(model, q, period: float, delay: int) -> tuple[tuple[float, float], ...]:
    """(kp, kd) of every joint by the shared outer-loop rule at configuration q (outer_loop.design),
    as the offline bench holds joints 2-5."""
    out = []
    for j in range(model.nq):
        d = design(effective_inertia(model, q, j), period, delay)
        out.append((float(d.kp), float(d.kd)))
    return tuple(out)


def session_config(values: dict, model, q_start, rule=None) -> SessionConfig:
    """The SessionConfig of the parameters for a run whose first sample is at ``q_start`` (rad, URDF
    order). ``rule``: precomputed :func:`hold_gains` at the hold positions. ValueError with the reason
    if the combination is invalid."""
    names = model.joint_names
    joint = names.index(values["task.joint"])
    q_hold = np.asarray(q_start if values["hold.at_first_sample"] else values["hold.positions"], dtype=float)
    period = values["control_period"]
    rule = hold_gains(model, q_hold, period, values["command_delay"]) if rule is None else rule
    d = np.asarray(values["task.direction"], dtype=float)
    if not np.any(d):
        J = model.frame_jacobian(q_hold, values["task.frame"])[:3]
        col = J[:, joint]
        if np.linalg.norm(col) < 1e-9:
            raise ValueError(f"task.direction: {values['task.joint']} does not move {values['task.frame']} at the "
                             "hold positions; give task.direction")
        d = col / np.linalg.norm(col)
    task = ForceTask(tuple(float(x) for x in d), (joint,), values["task.frame"])
    contact = ContactEstimatorConfig(static=values["contact.static"], solve=values["contact.solve"],
                                     frame=values["task.frame"], normal=tuple(float(x) for x in -task.d),
                                     sigma=tuple(float(s) for s in values["contact.sigma"]))
    return SessionConfig(
        law=values["law"], gains=law_gains(values), task=task,
        effort_limits=tuple(float(x) for x in values["effort_limits"]), period=period, schedule=schedule(values),
        hold_gains=rule, hold_positions=None if values["hold.at_first_sample"] else tuple(q_hold.tolist()),
        tare_time=values["tare_time"], contact=contact, limits=safety(values), k_env=values["k_env"],
        supervisor=supervisor_config(values), plausibility=plausibility_config(values),
        outer=rule[joint], gravity_feedforward=values["gravity_feedforward"])
