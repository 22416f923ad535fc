"""Desired joint motions (and torques) as functions of time, no ROS.

Every trajectory covers all n joints of the arm (arrays in the arm's joint order): the joints it
moves follow the motion, the others hold ``base`` (the configuration at the start, normally the first
measured sample). ``sample(t)`` gives a :class:`Setpoint` at trajectory time t (s); nothing happens
before ``start`` (the joints hold ``base``, the motion begins at t = start).

- :class:`Hold`            q_d = base
- :class:`Step`            q_d = base + amplitude for t >= start
- :class:`Triangle`        triangular wave about base: 0 -> +A -> 0 -> -A -> 0, |q̇_d| = speed,
                           period 4A/speed (speed = 4·A·frequency). Thesis Table 2.1: A = 0.10 deg at
                           an average speed of 0.08 deg/s; Table 2.3: A = 1.5 deg at 0.1 Hz.
- :class:`Sine`            q_d = base + A·sin(2π f (t − start))
- :class:`TorqueTriangle`  τ_ref = offset + triangular wave (amplitude, speed in N·m/s or
                           frequency), positions held (Fig 2.8: torque tracking below stiction)
- :class:`CartesianCircle` a circle of the end-effector frame (centre, radius, tangential speed, in a
                           plane) turned into joint paths by numerical inverse kinematics
                           (damped least squares on ArmModel.frame_placement / frame_jacobian), using
                           only the listed joints (e.g. joints 2 and 3: the thesis' planar circle).
- :class:`SetpointStream`  desired positions (and optional velocities) sent from outside (the
                           joint_controller node's ``joint_setpoint`` topic): the latest setpoint
                           holds until the next; joints never named hold base.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Setpoint:
    """The desired state of all n joints at one trajectory time; arrays of shape (n,) in the arm's joint order."""

    position: np.ndarray  # rad, desired joint positions
    velocity: np.ndarray  # rad/s, desired joint velocities
    torque: np.ndarray  # N·m, desired joint torques (torque_tracking laws; zero otherwise)


def _per_joint(value, joints, what: str) -> np.ndarray:
    values = np.atleast_1d(np.asarray(value, dtype=float))
    if values.size == 1:
        values = np.full(len(joints), values[0])
    if values.size != len(joints):
        raise ValueError(f"{what} needs one value or one per moving joint ({len(joints)}), got {values.tolist()}")
    if not np.all(np.isfinite(values)):
        raise ValueError(f"{what} must be finite, got {values.tolist()}")
    return values


def triangle_wave(tau: np.ndarray | float, amplitude, speed) -> tuple[np.ndarray, np.ndarray]:
    """Value and slope at time tau >= 0 of 0 -> +A -> 0 -> -A -> 0 with slope ±speed."""
    amplitude = np.asarray(amplitude, dtype=float)
    speed = np.asarray(speed, dtype=float)
    quarter = np.where(speed > 0, amplitude / np.where(speed > 0, speed, 1.0), np.inf)
    phase = np.mod(tau / np.where(np.isfinite(quarter) & (quarter > 0), quarter, 1.0), 4.0)
    phase = np.where(np.isfinite(quarter) & (quarter > 0), phase, 0.0)
    # phase in quarters: [0,1) up from 0, [1,3) down from +A to -A, [3,4) up to 0
    value = np.where(phase < 1, phase, np.where(phase < 3, 2 - phase, phase - 4)) * amplitude
    slope = np.where((phase < 1) | (phase >= 3), speed, -speed)
    slope = np.where(np.isfinite(quarter) & (quarter > 0), slope, 0.0)
    return value, slope


class Trajectory:
    """Base class: hold ``base`` on every joint; subclasses move ``joints`` (indices)."""

    def __init__(self, base, joints=(), start: float = 0.0):
        self.base = np.asarray(base, dtype=float).copy()
        self.joints = np.asarray(list(joints), dtype=int)
        if not math.isfinite(start) or start < 0:
            raise ValueError(f"start time must be finite and >= 0 s, got {start}")
        if self.joints.size and (self.joints.min() < 0 or self.joints.max() >= self.base.size):
            raise ValueError(f"joint indices {self.joints.tolist()} outside 0..{self.base.size - 1}")
        self.start = float(start)

    def _hold(self) -> Setpoint:
        n = self.base.size
        return Setpoint(self.base.copy(), np.zeros(n), np.zeros(n))

    def sample(self, t: float) -> Setpoint:
        """The Setpoint at trajectory time ``t`` (s); the base class holds ``base``."""
        return self._hold()


