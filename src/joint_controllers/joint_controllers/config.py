"""The joint_controller node's parameters (specs with ranges and descriptions) and their translation
into controller configs and a trajectory. No rclpy here beyond the Param specs' plain data, so the
offline tools (tuning, evaluation) read a params YAML exactly as the node does.

Per-joint arrays (``effort_limits``, ``integral_limits``) are in URDF joint order, as in arm_sim;
``effort_command`` values are in ``joint_order``. Positions in rad, torques in N·m, times in s.
"""
from __future__ import annotations

import math

import numpy as np

from basesense_ros.param_spec import Param, flatten
from basesense_ros.robot import load_model, robot_description_params
from basesense_ros.payload import payload_params
from joint_controllers import laws, outer_loop, supervisor as sv
from joint_controllers.laws import GAIN_RANGES, Gains, JointConfig
from joint_controllers.trajectories import TYPES, TrajectorySpec


def base_params() -> list[Param]:
    """Parameters known before the robot is loaded."""
    return [
        *robot_description_params(),
        Param("control_period", 0.008, "control period T of the discrete laws (the simulator's control_period)",
              1e-4, 1.0, unit="s"),
        Param("command_delay", 1, "computation delay in periods assumed by the default outer-loop rule "
              "(arm_sim command_delay)", 0, 100, read_only=True),
        Param("gravity_feedforward", True, "add the model's gravity torque g(q) to every joint's command "
              "(same for every controller of a comparison)"),
        Param("feedforward_in_loop", False, "torque laws: the feed-forward is part of tau_des (estimate "
              "includes gravity: static/dynamic modes) instead of added outside the loop (tare mode)"),
        Param("anti_windup", "clamp", "integrator anti-windup: clamp = conditional integration up to the "
              "saturation point; none = always integrate", choices=laws.ANTI_WINDUP),
        Param("pole_on", "feedforward", "torque_tracking eq 3.8 dominant pole on the feed-forward only "
              "(literal eq 3.8) or on tau_des (both terms)", choices=laws.POLE_ON),
        Param("estimate_timeout", 1.0, "wall-clock seconds a joint_states sample waits for its "
              "estimated_joint_torque before it is answered with the torque loops' integral held (a "
              "warning each time; keeps a lockstep graph from stalling when the estimator missed a "
              "sample, e.g. the first one at start-up); 0 = wait forever", 0.0, 3600.0, unit="s"),
        Param("trajectory.type", "hold", "desired motion (setpoint: track the desired positions and "
              "velocities received on joint_setpoint)", choices=TYPES),
        Param("trajectory.joints", ["joint_1"], "joints the trajectory moves (the others hold their first "
              "measured position; not used by setpoint, whose messages name their joints)"),
        Param("trajectory.amplitude", [0.0], "amplitude per moving joint (one value = all): rad; "
              "torque_triangle N·m", -1e4, 1e4),
        Param("trajectory.speed", [0.0], "triangle / torque_triangle slope per moving joint: rad/s or N·m/s "
              "(0 = use frequency)", -1e4, 1e4),
        Param("trajectory.frequency", [0.0], "sine / triangle frequency per moving joint", 0.0, 1e3, unit="Hz"),
        Param("trajectory.offset", [0.0], "torque_triangle constant offset per moving joint", -1e4, 1e4,
              unit="N·m"),
        Param("trajectory.start_time", 0.0, "motion start after the first joint_states sample", 0.0, 1e6,
              unit="s"),
        Param("trajectory.circle.start_on_circle", True, "circle: the start point is on the circle (centre = "
              "start − radius·u) instead of trajectory.circle.centre"),
        Param("trajectory.circle.centre", [0.0, 0.0, 0.0], "circle centre in the sensor frame (when not "
              "start_on_circle)", -10.0, 10.0, length=3, unit="m"),
        Param("trajectory.circle.radius", 0.015, "circle radius", 1e-6, 10.0, unit="m"),
        Param("trajectory.circle.speed", 0.0, "tangential speed (negative: clockwise about the normal); the "
              "thesis' 0.166 rev/min at 15 mm is 2.61e-4 m/s", -10.0, 10.0, unit="m/s"),
        Param("trajectory.circle.normal", [0.0, 0.0, 0.0], "circle plane normal in the sensor frame (zeros = "
              "axis of the first moving joint at the start)", -1.0, 1.0, length=3),
        Param("trajectory.circle.frame", "tool0", "frame that draws the circle"),
        Param("trajectory.setpoint.velocity_timeout", 0.1, "setpoint: a joint_setpoint's velocities are used "
              "for this long after it arrived (trajectory time), then zero, so a stream that stops "
              "mid-motion leaves the arm holding its last position (0 = until the next setpoint)",
              0.0, 1e6, unit="s"),
        Param("trajectory.setpoint.max_lead", 1.0, "setpoint: a joint_setpoint stamped up to this far after the "
              "last joint_states sample takes effect at the first sample at or after its stamp (senders that "
              "stream ahead are followed sample by sample); unstamped (0), past or farther stamps act at once",
              0.0, 1e6, unit="s"),
        Param("trajectory.setpoint.wait", False, "setpoint, lockstep: answer a sample only once a joint_setpoint "
              "stamped at or after it has arrived (one naming no joints just marks how far the stream has "
              "come), so a sender that streams ahead is followed the same way whatever the machine load; "
              "if the sender stops, so does the loop"),
        *payload_params(),  # the accepted payload: in the gravity feed-forward (basesense_ros.payload)
    ] + supervisor_params()


