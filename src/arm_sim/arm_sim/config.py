"""The arm_sim node's parameters (specs with ranges and descriptions) and their translation into a
:class:`~arm_sim.simulator.SimConfig`. No rclpy here beyond the Param specs' plain data."""
from __future__ import annotations

import numpy as np

from arm_description.model import ArmModel
from arm_sim.actuator_gate import SAFE_EFFORTS
from arm_sim.environment import Surface
from arm_sim.friction import MODELS, make_friction
from arm_sim.hydraulics import ServoValve
from arm_sim.sensor_model import SensorModel
from arm_sim.simulator import SimConfig
from basesense_ros.param_spec import Param, flatten

MODES = ("lockstep", "free", "realtime")
ACTUATORS = ("electric", "hydraulic")


def base_params() -> list[Param]:
    """Parameters known before the robot is loaded."""
    return [
        Param("robot", "puma550", "robot name (puma550, titan2, testarm) or path to a URDF file", read_only=True),
        Param("mode", "lockstep", "lockstep: advance one control period per effort_command; free: as fast "
              "as possible; realtime: at wall-clock rate", choices=MODES, read_only=True),
        Param("physics_rate", 1000.0, "physics steps per second", 100.0, 20000.0, unit="Hz", read_only=True),
        Param("control_period", 0.008, "sample/command period", 0.0001, 1.0, unit="s", read_only=True),
        Param("command_delay", 1, "control periods between a command's arrival and its application "
              "(the computation delay of a real controller)", 0, 100, read_only=True),
        Param("actuator", "electric", "actuator type: hydraulic adds the servo-valve model",
              choices=ACTUATORS, read_only=True),
        Param("autostart", True, "lockstep: publish the first sample once effort_command has a publisher "
              "(otherwise wait for the ~/start service)", read_only=True),
        Param("autostart_subscribers", 1, "lockstep autostart: matched joint_states readers to wait for "
              "(e.g. estimator + controller + a recorder)", 1, 100, read_only=True),
        Param("command_timeout", 0.1, "free/realtime: no valid effort_command for this long (the arm's "
              "clock) after the first one -> the safe effort, latched until ~/rearm; 0 = no watchdog. Lockstep "
              "waits for each command and has none. 0.1 s is 12 PUMA / 14 Titan periods: one late command never "
              "trips it", 0.0, 10.0, unit="s", read_only=True),
        Param("safe_effort", "brake", "what the actuators do when stopped, refusing or waiting: brake = no "
              "actuator effort with each joint's holding brake on (brake_torque; the arm stays where it is, as "
              "a real arm's brakes on power loss); zero = no effort and no brake (a loaded arm falls under "
              "gravity: only for a gravity-balanced arm)", choices=SAFE_EFFORTS, read_only=True),
        Param("refuse_multiple_publishers", True, "refuse every effort_command while more than one publisher "
              "is on the topic (safe effort on), until one is left; false: report it at ERROR and apply "
              "the commands", read_only=True),
        Param("publish_ground_truth", True, "publish sim/ topics (true state, transmitted torque, contact)"),
        Param("sensor.frame", "base_ft_sensor", "frame_id of base_wrench", read_only=True),
        Param("sensor.noise_sigma", [0.0] * 6, "white-noise standard deviation per axis (Fx..Mz)",
              0.0, 1e4, length=6, unit="N, N·m"),
        Param("sensor.offset", [0.0] * 6, "constant offset per axis", -1e5, 1e5, length=6, unit="N, N·m"),
        Param("sensor.drift_rate", [0.0] * 6, "linear drift per axis", -1e3, 1e3, length=6, unit="N/s, N·m/s"),
        Param("sensor.bandwidth", 0.0, "first-order sensor bandwidth, 0 = ideal", 0.0, 1e5, unit="Hz"),
        Param("sensor.coupling", list(np.eye(6).ravel()), "6x6 coupling (calibration) matrix, row major",
              -10.0, 10.0, length=36),
        Param("seed", 0, "seed of the sensor noise", 0, 2**31 - 1),
        Param("surface.enabled", False, "enable the stiff planar surface (eq 3.1)"),
        Param("surface.point", [0.0, 0.0, 0.0], "a point of the surface plane, sensor frame", -10.0, 10.0,
              length=3, unit="m"),
        Param("surface.normal", [0.0, 0.0, 1.0], "surface normal pointing towards the arm", -1.0, 1.0, length=3),
        Param("surface.stiffness", 50e3, "K_env of eq 3.1", 0.0, 1e8, unit="N/m"),
        Param("surface.damping", 100.0, "b_env of eq 3.1", 0.0, 1e6, unit="N·s/m"),
        Param("payload.mass", 0.0, "payload mass at the payload link (attach/detach by service)",
              0.0, 1000.0, unit="kg"),
        Param("payload.attached", False, "payload attached at start"),
        Param("contacts_file", "", "YAML of external contacts on any link: scripted forces at points of links and "
              "sphere obstacles (arm_sim.contacts); empty = none", read_only=True),
    ]