class Hold(Trajectory):
    """q_d = base on every joint, q̇_d = 0 (``joints`` and ``start`` are accepted and change nothing)."""

    pass


class Step(Trajectory):
    """q_d = base + ``amplitude`` (rad, one value or one per moving joint) on ``joints`` for t >= start; q̇_d = 0
    (the step is not differentiated)."""

    def __init__(self, base, joints, amplitude, start: float = 0.0):
        super().__init__(base, joints, start)
        self.amplitude = _per_joint(amplitude, self.joints, "step amplitude")

    def sample(self, t):
        """``base`` before ``start``, base + amplitude on the moving joints from then on."""
        sp = self._hold()
        if t >= self.start:
            sp.position[self.joints] += self.amplitude
        return sp


class Triangle(Trajectory):
    """Triangular wave about ``base`` on ``joints``: 0 -> +A -> 0 -> -A -> 0 with |q̇_d| = ``speed`` (rad/s), or
    speed = 4·|A|·``frequency`` (Hz); exactly one of the two is given. A negative amplitude mirrors the wave (it
    goes to −|A| first). The chapter 2 fine-motion tasks (Table 2.1, Table 2.3)."""

    def __init__(self, base, joints, amplitude, speed=None, frequency=None, start: float = 0.0):
        super().__init__(base, joints, start)
        self.amplitude = _per_joint(amplitude, self.joints, "triangle amplitude")
        if (speed is None) == (frequency is None):
            raise ValueError("a triangular wave needs exactly one of speed or frequency")
        if speed is not None:
            self.speed = np.abs(_per_joint(speed, self.joints, "triangle speed"))
        else:
            f = _per_joint(frequency, self.joints, "triangle frequency")
            if np.any(f < 0):
                raise ValueError(f"triangle frequency must be >= 0 Hz, got {f.tolist()}")
            self.speed = 4.0 * np.abs(self.amplitude) * f
        self.amplitude_sign = np.sign(self.amplitude)

    @property
    def period(self) -> np.ndarray:
        """Period 4|A|/speed per moving joint (s); NaN where the speed is zero."""
        return 4.0 * np.abs(self.amplitude) / np.where(self.speed > 0, self.speed, np.nan)

    def sample(self, t):
        """Position and slope of the wave at t − start on the moving joints (``base`` before start)."""
        sp = self._hold()
        if t >= self.start:
            value, slope = triangle_wave(t - self.start, np.abs(self.amplitude), self.speed)
            sp.position[self.joints] += self.amplitude_sign * value
            sp.velocity[self.joints] = self.amplitude_sign * slope
        return sp


class Sine(Trajectory):
    """q_d = base + A·sin(2π f (t − start)) on ``joints``, amplitude A (rad) and frequency f (Hz) per moving joint;
    q̇_d its exact derivative."""

    def __init__(self, base, joints, amplitude, frequency, start: float = 0.0):
        super().__init__(base, joints, start)
        self.amplitude = _per_joint(amplitude, self.joints, "sine amplitude")
        self.frequency = _per_joint(frequency, self.joints, "sine frequency")

    def sample(self, t):
        """The sine's position and velocity at t on the moving joints (``base`` before start)."""
        sp = self._hold()
        if t >= self.start:
            w = 2.0 * math.pi * self.frequency
            sp.position[self.joints] += self.amplitude * np.sin(w * (t - self.start))
            sp.velocity[self.joints] = self.amplitude * w * np.cos(w * (t - self.start))
        return sp


class TorqueTriangle(Trajectory):
    """Triangular desired torque (N·m) on ``joints``; positions hold ``base``."""

    def __init__(self, base, joints, amplitude, speed=None, frequency=None, offset=0.0, start: float = 0.0):
        super().__init__(base, joints, start)
        self.wave = Triangle(np.zeros(self.base.size), joints, amplitude, speed, frequency, start)
        self.offset = _per_joint(offset, self.joints, "torque offset")

    def sample(self, t):
        """Positions hold ``base``; τ_ref = offset + triangular wave on the moving joints (offset alone before
        ``start``)."""
        sp = self._hold()
        torque = self.wave.sample(t).position
        sp.torque[self.joints] = self.offset + torque[self.joints]
        return sp


class IKError(RuntimeError):
    """Inverse kinematics did not reach the target (the message gives the residual and the joints)."""

    pass


