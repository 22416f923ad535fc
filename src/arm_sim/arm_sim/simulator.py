"""The arm-plus-sensor simulator, one control period at a time (no ROS here).

Per control period T (8 ms PUMA, 7 ms Titan II by default) the simulator holds the actuator command
(zero-order hold), optionally delayed by ``command_delay`` periods (the computation delay of a real
controller), saturates it at each joint's effort limit, passes it through the servo valve for a
hydraulic arm, and runs T / physics_dt physics steps of :class:`~arm_sim.world.ArmWorld`. At the end
of the period it samples the encoders and the base sensor. Reproducible: same config, seed and
commands give bit-identical samples.
"""
from __future__ import annotations

from collections import deque
from dataclasses import dataclass, field

import numpy as np
import pybullet as pb

from arm_sim.encoder import Encoder
from arm_sim.environment import Surface
from arm_sim.friction import FrictionModel, NoFriction
from arm_sim.hydraulics import ServoValve
from arm_sim.sensor_model import SensorModel
from arm_sim.world import ArmWorld, StepResult


@dataclass
class SimConfig:
    """Everything that defines a simulation run (SI units; per-joint arrays in ``joint_names`` order)."""

    urdf: str
    joint_names: list[str]
    effort_limit: np.ndarray  # N·m
    rotor_inertia: np.ndarray  # kg·m², reflected
    initial_positions: np.ndarray  # rad
    physics_dt: float = 1e-3  # s
    control_period: float = 8e-3  # s
    command_delay: int = 1  # control periods between a command's arrival and its application
    friction: list[FrictionModel] = field(default_factory=list)
    encoder_resolution: np.ndarray | None = None  # rad per count
    sensor: SensorModel = field(default_factory=SensorModel)
    valve: ServoValve | None = None
    surface: Surface | None = None
    payload_mass: float = 0.0  # kg, attached at start if > 0
    contacts: object = None  # arm_sim.contacts.ExternalContacts: scripted contacts and obstacles, or None

    def __post_init__(self):
        n = len(self.joint_names)
        self.effort_limit = np.asarray(self.effort_limit, dtype=float)
        self.rotor_inertia = np.asarray(self.rotor_inertia, dtype=float)
        self.initial_positions = np.asarray(self.initial_positions, dtype=float)
        if not self.friction:
            self.friction = [NoFriction()] * n
        if self.encoder_resolution is None:
            self.encoder_resolution = np.zeros(n)
        self.encoder_resolution = np.asarray(self.encoder_resolution, dtype=float)
        for name in ("effort_limit", "rotor_inertia", "initial_positions", "encoder_resolution"):
            if getattr(self, name).shape != (n,):
                raise ValueError(f"{name} needs {n} values (one per joint {self.joint_names}), "
                                 f"got {getattr(self, name).tolist()}")
        if len(self.friction) != n:
            raise ValueError(f"friction needs {n} models, got {len(self.friction)}")
        if self.physics_dt <= 0:
            raise ValueError(f"physics_dt must be > 0 s, got {self.physics_dt}")
        if self.substeps < 1 or abs(self.substeps * self.physics_dt - self.control_period) > 1e-9:
            raise ValueError(f"control_period {self.control_period} s must be a whole multiple of the "
                             f"physics step {self.physics_dt} s")
        if self.command_delay < 0:
            raise ValueError(f"command_delay must be >= 0 periods, got {self.command_delay}")

    @property
    def substeps(self) -> int:
        return int(round(self.control_period / self.physics_dt))


@dataclass(frozen=True)
class Sample:
    """What the arm's sensors report at the end of a control period, and the ground truth."""

    step: int
    time: float  # s of sim time
    position: np.ndarray  # rad, encoder (quantized)
    velocity: np.ndarray  # rad/s, backward difference of encoder positions
    effort: np.ndarray  # N·m, actuator torque applied in the last physics step
    wrench: np.ndarray  # base sensor reading (F N, M N·m), the wrench the arm exerts on the sensor
    true_position: np.ndarray
    true_velocity: np.ndarray
    true_acceleration: np.ndarray
    transmitted: np.ndarray  # N·m, actuator - friction - rotor inertia·qdd, to the links
    true_wrench: np.ndarray
    contact_force: np.ndarray  # N, on the end effector, sensor frame
    external: tuple = ()  # arm_sim.contacts.Applied acting in the period's last physics step


def validate_command(command, n: int) -> np.ndarray:
    """The command as an array, or ValueError saying what is wrong with it."""
    values = np.asarray(command, dtype=float)
    if values.shape != (n,):
        raise ValueError(f"effort_command has {values.size} values, expected {n} (one per joint)")
    bad = np.flatnonzero(~np.isfinite(values))
    if bad.size:
        raise ValueError(f"effort_command holds non-finite values at indices {bad.tolist()}: "
                         f"{values[bad].tolist()}")
    return values


