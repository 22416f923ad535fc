"""The identification node's motion program: rest-to-rest quintic moves, their timing, the segments
(move, hold, follow) run one after another on sample time, and the programs of the two modes (the
stops of thesis 4.2.2, the excitation of 4.3.2). Pure Python (numpy), no ROS: the node feeds each
sample to :meth:`Program.step` and sends what it returns as the setpoint.

Times are sample-stamp times (integer ns), so a lockstep simulation follows the program exactly
whatever its speed.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

NS = 1_000_000_000


def quintic(q0: np.ndarray, q1: np.ndarray, duration: float, tau: float) -> tuple[np.ndarray, np.ndarray]:
    """Rest-to-rest quintic from q0 to q1 in ``duration`` s: (position, velocity) at time tau.

    s(u) = 10 u^3 - 15 u^4 + 6 u^5 with u = tau / duration clipped to [0, 1]: zero velocity and
    acceleration at both ends, so a stop starts from rest (thesis 4.2: the wrench is static there).
    """
    if duration <= 0:
        return q1.copy(), np.zeros_like(q1)
    s = min(max(tau / duration, 0.0), 1.0)
    p = s**3 * (10 - 15 * s + 6 * s * s)
    dp = 30 * s * s * (1 - s) ** 2 / duration
    d = q1 - q0
    return q0 + p * d, dp * d


def quintic_path(q0: np.ndarray, q1: np.ndarray, duration: float, tau) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The :func:`quintic` at many times: (positions, velocities, accelerations), each (len(tau), n);
    the form a trajectory follower (``ref(t) -> (q, qd, qdd)``) takes."""
    q0, q1 = np.asarray(q0, float), np.asarray(q1, float)
    u = np.clip(np.atleast_1d(np.asarray(tau, float)) / duration, 0.0, 1.0)[:, None]
    d = q1 - q0
    p = u**3 * (10 - 15 * u + 6 * u * u)
    dp = 30 * u * u * (1 - u) ** 2 / duration
    ddp = 60 * u * (1 - u) * (1 - 2 * u) / duration**2
    return q0 + p * d, dp * d, ddp * d


def move_duration(delta, max_speed: float, max_acceleration: float, min_time: float) -> float:
    """Shortest quintic duration with peak |velocity| <= max_speed and |acceleration| <= max_acceleration
    (peaks 1.875 d/T and 5.774 d/T² for a displacement d), at least ``min_time``."""
    d = float(np.abs(delta).max()) if np.size(delta) else 0.0
    return max(min_time, 1.875 * d / max_speed, math.sqrt(5.7735 * d / max_acceleration))


@dataclass
class Segment:
    """One piece of a motion program: ``move`` (quintic q0 -> q1), ``hold`` (q0) or ``follow``
    (``trajectory(t) -> (q, qd, qdd)`` arrays over t). ``tag`` marks the samples the node uses:
    ('settle', k), ('stop', k), ('static', k), ('motion',). ``until(samples, lead)``: the segment
    ends as soon as it returns True for its samples so far (``duration`` is then the longest it may
    last; ``timed_out`` says it did); ``expected`` is the duration the progress counts (default
    ``duration``)."""

    kind: str
    duration: float  # s
    q0: np.ndarray
    q1: np.ndarray | None = None
    trajectory: object = None
    tag: tuple = ()
    label: str = ""
    until: object = None
    expected: float | None = None
    timed_out: bool = False

    @property
    def planned(self) -> float:
        """The duration the progress counts for this segment (s)."""
        return self.duration if self.expected is None else self.expected

    def desired(self, tau: float) -> tuple[np.ndarray, np.ndarray]:
        """(position, velocity) the segment asks for ``tau`` s after its start."""
        if self.kind == "move":
            return quintic(self.q0, self.q1, self.duration, tau)
        if self.kind == "follow":
            q, qd, _ = self.trajectory(np.array([tau]))
            return q[0], qd[0]
        return self.q0.copy(), np.zeros_like(self.q0)

    @property
    def end(self) -> np.ndarray:
        """Where the segment leaves the arm."""
        if self.kind == "move":
            return self.q1
        if self.kind == "follow":
            return self.trajectory(np.array([self.duration]))[0][0]
        return self.q0