def solve_position_ik(model, q_guess, frame: str, target, joints, tol: float = 1e-12,
                      max_iter: int = 100, damping: float = 1e-6) -> np.ndarray:
    """Joint positions (all n, only ``joints`` changed) putting ``frame``'s origin at ``target``
    (m, sensor frame), by damped least squares on the 3 x len(joints) position Jacobian, finished by
    undamped Gauss-Newton steps. Raises IKError if the target is not reached to 1e-9 m."""
    q = np.asarray(q_guess, dtype=float).copy()
    target = np.asarray(target, dtype=float)
    idx = np.asarray(list(joints), dtype=int)
    for it in range(max_iter):
        err = target - model.frame_placement(q, frame).translation
        if float(err @ err) < tol * tol:
            return q
        J = model.frame_jacobian(q, frame)[:3, idx]
        lam = damping if it < max_iter // 2 else 0.0
        dq = J.T @ np.linalg.solve(J @ J.T + (lam**2 + 1e-15) * np.eye(3), err) if J.shape[1] >= 3 else \
            np.linalg.solve(J.T @ J + lam**2 * np.eye(J.shape[1]), J.T @ err)
        q[idx] += dq
    err = target - model.frame_placement(q, frame).translation
    if np.linalg.norm(err) > 1e-9:
        raise IKError(f"inverse kinematics of {frame} did not reach {target.tolist()} (residual "
                      f"{np.linalg.norm(err):.3g} m with joints {idx.tolist()}): the point may be out of reach "
                      "or out of the plane those joints move in")
    return q


def plane_basis(normal) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Unit normal n and in-plane axes u, v = n x u: u is the sensor x axis projected on the plane
    (the z axis if x is nearly normal to it)."""
    n = np.asarray(normal, dtype=float)
    if not np.all(np.isfinite(n)) or np.linalg.norm(n) < 1e-12:
        raise ValueError(f"circle plane normal must be a non-zero vector, got {n.tolist()}")
    n = n / np.linalg.norm(n)
    ref = np.array([1.0, 0.0, 0.0]) if abs(n[0]) < 0.9 else np.array([0.0, 0.0, 1.0])
    u = ref - (ref @ n) * n
    u /= np.linalg.norm(u)
    return n, u, np.cross(n, u)


class CartesianCircle(Trajectory):
    """``frame`` follows p(t) = c + r(cos φ·u + sin φ·v), φ = (speed / r)(t − start), by IK on ``joints``.

    ``normal`` (sensor frame) defines the plane (default: the axis of the first moving joint at
    ``base``); u, v from :func:`plane_basis`. With ``centre`` None the circle starts where the frame is
    at ``base``: c = p(base) − r·u, so φ = 0 is the start point. Joint velocities are J⁺·ṗ at the
    solution. Each sample warm-starts from the previous solution (or base).
    """

    def __init__(self, model, base, joints, radius: float, speed: float, centre=None, normal=None,
                 frame: str = "tool0", start: float = 0.0, direction: int = 1):
        super().__init__(base, joints, start)
        if not self.joints.size:
            raise ValueError("a Cartesian circle needs the joints it may move")
        if not (math.isfinite(radius) and radius > 0):
            raise ValueError(f"circle radius must be > 0 m, got {radius}")
        if not math.isfinite(speed):
            raise ValueError(f"circle speed must be finite, got {speed} m/s")
        self.model, self.frame = model, frame
        self.radius, self.speed = float(radius), float(speed)
        self.direction = 1 if direction >= 0 else -1
        if normal is None or np.linalg.norm(normal) < 1e-12:
            _, axes = model.joint_frames(self.base)
            normal = axes[self.joints[0]]
        self.normal, self.u, self.v = plane_basis(normal)
        p0 = model.frame_placement(self.base, frame).translation
        self.centre = p0 - self.radius * self.u if centre is None else np.asarray(centre, dtype=float)
        if self.centre.shape != (3,) or not np.all(np.isfinite(self.centre)):
            raise ValueError(f"circle centre must be 3 finite values (m), got {self.centre.tolist()}")
        self._q = self.base.copy()
        if centre is not None:  # the start point must be reachable; solve once here
            self._q = solve_position_ik(model, self.base, frame, self.point(0.0)[0], self.joints)

    @property
    def omega(self) -> float:
        """Signed angular rate φ̇ = direction·speed/radius of the point on the circle (rad/s)."""
        return self.direction * self.speed / self.radius  # rad/s

    def point(self, tau: float) -> tuple[np.ndarray, np.ndarray]:
        """Cartesian position (m) and velocity (m/s) at motion time tau >= 0."""
        phi = self.omega * tau
        p = self.centre + self.radius * (math.cos(phi) * self.u + math.sin(phi) * self.v)
        dp = self.radius * self.omega * (-math.sin(phi) * self.u + math.cos(phi) * self.v)
        return p, dp

    def sample(self, t):
        """Before ``start`` the joints hold the circle's start point (base when centre is None)."""
        sp = self._hold()
        p, dp = self.point(max(0.0, t - self.start))
        q = solve_position_ik(self.model, self._q, self.frame, p, self.joints)
        self._q = q
        sp.position[:] = q
        if t >= self.start:
            J = self.model.frame_jacobian(q, self.frame)[:3, self.joints]
            sp.velocity[self.joints] = np.linalg.lstsq(J, dp, rcond=None)[0]
        return sp