def robot_params(model: ArmModel) -> list[Param]:
    """Per-joint parameters, defaulted from the URDF; arrays are in URDF joint order."""
    n = len(model.joints)
    names = model.joint_names
    params = [
        Param("joint_order", list(names), "order of the values in effort_command (names of URDF joints)",
              length=n, read_only=True,
              check=lambda v: None if sorted(v) == sorted(names) else f"joint_order must be a permutation of {names}"),
        Param("effort_limits", [j.effort for j in model.joints], "actuator saturation per joint",
              0.0, 1e5, length=n, unit="N·m"),
        Param("brake_torque", [j.effort for j in model.joints], "holding torque of each joint's brake "
              "(safe_effort brake); default the joint's effort limit, so the brake holds whatever the motor "
              "could", 0.0, 1e6, length=n, unit="N·m", read_only=True),
        Param("initial_positions", [0.0] * n, "configuration at start and after ~/reset", -100.0, 100.0,
              length=n, unit="rad"),
        Param("encoder_resolution", [0.0] * n, "encoder quantum per joint, 0 = exact", 0.0, 1.0,
              length=n, unit="rad"),
        Param("valve.dead_band", [0.0] * n, "servo-valve dead band per joint (hydraulic)", 0.0, 1e4,
              length=n, unit="N·m"),
        Param("valve.time_constant", [0.0] * n, "servo-valve first-order lag per joint (hydraulic)", 0.0, 10.0,
              length=n, unit="s"),
        Param("valve.flow_pressure_damping", [0.0] * n, "servo-valve pressure-flow damping B_v = D_m^2/K_c per "
              "joint (hydraulic; arm_sim.hydraulics): the actuator torque falls by B_v x joint velocity, through "
              "the valve's lag; 0 = a lagged torque source", 0.0, 1e6, length=n, unit="N·m·s/rad"),
        Param("valve.preload", False, "hydraulic: each run (and ~/reset) starts with the valve holding the arm at "
              "rest against gravity, as under a controller already running; false: from zero torque",
              read_only=True),
    ]
    for name in names:
        params += [
            Param(f"friction.{name}.model", "none", f"friction model of {name}", choices=MODELS),
            Param(f"friction.{name}.values", [0.0], f"friction parameters of {name}: lorentzian "
                  "[coulomb, viscous, stribeck1, v1, stribeck2, v2] (eq 2.12); coulomb_viscous "
                  "[coulomb, viscous, static]; none: ignored", -1e5, 1e5),
        ]
    return params


def sim_config(values: dict, model: ArmModel, urdf: str) -> SimConfig:
    """A SimConfig from parameter values; ValueError with the reason if they do not fit together."""
    names = model.joint_names
    friction = [make_friction(values[f"friction.{n}.model"], list(values[f"friction.{n}.values"]))
                for n in names]
    rotor = np.array([j.rotor_inertia for j in model.joints])
    valve = None
    if values["actuator"] == "hydraulic":
        valve = ServoValve(np.array(values["valve.dead_band"]), np.array(values["valve.time_constant"]),
                           bool(values["valve.preload"]), np.array(values["valve.flow_pressure_damping"]))
    surface = Surface(np.array(values["surface.point"]), np.array(values["surface.normal"]),
                      values["surface.stiffness"], values["surface.damping"], values["surface.enabled"])
    sensor = SensorModel(noise_sigma=np.array(values["sensor.noise_sigma"]),
                         offset=np.array(values["sensor.offset"]),
                         drift_rate=np.array(values["sensor.drift_rate"]),
                         bandwidth=values["sensor.bandwidth"],
                         coupling=np.array(values["sensor.coupling"]).reshape(6, 6),
                         seed=values["seed"])
    return SimConfig(
        urdf=urdf,
        joint_names=names,
        effort_limit=np.array(values["effort_limits"]),
        rotor_inertia=rotor,
        initial_positions=np.array(values["initial_positions"]),
        physics_dt=1.0 / values["physics_rate"],
        control_period=values["control_period"],
        command_delay=values["command_delay"],
        friction=friction,
        encoder_resolution=np.array(values["encoder_resolution"]),
        sensor=sensor,
        valve=valve,
        surface=surface,
        payload_mass=values["payload.mass"] if values["payload.attached"] else 0.0,
        contacts=_contacts(values.get("contacts_file", ""), model),
    )


def _contacts(path: str, model: ArmModel):
    """The ExternalContacts of ``contacts_file`` (None when empty or when it holds none)."""
    if not path:
        return None
    from arm_sim.contacts import ExternalContacts, load_contacts

    links = [model.model.frames[f].name for f in range(len(model.model.frames))
             if model.model.frames[f].parentJoint > 0]
    scripted, obstacles = load_contacts(path, links)
    return ExternalContacts(model, scripted, obstacles) if scripted or obstacles else None


def offline_config(params_file: str | None = None, node: str = "arm_sim", **overrides) -> tuple[SimConfig, ArmModel]:
    """A SimConfig from a ``--params-file`` YAML (and overrides by parameter name), without ROS.

    Uses the same specs and defaults as the node, so offline runs and the node agree.
    """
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
    from arm_description import urdf_path

    urdf = str(urdf_path(values["robot"]))
    model = ArmModel.from_urdf(urdf)
    specs = robot_params(model)
    values.update({p.name: p.default for p in specs})
    values.update({k: v for k, v in given.items() if k in values})
    for spec in base_params() + specs:
        reason = spec.validate(values[spec.name])
        if reason:
            raise ValueError(reason)
    unknown = sorted(set(given) - set(values))
    if unknown:
        raise ValueError(f"unknown arm_sim parameters {unknown}")
    return sim_config(values, model, urdf), model