def supervisor_params() -> list[Param]:
    """The ``supervisor.*`` parameters (:mod:`joint_controllers.supervisor`), shared by joint_controller and
    force_controller; they act from the next sample."""
    d = sv.SupervisorConfig()
    react = "reaction: degrade (torque loop off, fallback law), stop (latched safe stop) or off"
    return [
        Param("supervisor.enabled", d.enabled, "run the safety supervisor's triggers (the emergency stop "
              "works either way)"),
        Param("supervisor.estimate_periods", d.estimate_periods, "consecutive samples whose torque estimate is "
              "missing or invalid (every effort NaN) before the estimate fault", 1, 1000),
        Param("supervisor.invalid_periods", d.invalid_periods, "of those, invalid ones (ft_estimator's mark of an "
              "implausible wrench: a reading the arm cannot produce, never a transport hiccup) that make the "
              "estimate fault", 1, 1000),
        Param("supervisor.max_sample_age", d.max_sample_age, "a sample older than this (the newest sample's stamp "
              "minus its own: realtime mode) is never commanded and stops the loop; 0 = off", 0.0, 3600.0,
              unit="s"),
        Param("supervisor.saturation_time", d.saturation_time, "window of the limit-cycle detector: a joint "
              "whose command is at its effort limit on saturation_fraction of the samples of this window is "
              "the saturation fault", 1e-4, 3600.0, unit="s"),
        Param("supervisor.saturation_fraction", d.saturation_fraction, "fraction of the window's samples at the "
              "effort limit that makes the saturation fault", 1e-3, 1.0),
        Param("supervisor.tracking_limit", 0.0, "|desired - measured| position of any joint above this is the "
              "tracking fault (0 = off)", 0.0, 1e3, unit="rad"),
        Param("supervisor.limit_margin", d.limit_margin, "a joint within this of a URDF position limit is the joint-limit "
              "fault (0 = off)", 0.0, 10.0, unit="rad"),
        Param("supervisor.on_estimate", d.on_estimate, f"estimate fault {react}", choices=sv.REACTIONS),
        Param("supervisor.on_saturation", d.on_saturation, f"saturation fault {react}", choices=sv.REACTIONS),
        Param("supervisor.on_stale_sample", d.on_stale_sample, f"stale-sample fault {react}", choices=sv.REACTIONS),
        Param("supervisor.on_tracking", d.on_tracking, f"tracking fault {react}", choices=sv.REACTIONS),
        Param("supervisor.on_joint_limit", d.on_joint_limit, f"joint-limit fault {react}", choices=sv.REACTIONS),
        Param("supervisor.on_actuator", d.on_actuator, "actuator fault (the driver's safety_state refusing or "
              f"stopped: the commands do not act) {react}", choices=sv.REACTIONS),
        Param("supervisor.stop_mode", d.stop_mode, "stopped: hold = hold the position on the fallback law (IEC "
              "60204-1 category 2); zero = hold for zero_after, then ramp the effort to zero (category 1, for "
              "an arm whose brakes take over)", choices=sv.STOP_MODES),
        Param("supervisor.transfer_time", d.transfer_time, "the torque integral (and a zero stop's effort) ramps "
              "linearly to zero over this, so switching the loop off makes no bump", 0.0, 60.0, unit="s"),
        Param("supervisor.transfer_filter", d.transfer_filter, "time constant of the low-pass of the torque "
              "integral whose value is transferred (ramped) at the switch: the integral's slow part (friction, "
              "model error) without what a fault drove into it just before it was caught; 0 = the integral as "
              "it is", 0.0, 60.0, unit="s"),
        Param("supervisor.zero_after", d.zero_after, "stop_mode zero: time held before the effort ramps to zero",
              0.0, 3600.0, unit="s"),
        Param("supervisor.degraded_tracking", d.degraded_tracking, "degraded: a torque-loop joint whose "
              "|desired - measured| passes this many times the largest it had while running stops the loop (the "
              "fallback law cannot hold the accuracy the loop had); 0 = off", 0.0, 1e6),
        Param("supervisor.rearm_window", d.rearm_window, "a degraded loop re-arms itself after this long with "
              "every estimate valid and no joint saturated; 0 = only by ~/rearm (a stop always needs ~/rearm)",
              0.0, 3600.0, unit="s"),
    ]