@dataclass
class Sample:
    """One paired sample of the arm: joint_states and base_wrench with the same stamp."""

    stamp: int  # ns
    position: np.ndarray
    velocity: np.ndarray | None
    wrench: np.ndarray


@dataclass
class Program:
    """Segments run one after another on sample time. :meth:`step` takes each sample and returns
    the program's desired (position, velocity) at that time, or None when done; the node sends it
    for the sample ``lead`` s later, so the arm follows the program delayed by ``lead``: a settling
    segment's ``until(samples, lead)`` and its time limit (``duration`` + ``lead``) allow for that.
    Finished segments with their samples queue up in ``completed``."""

    segments: list[Segment]
    index: int = 0
    start: int | None = None  # ns, stamp at which the current segment started
    elapsed: float = 0.0  # s, planned durations of the finished segments
    samples: list[Sample] = field(default_factory=list)
    completed: list[tuple[Segment, list[Sample]]] = field(default_factory=list)

    @property
    def total(self) -> float:
        """Planned duration of the whole program (s)."""
        return sum(s.planned for s in self.segments)

    @property
    def done(self) -> bool:
        """Every segment has ended."""
        return self.index >= len(self.segments)

    @property
    def current(self) -> Segment | None:
        """The running segment (None when done)."""
        return None if self.done else self.segments[self.index]

    def percent(self, stamp: int | None = None) -> float:
        """Planned time done at ``stamp`` (ns), in percent of :attr:`total`."""
        if self.done:
            return 100.0
        tau = 0.0 if self.start is None or stamp is None else (stamp - self.start) / NS
        return 100.0 * min(self.elapsed + min(tau, self.current.planned), self.total) / max(self.total, 1e-12)

    def step(self, sample: Sample, lead: float):
        """Take ``sample``; returns the desired (position, velocity) at its time, or None when done."""
        if self.done:
            return None
        if self.start is None:
            self.start = sample.stamp
        tau = (sample.stamp - self.start) / NS
        while True:
            seg = self.current
            if seg.until is None:
                if tau < seg.duration - 1e-9:
                    break
            else:
                fired = bool(self.samples) and seg.until(self.samples, lead)
                if not fired and tau < seg.duration + lead - 1e-9:
                    break
                seg.timed_out = not fired
            self.completed.append((seg, self.samples))
            self.elapsed += seg.planned
            self.samples = []
            self.index += 1
            self.start = sample.stamp
            tau = 0.0
            if self.done:
                return None
        self.samples.append(sample)
        return self.current.desired(tau)


def rest_gate(joints, settle_time: float, rest_time: float, rest_speed: float):
    """``until`` of a settling segment: True once ``settle_time`` s (plus the setpoint lead) have
    passed and, over the last ``rest_time`` s, every joint of ``joints`` (indices; none = no rest
    check) moved no faster than ``rest_speed`` rad/s (joint_states velocities; position differences
    where they are missing). The base wrench is the static one of eq 4.7 only with the arm at rest."""
    joints = np.asarray(list(joints), dtype=int)
    settle_ns, rest_ns = int(round(settle_time * NS)), int(round(rest_time * NS))

    def still(samples: list[Sample], lead: float = 0.0) -> bool:
        elapsed = samples[-1].stamp - samples[0].stamp
        if elapsed < settle_ns + int(round(lead * NS)):
            return False
        if not joints.size:
            return True
        if elapsed < rest_ns:
            return False
        last = samples[-1].stamp
        k = len(samples) - 1
        while k > 0 and samples[k - 1].stamp >= last - rest_ns:
            k -= 1
        window = samples[k:]
        if all(s.velocity is not None for s in window):
            speed = np.abs(np.array([s.velocity[joints] for s in window]))
        else:
            window = samples[max(k - 1, 0):]
            Q = np.array([s.position[joints] for s in window])
            t = np.array([s.stamp for s in window]) / NS
            speed = np.abs(np.diff(Q, axis=0) / np.diff(t)[:, None])
        return bool(speed.size == 0 or speed.max() <= rest_speed)

    return still