QUEUE = 1000  # setpoints for later samples kept by a SetpointStream


class SetpointStream(Trajectory):
    """Desired positions (rad) and velocities (rad/s) received from outside, e.g. another node.

    :meth:`set` updates the named joints (indices) at trajectory time ``t``, or, with ``at`` > ``t``,
    from the first sample at or after trajectory time ``at`` (a setpoint sent ahead for a later
    sample: a sender that streams a trajectory a few samples ahead is then followed sample by
    sample, whatever the transport's timing); the other joints keep their current desired value
    (``base`` until a setpoint names them). :meth:`sample` returns the latest setpoint due at
    ``t``. A setpoint's velocity is used for ``velocity_timeout`` s of
    trajectory time after it was set, then zero, so a stream that stops mid-motion leaves the arm
    holding the last position instead of pushing it with a stale velocity (0 = keep it until the
    next setpoint). ``lower`` / ``upper`` (rad, per joint): setpoints outside are refused.
    ``names``: joint names for the error messages.
    """

    def __init__(self, base, lower=None, upper=None, velocity_timeout: float = 0.1, names=None):
        super().__init__(base, (), 0.0)
        n = self.base.size
        self.names = list(names) if names is not None else [f"joint index {i}" for i in range(n)]
        self.lower = np.full(n, -np.inf) if lower is None else np.asarray(lower, dtype=float)
        self.upper = np.full(n, np.inf) if upper is None else np.asarray(upper, dtype=float)
        if not (math.isfinite(velocity_timeout) and velocity_timeout >= 0):
            raise ValueError(f"setpoint velocity timeout must be finite and >= 0 s, got {velocity_timeout}")
        self.velocity_timeout = float(velocity_timeout)
        self.position = self.base.copy()
        self.velocity = np.zeros(n)
        self.set_at: float | None = None  # trajectory time of the last velocity given
        self.count = 0  # setpoints accepted
        self.queue: list[tuple[float, int, np.ndarray, np.ndarray, np.ndarray]] = []  # (at, seq, idx, pos, vel)

    def set(self, joints, position, velocity=None, t: float = 0.0, at: float | None = None) -> None:
        """Desired ``position`` (and ``velocity``, default zero) for the joints ``joints`` (indices)
        from trajectory time ``t`` on, or from ``at`` on if that is later (queued until then).
        ValueError with the reason (nothing changes) if invalid."""
        idx = np.asarray(list(joints), dtype=int)
        pos = np.atleast_1d(np.asarray(position, dtype=float))
        vel = np.zeros(idx.size) if velocity is None else np.atleast_1d(np.asarray(velocity, dtype=float))
        if idx.size == 0:
            raise ValueError("a setpoint needs at least one joint")
        if idx.min() < 0 or idx.max() >= self.base.size:
            raise ValueError(f"setpoint joint indices {idx.tolist()} outside 0..{self.base.size - 1}")
        if len(set(idx.tolist())) != idx.size:
            raise ValueError(f"a setpoint names a joint twice: {idx.tolist()}")
        if pos.size != idx.size or vel.size != idx.size:
            raise ValueError(f"setpoint has {pos.size} positions and {vel.size} velocities for {idx.size} joints")
        if not (np.all(np.isfinite(pos)) and np.all(np.isfinite(vel))):
            raise ValueError(f"setpoint values must be finite, got position {pos.tolist()} velocity {vel.tolist()}")
        out = (pos < self.lower[idx]) | (pos > self.upper[idx])
        if np.any(out):
            k = int(np.flatnonzero(out)[0])
            j = int(idx[k])
            raise ValueError(f"setpoint {pos[k]:.6g} rad of {self.names[j]} is outside its limits "
                             f"[{self.lower[j]:.6g}, {self.upper[j]:.6g}] rad")
        self.count += 1
        if at is not None and at > t:
            self.queue.append((float(at), self.count, idx, pos, vel))
            self.queue.sort(key=lambda e: (e[0], e[1]))
            del self.queue[:-QUEUE]  # a flood of future setpoints: the earliest go
            return
        self._apply(idx, pos, vel, t)

    def _apply(self, idx, pos, vel, t) -> None:
        self.position[idx] = pos
        self.velocity[idx] = vel
        self.set_at = float(t)

    def sample(self, t):
        """Apply the queued setpoints due by ``t``; return the latest desired positions, their velocities (zero once
        ``velocity_timeout`` has passed since they were set) and zero torques."""
        while self.queue and self.queue[0][0] <= t + 1e-9:
            at, _, idx, pos, vel = self.queue.pop(0)
            self._apply(idx, pos, vel, at)
        velocity = self.velocity.copy()
        if self.velocity_timeout > 0 and self.set_at is not None and t - self.set_at > self.velocity_timeout:
            velocity[:] = 0.0
        return Setpoint(self.position.copy(), velocity, np.zeros(self.base.size))