def supervisor_config(values: dict, period: float | None = None) -> sv.SupervisorConfig:
    """The SupervisorConfig of the ``supervisor.*`` values (``period``: the control period, default
    ``control_period``)."""
    return sv.SupervisorConfig(
        enabled=bool(values["supervisor.enabled"]),
        period=float(values["control_period"] if period is None else period),
        estimate_periods=int(values["supervisor.estimate_periods"]),
        invalid_periods=int(values["supervisor.invalid_periods"]),
        max_sample_age=float(values["supervisor.max_sample_age"]),
        saturation_time=float(values["supervisor.saturation_time"]),
        saturation_fraction=float(values["supervisor.saturation_fraction"]),
        tracking_limit=float(values["supervisor.tracking_limit"]) or math.inf,
        limit_margin=float(values["supervisor.limit_margin"]),
        on_estimate=values["supervisor.on_estimate"], on_saturation=values["supervisor.on_saturation"],
        on_stale_sample=values["supervisor.on_stale_sample"], on_tracking=values["supervisor.on_tracking"],
        on_joint_limit=values["supervisor.on_joint_limit"], on_actuator=values["supervisor.on_actuator"],
        stop_mode=values["supervisor.stop_mode"],
        transfer_time=float(values["supervisor.transfer_time"]),
        transfer_filter=float(values["supervisor.transfer_filter"]), zero_after=float(values["supervisor.zero_after"]),
        rearm_window=float(values["supervisor.rearm_window"]),
        degraded_tracking=float(values["supervisor.degraded_tracking"]))


def supervisor(values: dict, model, period: float | None = None) -> sv.Supervisor:
    """A :class:`~joint_controllers.supervisor.Supervisor` of the values on ``model``'s joints and position
    limits (URDF order)."""
    return sv.Supervisor(supervisor_config(values, period), model.joint_names,
                         [j.lower for j in model.joints], [j.upper for j in model.joints])


def default_gains(model, period: float, delay: int) -> list[Gains]:
    """Outer-loop rule (outer_loop.design) per joint at a reference configuration (zeros clipped into
    the limits), used when no tuned gains are given."""
    q = np.clip(np.zeros(len(model.joints)), [j.lower for j in model.joints], [j.upper for j in model.joints])
    out = []
    for i in range(len(model.joints)):
        d = outer_loop.design(outer_loop.effective_inertia(model, q, i), period, delay)
        out.append(Gains(kp=round(d.kp, 3), kd=round(d.kd, 3)))
    return out