class ArmSimulator:
    def __init__(self, config: SimConfig):
        self.config = config
        self.n = len(config.joint_names)
        self.world = ArmWorld(config.urdf, config.joint_names, config.rotor_inertia, config.physics_dt)
        self.encoder = Encoder(config.encoder_resolution)
        self._friction_models = None
        self.reset(config.initial_positions)

    def close(self) -> None:
        self.world.close()

    def reset(self, positions: np.ndarray) -> Sample:
        """Put the arm at rest at ``positions`` (rad), time 0; noise and filters restart from the seed."""
        cfg = self.config
        self.world.reset(np.asarray(positions, dtype=float))
        self.world.set_payload(cfg.payload_mass)
        self.encoder.reset()
        cfg.sensor.reset()
        if cfg.contacts is not None:
            cfg.contacts.reset()
        self.step_count = 0
        self._queue = deque([np.zeros(self.n)] * cfg.command_delay)
        self._actuator = np.zeros(self.n)
        q, v = self.world.state()
        result = self.world.step_static(q)
        if cfg.valve is not None:
            cfg.valve.reset(result.transmitted)
            if cfg.valve.preload:  # held by a running controller (arm_sim.hydraulics)
                hold = np.clip(cfg.valve.command_for(result.transmitted), -cfg.effort_limit, cfg.effort_limit)
                self._queue = deque([hold.copy() for _ in range(cfg.command_delay)])
                self._actuator = cfg.valve.torque.copy()
        cfg.sensor.filter(result.base_wrench, 0.0)
        self._sample = self._make_sample(result)
        return self._sample

    def set_payload(self, mass: float) -> None:
        self.config.payload_mass = mass
        self.world.set_payload(mass)

    def set_solver_iterations(self, iterations: int | None) -> None:
        """PyBullet's constraint-solver iterations per physics step (None: its default, 50)."""
        pb.setPhysicsEngineParameter(numSolverIterations=iterations or 50, physicsClientId=self.world.client)

    def clear_pending(self) -> None:
        """Drop the commands waiting out ``command_delay``: the power to the actuators is cut now, not
        after the controller's computation delay."""
        self._queue = deque([np.zeros(self.n)] * self.config.command_delay)

    @property
    def sample(self) -> Sample:
        return self._sample

    def advance(self, command: np.ndarray) -> Sample:
        """Apply ``command`` (N·m per joint, already validated) for one control period."""
        cfg = self.config
        self._queue.append(np.clip(command, -cfg.effort_limit, cfg.effort_limit))
        held = self._queue.popleft()
        surface = cfg.surface if cfg.surface is not None and cfg.surface.enabled else None
        contact = surface.force if surface is not None else None
        sensor, valve, dt, world, friction = cfg.sensor, cfg.valve, cfg.physics_dt, self.world, self._friction
        # The base wrench is needed at every step only when the sensor's low pass integrates it;
        # an ideal sensor reads the last step's.
        filtered = sensor.bandwidth > 0
        last = cfg.substeps - 1
        contacts = cfg.contacts
        external = ()
        for k in range(cfg.substeps):
            if valve is None:
                actuator = held
            else:  # the joints' velocity only for a valve with pressure-flow damping (arm_sim.hydraulics)
                actuator = valve.step(held, dt, world.state()[1] if valve.damped else None)
            if contacts is None:
                step = world.advance(actuator, friction, contact, filtered or k == last)
            else:  # contacts act from the state at the start of the physics step
                external = tuple(contacts.at((self.step_count * cfg.substeps + k) * dt, world.state()[0], dt))
                step = world.advance(actuator, friction, contact, filtered or k == last, external)
            sensor.filter(step[3], dt)
        self._actuator = actuator
        self.step_count += 1
        q1, v1, a, wrench, applied, friction_torque, force = step
        self._sample = self._make_sample(StepResult(q=q1, v=v1, a=a, base_wrench=wrench,
                                                    transmitted=applied + friction_torque,
                                                    friction=friction_torque, contact_force=force), external)
        return self._sample

    def _friction(self, v: np.ndarray) -> np.ndarray:
        models = self.config.friction
        if models is not self._friction_models:  # the node replaces the list on a parameter change
            self._friction_models, self._magnitudes = models, [m.magnitude for m in models]
        return np.array([magnitude(s) for magnitude, s in zip(self._magnitudes, v.tolist())])

    def _make_sample(self, result, external: tuple = ()) -> Sample:
        cfg = self.config
        qm, vm = self.encoder.read(result.q, cfg.control_period)
        return Sample(
            step=self.step_count,
            time=self.step_count * cfg.control_period,
            position=qm,
            velocity=vm,
            effort=np.array(self._actuator, dtype=float),
            wrench=cfg.sensor.read(),
            true_position=result.q,
            true_velocity=result.v,
            true_acceleration=result.a,
            transmitted=result.transmitted,
            true_wrench=result.base_wrench,
            contact_force=result.contact_force,
            external=external,
        )