TYPES = ("hold", "step", "triangle", "sine", "torque_triangle", "circle", "setpoint")


@dataclass(frozen=True)
class TrajectorySpec:
    """A trajectory by name and plain values (what the node's parameters hold)."""

    type: str = "hold"
    joints: tuple[str, ...] = ()
    amplitude: tuple[float, ...] = (0.0,)  # rad (torque_triangle: N·m)
    speed: tuple[float, ...] = (0.0,)  # rad/s (torque_triangle: N·m/s); 0 = use frequency
    frequency: tuple[float, ...] = (0.0,)  # Hz
    offset: tuple[float, ...] = (0.0,)  # N·m, torque_triangle
    start_time: float = 0.0  # s after the first sample
    circle_centre: tuple[float, ...] | None = None  # m, sensor frame; None = start on the circle
    circle_radius: float = 0.015  # m
    circle_speed: float = 0.0  # m/s, tangential
    circle_normal: tuple[float, ...] | None = None  # None = axis of the first moving joint
    circle_frame: str = "tool0"
    setpoint_velocity_timeout: float = 0.1  # s, setpoint: a setpoint's velocity is dropped after this


def build(spec: TrajectorySpec, base, joint_names: list[str], model=None) -> Trajectory:
    """The trajectory ``spec`` describes, about ``base``; ValueError with the reason if it can't be built."""
    if spec.type not in TYPES:
        raise ValueError(f"trajectory type '{spec.type}' is not one of {list(TYPES)}")
    unknown = [j for j in spec.joints if j not in joint_names]
    if unknown:
        raise ValueError(f"trajectory joints {unknown} are not arm joints {joint_names}")
    idx = [joint_names.index(j) for j in spec.joints]
    if spec.type == "setpoint":  # the setpoints name their joints; trajectory.joints is not used
        lower = upper = None
        if model is not None:
            lower = [j.lower for j in model.joints]
            upper = [j.upper for j in model.joints]
        return SetpointStream(base, lower, upper, spec.setpoint_velocity_timeout, joint_names)
    if spec.type != "hold" and not idx:
        raise ValueError(f"a {spec.type} trajectory needs trajectory.joints")

    def speed_or_freq():
        if any(s != 0.0 for s in spec.speed):
            return dict(speed=spec.speed)
        return dict(frequency=spec.frequency)

    if spec.type == "hold":
        return Hold(base, idx, spec.start_time)
    if spec.type == "step":
        return Step(base, idx, spec.amplitude, spec.start_time)
    if spec.type == "triangle":
        return Triangle(base, idx, spec.amplitude, start=spec.start_time, **speed_or_freq())
    if spec.type == "sine":
        return Sine(base, idx, spec.amplitude, spec.frequency, spec.start_time)
    if spec.type == "torque_triangle":
        return TorqueTriangle(base, idx, spec.amplitude, offset=spec.offset, start=spec.start_time,
                              **speed_or_freq())
    if model is None:
        raise ValueError("a circle trajectory needs the arm model")
    return CartesianCircle(model, base, idx, spec.circle_radius, spec.circle_speed,
                           centre=spec.circle_centre, normal=spec.circle_normal,
                           frame=spec.circle_frame, start=spec.start_time)