def robot_params(model, period: float = 0.008, delay: int = 1) -> list[Param]:
    """Per-joint parameters, defaulted from the URDF and the outer-loop rule."""
    names = model.joint_names
    n = len(names)
    effort = [j.effort for j in model.joints]
    params = [
        Param("joint_order", list(names), "order of the values in effort_command (names of URDF joints)",
              length=n, read_only=True,
              check=lambda v: None if sorted(v) == sorted(names) else f"joint_order must be a permutation of {names}"),
        Param("effort_limits", effort, "output saturation per joint (URDF order)", 1e-6, 1e5, length=n, unit="N·m"),
        Param("integral_limits", effort, "bound of each joint's integral term (URDF order)", 0.0, 1e5,
              length=n, unit="N·m"),
    ]
    defaults = default_gains(model, period, delay)
    for name, g in zip(names, defaults):
        params += [
            Param(f"controller.{name}", "pd", f"control law of {name}", choices=laws.LAWS),
            Param(f"outer_loop.{name}", "pd", f"outer loop of the torque law of {name}: pd (eq 2.15) or p "
                  "(eq 2.21)", choices=laws.OUTER_LOOPS),
        ]
        for gain, (low, high, unit, meaning) in GAIN_RANGES.items():
            params.append(Param(f"gains.{name}.{gain}", float(getattr(g, gain)), f"{meaning}, {name}",
                                low, high, unit=unit))
    return params


def joint_configs(values: dict, model) -> list[JointConfig]:
    """Controller configs in URDF joint order; GainError (a ValueError) with the reason if invalid."""
    out = []
    for i, name in enumerate(model.joint_names):
        gains = Gains(**{g: float(values[f"gains.{name}.{g}"]) for g in GAIN_RANGES})
        out.append(JointConfig(
            law=values[f"controller.{name}"], gains=gains, period=float(values["control_period"]),
            effort_limit=float(values["effort_limits"][i]), outer=values[f"outer_loop.{name}"],
            anti_windup=values["anti_windup"], integral_limit=float(values["integral_limits"][i]),
            ff_in_loop=bool(values["feedforward_in_loop"]), pole_on=values["pole_on"], name=name))
    return out


def trajectory_spec(values: dict) -> TrajectorySpec:
    """The TrajectorySpec the ``trajectory.*`` parameter values describe (``trajectory.joints`` is ignored for hold
    and setpoint; a zero ``circle.normal`` means the first moving joint's axis)."""
    def tup(key):
        return tuple(float(x) for x in values[key])

    start_on = bool(values["trajectory.circle.start_on_circle"])
    normal = tup("trajectory.circle.normal")
    return TrajectorySpec(
        type=values["trajectory.type"],
        joints=tuple(values["trajectory.joints"]) if values["trajectory.type"] not in ("hold", "setpoint") else (),
        amplitude=tup("trajectory.amplitude"), speed=tup("trajectory.speed"),
        frequency=tup("trajectory.frequency"), offset=tup("trajectory.offset"),
        start_time=float(values["trajectory.start_time"]),
        circle_centre=None if start_on else tup("trajectory.circle.centre"),
        circle_radius=float(values["trajectory.circle.radius"]),
        circle_speed=float(values["trajectory.circle.speed"]),
        circle_normal=None if not any(normal) else normal,
        circle_frame=values["trajectory.circle.frame"],
        setpoint_velocity_timeout=float(values.get("trajectory.setpoint.velocity_timeout", 0.1)),
    )


def offline_values(params_file: str | None = None, node: str = "joint_controller", **overrides):
    """Parameter values from a ``--params-file`` YAML (and overrides by name) without ROS, with the
    node's specs and defaults; returns (values, model). ValueError with the reason if invalid."""
    import yaml


    given: dict = {}
    if params_file:
        with open(params_file) as f:
            doc = yaml.safe_load(f) or {}
        section = doc.get(node, doc.get("/**", {}))
        given = flatten(section.get("ros__parameters", {}))
    given.update(overrides)
    values = {p.name: p.default for p in base_params()}
    values.update({k: v for k, v in given.items() if k in values})
    model = load_model(values)
    specs = robot_params(model, float(values["control_period"]), int(values["command_delay"]))
    values.update({p.name: p.default for p in specs})
    values.update({k: v for k, v in given.items() if k in values})
    for spec in base_params() + specs:
        reason = spec.validate(values[spec.name])
        if reason:
            raise ValueError(reason)
    unknown = sorted(set(given) - set(values))
    if unknown:
        raise ValueError(f"unknown joint_controller parameters {unknown}")
    return values, model