# ------------------------------------------------------------------------------ the programs of the two modes
@dataclass
class Plan:
    """A planned run: its :class:`Program` and what it was planned from (mass: the stops and the pose
    design's facts; inertial: the excitation and the optimisation's facts); ``notes`` for the log."""

    program: Program
    poses: np.ndarray | None = None
    info: dict = field(default_factory=dict)
    trajectory: object = None
    notes: list[str] = field(default_factory=list)


@dataclass
class Experiment:
    """What the identification node runs, from its checked parameters (``values``, by the names of
    :mod:`identification.node_params`): the ``moving`` joints (indices) inside ``lower``..``upper``,
    the ``held`` ones {index: position}; any other joint keeps its start position. Mode mass: the
    equations ``axes`` and the stops ``planned`` at check time; mode inertial: an ``excitation`` read
    from a file (else one is optimised)."""

    model: object
    mode: str
    values: dict
    moving: list[int]
    lower: np.ndarray
    upper: np.ndarray
    held: dict
    axes: tuple | None = None
    excitation: object = None
    planned: tuple | None = None  # (lo, hi, poses, info) of the mass stops at the rest guess

    @property
    def n(self) -> int:
        """Number of joints."""
        return len(self.model.joint_names)

    def rest_guess(self) -> np.ndarray:
        """Start configuration before any sample: zeros clipped into the limits."""
        return np.clip(np.zeros(self.n), [j.lower for j in self.model.joints], [j.upper for j in self.model.joints])

    def box(self, start: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Full-length (lower, upper): the box for the moving joints, held and unlisted joints fixed."""
        lo, hi = start.astype(float).copy(), start.astype(float).copy()
        lo[self.moving], hi[self.moving] = self.lower, self.upper
        for j, v in self.held.items():
            lo[j] = hi[j] = v
        return lo, hi

    def needs_start_position(self) -> bool:
        """Joints neither moved nor held keep their start position: the plan then needs a sample."""
        return len(set(self.moving) | set(self.held)) < self.n

    def plan_mass(self, lo, hi):
        """Stops on straight joint-space lines in the box, the best-conditioned path (eq 4.11)."""
        from identification.mass import line_poses

        p = self.values
        return line_poses(self.model, lo, hi, p["mass.stops"], candidates=p["mass.candidates"], seed=p["mass.seed"],
                          offsets=p["mass.offset"] == "estimate")

    def dry_run_mass(self, poses):
        """identify_mass on the URDF-predicted static wrenches at ``poses`` (eq 4.7): the library's
        own checks (too few stops, rank) before the arm moves."""
        from identification.mass import Stops, identify_mass
        from identification.parameters import ParameterSpace
        from identification.regressor import WrenchRegressor

        p = self.values
        space = ParameterSpace.from_model(self.model, "mass", False)
        W = WrenchRegressor(self.model, space).gravity_regressor(poses) @ space.true_vector(self.model)
        S = len(poses)
        stops = Stops(poses, W, np.full(S, 10), np.zeros((S, 6)), np.zeros((S, 2)), list(self.model.joint_names),
                      "<planned>")
        return identify_mass(self.model, stops, offsets=p["mass.offset"] == "estimate", axes=self.axes,
                             fixed_tolerance=p["mass.fixed_tolerance"], solver=p["mass.solver"], realise_links=False)

    def optimise(self, start: np.ndarray):
        """The Fourier excitation optimised for the filtered condition number (thesis 4.3.2):
        (trajectory, the optimisation's facts)."""
        from identification.excitation import optimise_excitation

        p = self.values
        moving = np.zeros(self.n, bool)
        moving[self.moving] = True
        fixed = start.copy()
        for j, v in self.held.items():
            fixed[j] = v
        fixed[self.moving] = 0.5 * (self.lower + self.upper)
        lo = np.array([max(j.lower, -np.pi) for j in self.model.joints])
        hi = np.array([min(j.upper, np.pi) for j in self.model.joints])
        lo[self.moving], hi[self.moving] = self.lower, self.upper
        static = p["inertial.static_pass"] == "stops"
        return optimise_excitation(
            self.model, moving, fixed, lower=lo, upper=hi, period=p["excitation.period"],
            harmonics=p["excitation.harmonics"], l=p["inertial.l"], d=p["inertial.d"],
            velocity_margin=p["excitation.velocity_margin"], torque_margin=p["excitation.torque_margin"],
            offsets=not static and p["inertial.offset"] == "estimate", structure="dynamic" if static else "full",
            seed=p["excitation.seed"], max_evals=p["excitation.max_evals"], budget=p["excitation.budget"])

    def plan(self, start: np.ndarray) -> Plan:
        """The run from ``start`` (the arm's position): per stop a move, a settling hold gated on rest
        and an averaging hold (mass, thesis 4.2.2); or the approach, the excitation and an optional
        static pass (inertial, 4.3.2 and eqs 4.29-4.30)."""
        p = self.values
        segs: list[Segment] = []
        here = start.copy()
        # every joint the program moves must be still: the moved joints and the held ones (which move to
        # their held positions in the first move); a sender falling behind the loop delays the arm
        gated = sorted(set(self.moving) | set(self.held))
        still = rest_gate(gated if p["settle_timeout"] > 0 else [], p["settle_time"], p["rest_time"],
                          p["rest_speed"])

        def go(target, label, tag_k, kind_tag):
            nonlocal here
            target = np.asarray(target, float)
            D = move_duration(target - here, p["max_speed"], p["max_acceleration"], p["min_move_time"])
            segs.append(Segment("move", D, here.copy(), target.copy(), label=f"{label}: moving"))
            timeout = p["settle_timeout"]
            segs.append(Segment("hold", p["settle_time"] + timeout, target.copy(), tag=("settle", tag_k),
                                label=f"{label}: settling", until=still, expected=p["settle_time"]))
            if kind_tag:
                segs.append(Segment("hold", p["mass.average_time"], target.copy(), tag=(kind_tag, tag_k),
                                    label=f"{label}: averaging"))
            here = target

        if self.mode == "mass":
            lo, hi = self.box(start)
            if np.array_equal((lo, hi), self.planned[:2]):
                poses, info = self.planned[2], self.planned[3]
            else:  # unlisted joints at their start position: the design follows them
                poses, info = self.plan_mass(lo, hi)
                self.dry_run_mass(poses)
            for k, q in enumerate(poses):
                go(q, f"stop {k + 1}/{len(poses)}", k, "stop")
            note = (f"{len(poses)} stops, condition number {info['condition_number']:.4g} (unit-norm columns; "
                    f"box diagonal alone {info['diagonal_condition_number']:.4g}), about "
                    f"{sum(s.planned for s in segs):.1f} s of arm time (plus any wait for the arm to be still)")
            return Plan(Program(segs), poses=poses, info=info, notes=[note])
        notes = []
        if self.excitation is not None:
            traj, info = self.excitation, {}
        else:
            traj, info = self.optimise(start)
            notes.append(
                f"excitation: period {traj.period:g} s, {p['excitation.harmonics']} harmonics, condition number "
                f"{info['condition_number_scaled']:.4g} (filtered, unit-norm columns), peak velocity ratio "
                f"{info['velocity_ratio']:.2f}, torque ratio {info['torque_ratio']:.2f}, {info['evaluations']} "
                f"evaluations in {info['seconds']:.1f} s")
        duration = p["inertial.periods"] * traj.period
        q_start = traj(np.array([0.0]))[0][0]
        go(q_start, "approach", 0, None)
        segs.append(Segment("follow", duration, q_start, trajectory=traj, tag=("motion",), label="excitation"))
        here = segs[-1].end
        if p["inertial.static_pass"] == "stops":
            K = p["inertial.static_stops"]
            times = (np.arange(K) + 0.5) * traj.period / K
            for k, q in enumerate(traj(times)[0]):
                go(q, f"static pass {k + 1}/{K}", k, "static")
        return Plan(Program(segs), info=info, trajectory=traj, notes=notes)
