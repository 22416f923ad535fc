"""identification node: drive the arm, record the base sensor, identify, write the parameter file.

Live counterpart of ``basesense identify mass|inertial`` (thesis chapter 4). The node moves the arm
over DDS through joint_controller (``trajectory.type: setpoint``) by publishing ``joint_setpoint``
(sensor_msgs/JointState: every joint's desired position and velocity, once per received sample, for
the sample ``setpoint_lead`` samples ahead and stamped with its time, so that joint_controller applies
it exactly then), records ``joint_states`` (sensor_msgs/JointState) and ``base_wrench``
(geometry_msgs/WrenchStamped, the wrench the arm exerts on the sensor) paired by header stamp, then
identifies with the :mod:`identification` library and writes its YAML (:meth:`Identification.save`),
a validation plot and the recorded samples (CSV for ``basesense identify``). Times (moves, settling,
averaging, the excitation) are sample-stamp times, so a lockstep simulation is reproduced exactly
whatever its speed.

``mode: mass`` (thesis 4.2): stops equally spaced on straight joint-space lines inside the box
``mass.lower``..``mass.upper`` of ``mass.joints`` (:func:`identification.mass.line_poses`, the path
whose stops condition the base regressor best, eq 4.11); ``mass.held_joints`` sit at
``mass.held_positions``, any other joint at its start position. At each stop: a smooth (quintic)
move limited by ``max_speed`` / ``max_acceleration``, ``settle_time`` s at rest, then the samples of
``mass.average_time`` s averaged (one row of :class:`identification.mass.Stops`); then
:func:`identification.mass.identify_mass`.

``mode: inertial`` (thesis 4.3): the library's Fourier excitation
(:func:`identification.excitation.optimise_excitation` for ``inertial.joints`` within
``inertial.lower``..``upper``, held joints as given: the thesis' joints 1-2 moving, joint 3 at
-142.1 deg), or one read from ``excitation.file``; approach and settle at its start, stream it for
``inertial.periods`` periods, optionally a static pass (``inertial.static_pass: stops``:
``inertial.static_stops`` stops along the excitation path, their mass parameters fitted and the
static wrench w_g + w_o predicted at every motion sample, eqs 4.29-4.30; default ``none``: gravity and
offset stay in the regression, structure 'full'), then
:func:`identification.inertial.identify_inertial`.

Start: ``autostart`` (default) or the ``~/start`` service (std_srvs/Trigger). With ``start_service``
(e.g. ``/arm_sim/start`` for arm_sim with ``autostart:=false``) the node calls that Trigger once the
lockstep loop is connected, so no sample is lost at start. Progress: ``~/progress``
(diagnostic_msgs/DiagnosticArray, one status: message "mass: stop 3/12 averaging (21 %)", values
``phase``, ``step``, ``steps``, ``percent``, ``sim_time``, ``output``; reliable, transient local) and
the log. When done the result summary (condition number, parameter table) is logged; with
``exit_when_done`` (default) the node exits 0 (1 if the run failed), else it stays idle and ``~/start``
runs again.

Start-up errors a person can act on (unknown joints, bounds outside the URDF limits, too few stops for
the base parameters: the library's own message from a dry run of the planned stops) end the node at
once with status 2 and the reason.
"""
from __future__ import annotations

import math
import sys
import threading
import time
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import WrenchStamped
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import JointState
from std_srvs.srv import Trigger

from arm_description import urdf_path
from arm_description.model import ArmModel
from basesense_ros import messages as m
from basesense_ros.param_spec import Param
from basesense_ros.params import ParamSet
from basesense_ros.spin import main as spin_main

NS = 1_000_000_000
DEG = math.pi / 180.0
MODES = ("mass", "inertial")
#: thesis 4.2.2: joints 1-3 inside these bounds (rad), wrist held at 0
MASS_JOINTS = ["joint_1", "joint_2", "joint_3"]
MASS_LOWER = [-270.0 * DEG, -35.0 * DEG, -90.0 * DEG]
MASS_UPPER = [-90.0 * DEG, 85.0 * DEG, 0.0]
#: thesis 4.3.2: joints 1-2 move, joints 3, 4, 5 held at -142.1, 0, 0 deg
INERTIAL_JOINTS = ["joint_1", "joint_2"]
INERTIAL_LOWER = [-270.0 * DEG, -35.0 * DEG]
INERTIAL_UPPER = [-90.0 * DEG, 85.0 * DEG]
INERTIAL_HELD = ["joint_3", "joint_4", "joint_5"]
INERTIAL_HELD_AT = [-142.1 * DEG, 0.0, 0.0]
KEEP = 400  # unpaired joint_states / base_wrench samples remembered

HEADER = """basesense identification node (live, {kind} parameters), thesis chapter {chapter}.
robot: {urdf}
data: recorded live from joint_states + base_wrench ({source}); the samples: {record}
Base parameters: phi_b = K phi, each a combination of standard parameters (per link: m, m*c (link
frame), inertia about the link origin) that the data determine; 'expression' is the readable form,
'coefficients' the exact one. They are valid for motions of the moving joints with the fixed joints
at the angles listed under data.fixed_joints; the joints marked true under 'determined' have their
({torques}) torques determined by them. 'links' is one physically plausible realisation (the URDF
prior moved the least onto the identified base parameters)."""


# ------------------------------------------------------------------------------ motion program
def quintic(q0: np.ndarray, q1: np.ndarray, duration: float, tau: float) -> tuple[np.ndarray, np.ndarray]:
    """Rest-to-rest quintic from q0 to q1 in ``duration`` s: (position, velocity) at time tau."""
    if duration <= 0:
        return q1.copy(), np.zeros_like(q1)
    s = min(max(tau / duration, 0.0), 1.0)
    p = s**3 * (10 - 15 * s + 6 * s * s)
    dp = 30 * s * s * (1 - s) ** 2 / duration
    d = q1 - q0
    return q0 + p * d, dp * d


def move_duration(delta, max_speed: float, max_acceleration: float, min_time: float) -> float:
    """Shortest quintic duration with peak |velocity| <= max_speed and |acceleration| <= max_acceleration
    (peaks 1.875 d/T and 5.774 d/T² for a displacement d), at least ``min_time``."""
    d = float(np.abs(delta).max()) if np.size(delta) else 0.0
    return max(min_time, 1.875 * d / max_speed, math.sqrt(5.7735 * d / max_acceleration))


@dataclass
class Segment:
    """One piece of a motion program: ``move`` (quintic q0 -> q1), ``hold`` (q0) or ``follow``
    (``trajectory(t) -> (q, qd, qdd)`` arrays over t). ``tag`` marks the samples the node uses:
    ('settle', k), ('rest', k), ('stop', k), ('static', k), ('motion',). ``until(samples)``: the
    segment ends as soon as it returns True for its samples so far (``duration`` is then the
    longest it may last; ``timed_out`` says it did); ``expected`` is the duration the progress
    counts (default ``duration``)."""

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
        return self.duration if self.expected is None else self.expected

    def desired(self, tau: float) -> tuple[np.ndarray, np.ndarray]:
        if self.kind == "move":
            return quintic(self.q0, self.q1, self.duration, tau)
        if self.kind == "follow":
            q, qd, _ = self.trajectory(np.array([tau]))
            return q[0], qd[0]
        return self.q0.copy(), np.zeros_like(self.q0)

    @property
    def end(self) -> np.ndarray:
        if self.kind == "move":
            return self.q1
        if self.kind == "follow":
            return self.trajectory(np.array([self.duration]))[0][0]
        return self.q0


@dataclass
class Sample:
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
        return sum(s.planned for s in self.segments)

    @property
    def done(self) -> bool:
        return self.index >= len(self.segments)

    @property
    def current(self) -> Segment | None:
        return None if self.done else self.segments[self.index]

    def percent(self, stamp: int | None = None) -> float:
        if self.done:
            return 100.0
        tau = 0.0 if self.start is None or stamp is None else (stamp - self.start) / NS
        return 100.0 * min(self.elapsed + min(tau, self.current.planned), self.total) / max(self.total, 1e-12)

    def step(self, sample: Sample, lead: float):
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


# ------------------------------------------------------------------------------ parameters
def _choices(name, default, description, choices):
    return Param(name, default, description, choices=tuple(choices))


def node_params() -> list[Param]:
    P = Param
    return [
        P("robot", "puma550", "robot name (puma550, titan2, testarm) or path to a URDF file", read_only=True),
        P("sensor_frame", "base_ft_sensor", "URDF link at the sensor centre (the wrench frame)", read_only=True),
        _choices("mode", "mass", "what to identify: mass (static stops, thesis 4.2) or inertial (excitation "
                 "trajectory, thesis 4.3)", MODES),
        P("output", "identification_{mode}.yaml", "parameter YAML to write ({mode} is replaced by the mode; "
          "folders are created)"),
        P("plot", "auto", "validation PNG: auto = next to output (.png), empty = none, or a path"),
        P("record", "auto", "CSV of the recorded samples (basesense identify --input): auto = next to output "
          "(.csv), empty = none, or a path"),
        P("autostart", True, "start as soon as the arm's samples arrive (else wait for ~/start)"),
        P("exit_when_done", True, "exit when the run is over (status 0 done, 1 failed); else stay idle "
          "and let ~/start run again"),
        P("start_service", "", "std_srvs/Trigger to call once the lockstep loop is connected (e.g. "
          "/arm_sim/start with arm_sim autostart:=false); empty = the arm already runs"),
        P("setpoint_lead", 10, "joint_setpoint is sent this many samples ahead, stamped with the sample it "
          "is for: joint_controller applies it then, so a lockstep run repeats exactly as long as this node "
          "keeps within that many samples of the loop (the arm follows the motion program this much later)",
          1, 1000),
        P("connect_timeout", 60.0, "wall-clock seconds to wait for joint_states + base_wrench samples and a "
          "joint_setpoint subscriber before failing (0 = forever)", 0.0, 1e6, unit="s"),
        P("max_speed", 0.5, "peak joint speed of the moves between poses", 1e-3, 10.0, unit="rad/s"),
        P("max_acceleration", 2.0, "peak joint acceleration of the moves between poses", 1e-3, 100.0,
          unit="rad/s²"),
        P("min_move_time", 1.0, "shortest move between poses", 0.0, 1e3, unit="s"),
        P("settle_time", 1.0, "time at rest after each move before the sensor is used", 0.0, 1e3, unit="s"),
        P("settle_timeout", 5.0, "after settle_time, wait at most this long more for the moving joints to be "
          "still (rest_speed over rest_time); then a warning and the stop is used anyway (0 = no wait)",
          0.0, 1e4, unit="s"),
        P("rest_speed", 1.0e-4, "the moved and held joints count as still below this speed (with 0.0058 deg encoders "
          "at 8 ms: no encoder count in rest_time)", 0.0, 10.0, unit="rad/s"),
        P("rest_time", 0.1, "how long the moved and held joints must be still before a stop is averaged", 0.0, 100.0,
          unit="s"),
        P("reach_tolerance", 0.05, "a warning when the arm ends a move farther than this from its setpoint "
          "(PD against stiction stops short by about F(0)/Kp)", 0.0, 10.0, unit="rad"),
        # mass (thesis 4.2)
        P("mass.stops", 50, "stops equally spaced on straight joint-space lines (thesis 4.2.2: 50)", 1, 100000),
        P("mass.joints", list(MASS_JOINTS), "joints moved through the box (thesis: joints 1-3)"),
        P("mass.lower", list(MASS_LOWER), "lower bound per mass.joints (thesis: -270, -35, -90 deg)",
          -100.0, 100.0, unit="rad"),
        P("mass.upper", list(MASS_UPPER), "upper bound per mass.joints (thesis: -90, 85, 0 deg)",
          -100.0, 100.0, unit="rad"),
        P("mass.held_joints", ["joint_4", "joint_5"], "joints held during the experiment (others not listed "
          "hold their start position)"),
        P("mass.held_positions", [0.0, 0.0], "position per mass.held_joints", -100.0, 100.0, unit="rad"),
        P("mass.average_time", 0.5, "samples of this long averaged at each stop", 1e-3, 1e4, unit="s"),
        P("mass.candidates", 32, "candidate paths through the box corners tried by the pose design", 0, 10000),
        P("mass.seed", 0, "seed of the pose design", 0, 2**31 - 1),
        P("mass.stop_tolerance", 1.0e-3, "a warning when a joint moves more than this while a stop is "
          "averaged (the arm was not at rest: increase settle_time)", 0.0, 10.0, unit="rad"),
        P("mass.fixed_tolerance", 1.0e-3, "joints whose stops span less are held (grouping follows)",
          0.0, 10.0, unit="rad"),
        P("mass.axes", "all", "equations used: all, moments (Mx, My as eq 4.12) or a list like mx,my,fz"),
        _choices("mass.offset", "estimate", "sensor offsets: estimated as parameters, or none (zeroed readings)",
                 ("estimate", "none")),
        _choices("mass.solver", "qr", "least squares (error if rank deficient), truncated SVD or ridge",
                 ("qr", "svd", "ridge")),
        # inertial (thesis 4.3)
        P("inertial.joints", list(INERTIAL_JOINTS), "joints the excitation moves (thesis: joints 1-2)"),
        P("inertial.lower", list(INERTIAL_LOWER), "lower bound per inertial.joints (thesis: -270, -35 deg)",
          -100.0, 100.0, unit="rad"),
        P("inertial.upper", list(INERTIAL_UPPER), "upper bound per inertial.joints (thesis: -90, 85 deg)",
          -100.0, 100.0, unit="rad"),
        P("inertial.held_joints", list(INERTIAL_HELD), "joints held during the excitation (thesis: 3, 4, 5)"),
        P("inertial.held_positions", list(INERTIAL_HELD_AT), "position per inertial.held_joints (thesis: "
          "-142.1, 0, 0 deg)", -100.0, 100.0, unit="rad"),
        P("inertial.periods", 12, "excitation periods streamed (12 x 5 s = the thesis-length 60 s)", 1, 100000),
        _choices("inertial.static_pass", "none", "none: gravity and offset identified with the rest (structure "
                 "full); stops: a static pass (eqs 4.29-4.30) at inertial.static_stops stops along the path, "
                 "its static wrench predicted at every motion sample and subtracted", ("none", "stops")),
        P("inertial.static_stops", 30, "stops of the static pass", 1, 100000),
        P("inertial.l", 1.0, "first filter bandwidth l (thesis: 1)", 1e-6, 1e6, unit="rad/s"),
        P("inertial.d", 50.0, "second filter bandwidth d (thesis: 50)", 1e-6, 1e6, unit="rad/s"),
        _choices("inertial.sampling", "zoh", "how a wrench sample relates to the motion (see basesense "
                 "identify inertial --help)", ("zoh", "point", "sensor")),
        P("inertial.sensor_bandwidth", 0.0, "the sensor's first-order filter (sampling sensor); 0 = none",
          0.0, 1e6, unit="Hz"),
        P("inertial.wrench_delay", 0.0, "latency of the wrench reading behind the positions", 0.0, 10.0, unit="s"),
        _choices("inertial.velocity", "positions", "joint velocities: central differences of positions, or the "
                 "joint_states velocities", ("positions", "columns")),
        P("inertial.fixed_tolerance", 1.0e-2, "joints moving less are held (grouping follows)", 0.0, 10.0,
          unit="rad"),
        _choices("inertial.offset", "estimate", "without a static pass: sensor offsets estimated, or none",
                 ("estimate", "none")),
        _choices("inertial.solver", "qr", "least squares, truncated SVD or ridge", ("qr", "svd", "ridge")),
        # excitation (thesis 4.3.2)
        P("excitation.file", "", "YAML with a Fourier excitation (an identification_inertial.yaml's "
          "method.excitation, or its own mapping q0, a, b, omega) instead of optimising one"),
        P("excitation.period", 5.0, "base period of the Fourier series", 0.1, 1e4, unit="s"),
        P("excitation.harmonics", 4, "harmonics of the Fourier series", 1, 50),
        P("excitation.velocity_margin", 0.8, "fraction of the URDF velocity limits", 0.01, 1.0),
        P("excitation.torque_margin", 0.7, "fraction of the URDF effort limits (rotor inertia included)",
          0.01, 1.0),
        P("excitation.max_evals", 400, "cost evaluations of the optimisation", 1, 1000000),
        P("excitation.budget", 120.0, "wall-clock limit of the optimisation", 1.0, 1e5, unit="s"),
        P("excitation.seed", 0, "seed of the optimisation's random starts", 0, 2**31 - 1),
    ]


#: parameters that may change while the node runs (the others are read at start-up: read-only)
LIVE = ("exit_when_done", "reach_tolerance", "mass.stop_tolerance")


def declared_params() -> list[Param]:
    """:func:`node_params`, read-only except :data:`LIVE` (restart the node to change the others)."""
    return [p if p.name in LIVE else replace(p, read_only=True) for p in node_params()]


class SetupError(ValueError):
    """A start-up problem the user can fix (printed, exit status 2)."""


def _joint_box(model, prefix: str, values: dict, moving_required: bool = True):
    """(moving indices, lower, upper, held {index: position}) from the ``prefix.*`` parameters,
    checked against the URDF: unknown joints, lengths, order and limits, with the parameter named."""
    names = model.joint_names
    joints = list(values[f"{prefix}.joints"])
    held = [j for j in values[f"{prefix}.held_joints"] if j]
    lower = [float(x) for x in values[f"{prefix}.lower"]]
    upper = [float(x) for x in values[f"{prefix}.upper"]]
    held_at = [float(x) for x in values[f"{prefix}.held_positions"]]
    for key, listed in ((f"{prefix}.joints", joints), (f"{prefix}.held_joints", held)):
        unknown = [j for j in listed if j not in names]
        if unknown:
            raise SetupError(f"{key}: unknown joint(s) {unknown}; the URDF {model.model.name} has {names}")
        if len(set(listed)) != len(listed):
            raise SetupError(f"{key} names a joint twice: {listed}")
    both = sorted(set(joints) & set(held))
    if both:
        raise SetupError(f"joint(s) {both} are in both {prefix}.joints and {prefix}.held_joints")
    if moving_required and not joints:
        raise SetupError(f"{prefix}.joints is empty: name the joints to move")
    if len(lower) != len(joints) or len(upper) != len(joints):
        raise SetupError(f"{prefix}.lower and {prefix}.upper need one value per {prefix}.joints {joints}, got "
                         f"{len(lower)} and {len(upper)}")
    if len(held_at) != len(held):
        raise SetupError(f"{prefix}.held_positions needs one value per {prefix}.held_joints {held}, got "
                         f"{len(held_at)}")

    def check_limit(key, k, joint, value):
        lim = model.joints[names.index(joint)]
        if not lim.lower <= value <= lim.upper:
            raise SetupError(
                f"{key}[{k}] = {value:.6g} rad ({value / DEG:.2f} deg) for {joint} is outside its URDF limits "
                f"[{lim.lower:.6g}, {lim.upper:.6g}] rad ([{lim.lower / DEG:.1f}, {lim.upper / DEG:.1f}] deg)")

    for k, j in enumerate(joints):
        check_limit(f"{prefix}.lower", k, j, lower[k])
        check_limit(f"{prefix}.upper", k, j, upper[k])
        if not lower[k] < upper[k]:
            raise SetupError(f"{prefix}.lower[{k}] = {lower[k]:.6g} must be below {prefix}.upper[{k}] = "
                             f"{upper[k]:.6g} rad for {j} (a joint that should not move goes in "
                             f"{prefix}.held_joints)")
    for k, j in enumerate(held):
        check_limit(f"{prefix}.held_positions", k, j, held_at[k])
    idx = [names.index(j) for j in joints]
    return idx, np.array(lower), np.array(upper), {names.index(j): v for j, v in zip(held, held_at)}


def parse_axes(text: str):
    from identification.parameters import AXES

    text = text.strip().lower()
    if text == "all":
        return None
    if text == "moments":
        return ("mx", "my")
    axes = tuple(a.strip() for a in text.split(",") if a.strip())
    bad = [a for a in axes if a not in AXES]
    if bad or not axes:
        raise SetupError(f"mass.axes = {text!r}: use all, moments or a list of {list(AXES)}")
    return axes


def rest_gate(joints, settle_time: float, rest_time: float, rest_speed: float):
    """``until`` of a settling segment: True once ``settle_time`` s (plus the setpoint lead) have
    passed and, over the last ``rest_time`` s, every joint of ``joints`` (indices; none = no rest
    check) moved no faster than ``rest_speed`` rad/s (joint_states velocities; position differences
    where they are missing)."""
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


def stops_from_windows(windows: list[list[Sample]], joint_names, source: str):
    """:class:`identification.mass.Stops` from the samples of each stop (mean, count, scatter)."""
    from identification.mass import Stops

    pos, wr, cnt, sc, tm = [], [], [], [], []
    for w in windows:
        Q = np.array([s.position for s in w])
        W = np.array([s.wrench for s in w])
        pos.append(Q.mean(axis=0))
        wr.append(W.mean(axis=0))
        cnt.append(len(w))
        sc.append(W.std(axis=0, ddof=1) if len(w) > 1 else np.zeros(6))
        tm.append((w[0].stamp / NS, w[-1].stamp / NS))
    return Stops(np.array(pos), np.array(wr), np.array(cnt), np.array(sc), np.array(tm), list(joint_names), source)


# ------------------------------------------------------------------------------ the node
class IdentificationNode(Node):
    def __init__(self, **kwargs):
        super().__init__("identification", **kwargs)
        self.params = ParamSet(self, declared_params())
        p = self.params
        self.mode = p["mode"]
        self.model = ArmModel.from_urdf(urdf_path(p["robot"]), sensor_frame=p["sensor_frame"])
        self.names = self.model.joint_names
        self.n = len(self.names)
        self.output = Path(p["output"].replace("{mode}", self.mode))
        self.plot_path = self._derived(p["plot"], ".png")
        self.record_path = self._derived(p["record"], ".csv")
        self._check_setup()  # SetupError (ValueError): the reason, exit 2
        qos = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE)
        self.pub_setpoint = self.create_publisher(JointState, "joint_setpoint",
                                                  QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE))
        self.pub_progress = self.create_publisher(
            DiagnosticArray, "~/progress",
            QoSProfile(depth=50, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL))
        self.create_subscription(JointState, "joint_states", self._on_joint_states, qos)
        self.create_subscription(WrenchStamped, "base_wrench", self._on_wrench, qos)
        self.create_service(Trigger, "~/start", self._srv_start)
        self.create_timer(0.1, self._tick)
        self.create_timer(1.0, lambda: self._publish_progress(force=True))
        self.finished = False
        self.exit_code = 0
        self._reset_run()
        self.requested = bool(p["autostart"])
        self.get_logger().info(
            f"identification: {p['robot']} mode {self.mode}, output {self.output}; "
            + ("starting when the arm's samples arrive" if self.requested else "waiting for ~/start"))

    # ------------------------------------------------------------------ set-up
    def _derived(self, value: str, suffix: str) -> Path | None:
        if not value:
            return None
        return self.output.with_suffix(suffix) if value == "auto" else Path(value.replace("{mode}", self.mode))

    def _check_setup(self) -> None:
        """Everything that can be checked before the arm moves, with the reason."""
        from identification.data import DataError
        from identification.lsq import RankDeficientError

        p = self.params.values
        if self.mode == "mass":
            self.axes = parse_axes(p["mass.axes"])
            self.moving, self.lower, self.upper, self.held = _joint_box(self.model, "mass", p)
            # dry run on the planned stops (URDF-predicted wrenches): the library's own checks
            # (too few stops for the base parameters, rank) before anything moves
            lo, hi = self._box(self._rest_guess())
            poses, info = self._plan_mass(lo, hi)
            try:
                self._dry_run_mass(poses)
            except (DataError, RankDeficientError) as err:
                raise SetupError(f"mass.stops = {p['mass.stops']}: {err}") from None
            self.planned = (lo, hi, poses, info)
        else:
            self.moving, self.lower, self.upper, self.held = _joint_box(self.model, "inertial", p)
            if p["inertial.sampling"] == "sensor" and p["inertial.sensor_bandwidth"] <= 0:
                raise SetupError("inertial.sampling = sensor needs inertial.sensor_bandwidth (Hz) > 0")
            self.excitation = None
            if p["excitation.file"]:
                self.excitation = self._load_excitation(p["excitation.file"])

    def _rest_guess(self) -> np.ndarray:
        """Start configuration before any sample: zeros clipped into the limits."""
        return np.clip(np.zeros(self.n), [j.lower for j in self.model.joints], [j.upper for j in self.model.joints])

    def _box(self, start: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Full-length (lower, upper): the box for the moving joints, held and unlisted joints fixed."""
        lo, hi = start.astype(float).copy(), start.astype(float).copy()
        lo[self.moving], hi[self.moving] = self.lower, self.upper
        for j, v in self.held.items():
            lo[j] = hi[j] = v
        return lo, hi

    def _plan_mass(self, lo, hi):
        from identification.mass import line_poses

        p = self.params
        return line_poses(self.model, lo, hi, p["mass.stops"], candidates=p["mass.candidates"], seed=p["mass.seed"],
                          offsets=p["mass.offset"] == "estimate")

    def _dry_run_mass(self, poses):
        from identification.mass import Stops, identify_mass
        from identification.parameters import ParameterSpace
        from identification.regressor import WrenchRegressor

        p = self.params
        space = ParameterSpace.from_model(self.model, "mass", False)
        W = WrenchRegressor(self.model, space).gravity_regressor(poses) @ space.true_vector(self.model)
        S = len(poses)
        stops = Stops(poses, W, np.full(S, 10), np.zeros((S, 6)), np.zeros((S, 2)), list(self.names), "<planned>")
        return identify_mass(self.model, stops, offsets=p["mass.offset"] == "estimate", axes=self.axes,
                             fixed_tolerance=p["mass.fixed_tolerance"], solver=p["mass.solver"], realise_links=False)

    def _load_excitation(self, path: str):
        import yaml

        from identification.excitation import FourierTrajectory

        try:
            doc = yaml.safe_load(Path(path).read_text())
            d = doc.get("method", {}).get("excitation", doc) if isinstance(doc, dict) else None
            traj = FourierTrajectory.from_dict(d)
        except (OSError, yaml.YAMLError, KeyError, TypeError, ValueError, AttributeError) as err:
            raise SetupError(f"excitation.file {path!r}: not a Fourier excitation ({err})") from None
        if traj.q0.size != self.n:
            raise SetupError(f"excitation.file {path!r} is for {traj.q0.size} joints, the URDF has {self.n}")
        return traj

    # ------------------------------------------------------------------ run state
    def _reset_run(self) -> None:
        self.phase = "waiting"
        self.message = "waiting for start"
        self.js: dict[int, tuple] = {}
        self.wr: dict[int, np.ndarray] = {}
        self.counts = {"joint_states": 0, "base_wrench": 0}
        self.period = None  # s, from the stamps
        self.period_ns = None
        self.last_stamp = None
        self.latest: Sample | None = None
        self.program: Program | None = None
        self.job: threading.Thread | None = None
        self.job_result = None
        self.job_error: BaseException | None = None
        self.recorder = None
        self.windows: dict[str, list] = {"stop": [], "static": [], "motion": []}
        self.first_move_checked = False
        self.wait_since = None
        self.connected_since = None
        self.start_call = None
        self.started_loop = not self.params["start_service"]
        self.result = None
        self.ready: Program | None = None  # planned, waiting for the arm
        self.subscribed = False  # joint_setpoint has a subscriber
        self.finish_at = None
        self._last_progress = None

    def _srv_start(self, request, response):
        if self.phase in ("done", "failed"):
            self._reset_run()
        if self.requested:
            response.success = False
            response.message = f"already running ({self.phase}: {self.message})"
            return response
        self.requested = True
        response.success = True
        response.message = f"identification ({self.mode}) started"
        self.get_logger().info(response.message)
        return response

    # ------------------------------------------------------------------ input
    def _on_joint_states(self, msg: JointState) -> None:
        stamp = m.stamp_ns(msg.header.stamp)
        self.counts["joint_states"] += 1
        try:
            q = m.select(msg, "position", self.names)
            v = m.select(msg, "velocity", self.names) if len(msg.velocity) else None
        except ValueError as err:
            self.get_logger().warn(f"dropped joint_states: {err}", throttle_duration_sec=2.0)
            return
        w = self.wr.pop(stamp, None)
        if w is None:
            self.js[stamp] = (q, v)
            while len(self.js) > KEEP:
                self.js.pop(next(iter(self.js)))
        else:
            self._on_sample(Sample(stamp, q, v, w))

    def _on_wrench(self, msg: WrenchStamped) -> None:
        stamp = m.stamp_ns(msg.header.stamp)
        self.counts["base_wrench"] += 1
        w = m.wrench_array(msg)
        js = self.js.pop(stamp, None)
        if js is None:
            self.wr[stamp] = w
            while len(self.wr) > KEEP:
                self.wr.pop(next(iter(self.wr)))
        else:
            self._on_sample(Sample(stamp, js[0], js[1], w))

    def _on_sample(self, s: Sample) -> None:
        if self.last_stamp is not None:
            if s.stamp == self.last_stamp:
                return  # a repeated sample
            if s.stamp < self.last_stamp:
                if self.phase == "running":
                    self._fail("the sample time went back (the simulator was reset?) during the run")
                self.last_stamp = s.stamp
                return
            if self.period_ns is None:
                self.period_ns = s.stamp - self.last_stamp
                self.period = self.period_ns / NS
        self.last_stamp = s.stamp
        self.latest = s
        if not self.started_loop and self.start_call is not None:
            self.started_loop = True  # samples flow: the start service has done its job
        if self._ready_to_run():
            self._start_program(self.ready, s.position)
        lead = self.params["setpoint_lead"] * (self.period_ns or 0)
        if self.phase != "running" or self.program is None:
            self._mark_stream(s.stamp + lead)
            return
        if self.recorder is not None:
            self.recorder.add(s.stamp / NS, s.position, s.wrench, s.velocity)
        out = self.program.step(s, lead / NS)
        while self.program.completed and self.phase == "running":
            self._segment_done(*self.program.completed.pop(0))
        if self.phase != "running":
            self._mark_stream(s.stamp + lead)
            return
        if out is None:
            self._start_identification()
            self._mark_stream(s.stamp + lead)
            return
        # the desired state `setpoint_lead` samples ahead, stamped with that sample's time: joint_controller
        # applies it at that sample, so the arm follows the program sample by sample, not by DDS timing
        self.pub_setpoint.publish(m.joint_state(self.names, m.time_from_ns(s.stamp + lead), out[0], out[1]))
        self._set_progress(self.program.current.label, s.stamp)

    def _mark_stream(self, stamp_ns: int) -> None:
        """A joint_setpoint naming no joints (nothing changes) stamped ``stamp_ns``: a controller with
        trajectory.setpoint.wait answers every sample up to it, so that lockstep loop runs at this
        node's pace whatever the load, also while no program runs."""
        self.pub_setpoint.publish(m.joint_state([], m.time_from_ns(stamp_ns)))

    # ------------------------------------------------------------------ phases
    def _tick(self) -> None:
        """Start-up steps (connection, start service, planning) and the background jobs."""
        if self.finished:
            return
        if self.finish_at is not None:
            if time.monotonic() >= self.finish_at:
                self.finished = True
            return
        if self.phase == "waiting" and self.requested:
            self.subscribed = self.count_subscribers("joint_setpoint") > 0
            if self.ready is None and not self._needs_start_position():
                self._start_planning(None)  # plan first: the run then starts with the arm's first sample
            else:
                self._wait_for_arm()
        elif self.phase in ("planning", "identifying") and self.job is not None and not self.job.is_alive():
            self.job = None
            if self.job_error is not None:
                self._fail(self._describe(self.job_error))
            elif self.phase == "planning":
                self.ready = self.job_result  # the run starts in _on_sample, on a sample
                self.phase = "waiting"
                self.wait_since = None
            else:
                self._finish(self.job_result)

    def _needs_start_position(self) -> bool:
        """Joints neither moved nor held keep their start position: the plan then needs a sample."""
        return len(set(self.moving) | set(self.held)) < self.n

    def _ready_to_run(self) -> bool:
        return (self.phase == "waiting" and self.requested and self.ready is not None and self.started_loop
                and self.subscribed)

    def _wait_for_arm(self) -> None:
        now = time.monotonic()
        if self.wait_since is None:
            self.wait_since = now
            self._set_progress("waiting for joint_states, base_wrench and a joint_setpoint subscriber")
        timeout = self.params["connect_timeout"]
        if not self.started_loop:
            self._start_loop(now)
        elif self.ready is None and self.latest is not None and self.subscribed:
            self._start_planning(self.latest.position.copy())
            return
        if timeout > 0 and now - self.wait_since > timeout:
            missing = []
            if self.counts["joint_states"] == 0:
                missing.append("joint_states")
            if self.counts["base_wrench"] == 0:
                missing.append("base_wrench")
            if self.latest is None and not missing:
                missing.append("joint_states and base_wrench with matching stamps")
            if self.count_subscribers("joint_setpoint") == 0:
                missing.append("a joint_setpoint subscriber (joint_controller with trajectory.type:=setpoint)")
            if not self.started_loop:
                missing.append(f"the start service {self.params['start_service']} (or a connected loop)")
            self._fail(f"nothing from the arm after {timeout:g} s: no {', no '.join(missing)} "
                       f"(received {self.counts['joint_states']} joint_states, {self.counts['base_wrench']} "
                       "base_wrench); are arm_sim and joint_controller running on this ROS domain?")

    def _start_loop(self, now: float) -> None:
        """Call ``start_service`` once every link of the lockstep loop is seen (so no sample is lost)."""
        connected = (self.count_subscribers("joint_setpoint") >= 1 and self.count_publishers("joint_states") >= 1
                     and self.count_subscribers("joint_states") >= 2 and self.count_publishers("base_wrench") >= 1
                     and self.count_publishers("effort_command") >= 1
                     and self.count_subscribers("effort_command") >= 1)
        if self.start_call is None:
            if not connected:
                self.connected_since = None
                return
            if self.connected_since is None:
                self.connected_since = now
            if now - self.connected_since < 0.5:  # discovery settles; matching follows it
                return
            name = self.params["start_service"]
            if not hasattr(self, "_start_client"):
                self._start_client = self.create_client(Trigger, name)
            if not self._start_client.service_is_ready():
                return
            self.start_call = self._start_client.call_async(Trigger.Request())
            return
        if self.start_call.done():
            reply = self.start_call.result()
            if reply is not None and (reply.success or "already" in reply.message):
                self.get_logger().info(f"{self.params['start_service']}: {reply.message}")
                self.started_loop = True
                self.start_call = None
            else:
                self._fail(f"{self.params['start_service']} refused to start: "
                           f"{reply.message if reply is not None else self.start_call.exception()}")

    def _start_planning(self, start: np.ndarray | None) -> None:
        """Plan in the background; ``start`` (the arm's position) when joints keep their start position."""
        self.phase = "planning"
        label = ("designing the stops" if self.mode == "mass" else
                 "optimising the excitation" if self.excitation is None else "excitation from file")
        self._set_progress(f"planning: {label}")
        where = "" if start is None else f"arm at {np.round(start / DEG, 3).tolist()} deg; "
        self.get_logger().info(f"{where}planning: {label}")
        self._run_job(self._plan, self._rest_guess() if start is None else start)

    def _run_job(self, fn, *args) -> None:
        self.job_error = None
        self.job_result = None

        def work():
            try:
                self.job_result = fn(*args)
            except BaseException as err:  # reported by _tick
                self.job_error = err

        self.job = threading.Thread(target=work, name=f"identification-{self.phase}", daemon=True)
        self.job.start()

    def _describe(self, err: BaseException) -> str:
        from identification.data import DataError
        from identification.lsq import RankDeficientError

        if isinstance(err, (DataError, RankDeficientError, SetupError)):
            return str(err)
        return f"{type(err).__name__}: {err}"

    # ------------------------------------------------------------------ planning (background)
    def _plan(self, start: np.ndarray) -> Program:
        p = self.params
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
            lo, hi = self._box(start)
            if np.array_equal((lo, hi), self.planned[:2]):
                poses, info = self.planned[2], self.planned[3]
            else:  # unlisted joints at their start position: the design follows them
                poses, info = self._plan_mass(lo, hi)
                self._dry_run_mass(poses)
            self.poses, self.plan_info = poses, info
            for k, q in enumerate(poses):
                go(q, f"stop {k + 1}/{len(poses)}", k, "stop")
            self.get_logger().info(
                f"{len(poses)} stops, condition number {info['condition_number']:.4g} (unit-norm columns; "
                f"box diagonal alone {info['diagonal_condition_number']:.4g}), about "
                f"{sum(s.planned for s in segs):.1f} s of arm time (plus any wait for the arm to be still)")
            return Program(segs)
        # inertial
        traj = self.excitation if self.excitation is not None else self._optimise(start)
        self.traj = traj
        duration = p["inertial.periods"] * traj.period
        q_start = traj(np.array([0.0]))[0][0]
        go(q_start, "approach", 0, None)
        segs.append(Segment("follow", duration, q_start, trajectory=traj, tag=("motion",),
                            label="excitation"))
        here = segs[-1].end
        if p["inertial.static_pass"] == "stops":
            K = p["inertial.static_stops"]
            times = (np.arange(K) + 0.5) * traj.period / K
            poses = traj(times)[0]
            for k, q in enumerate(poses):
                go(q, f"static pass {k + 1}/{K}", k, "static")
        return Program(segs)

    def _optimise(self, start: np.ndarray):
        from identification.excitation import optimise_excitation

        p = self.params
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
        traj, info = optimise_excitation(
            self.model, moving, fixed, lower=lo, upper=hi, period=p["excitation.period"],
            harmonics=p["excitation.harmonics"], l=p["inertial.l"], d=p["inertial.d"],
            velocity_margin=p["excitation.velocity_margin"], torque_margin=p["excitation.torque_margin"],
            offsets=not static and p["inertial.offset"] == "estimate", structure="dynamic" if static else "full",
            seed=p["excitation.seed"], max_evals=p["excitation.max_evals"], budget=p["excitation.budget"])
        self.excitation_info = info
        self.get_logger().info(
            f"excitation: period {traj.period:g} s, {p['excitation.harmonics']} harmonics, condition number "
            f"{info['condition_number_scaled']:.4g} (filtered, unit-norm columns), peak velocity ratio "
            f"{info['velocity_ratio']:.2f}, torque ratio {info['torque_ratio']:.2f}, {info['evaluations']} "
            f"evaluations in {info['seconds']:.1f} s")
        return traj

    def _start_program(self, program: Program, start: np.ndarray) -> None:
        """Run ``program`` from this sample on; its first move starts where the arm is."""
        from identification.data import Recorder

        first = program.segments[0]
        p = self.params
        if first.kind == "move":
            first.q0 = start.copy()
            first.duration = move_duration(first.q1 - start, p["max_speed"], p["max_acceleration"],
                                           p["min_move_time"])
        self.start_q = start.copy()
        self.get_logger().info(f"running from {np.round(start / DEG, 3).tolist()} deg; setpoints "
                               f"{p['setpoint_lead']} samples ahead")
        self.program = program
        self.recorder = Recorder(self.names) if self.record_path is not None and self.mode == "mass" else None
        self.phase = "running"
        self.t_run = time.monotonic()
        self._set_progress(program.current.label)

    # ------------------------------------------------------------------ during the run
    def _segment_done(self, seg: Segment, samples: list[Sample]) -> None:
        if not seg.tag or not samples:
            return
        kind = seg.tag[0]
        last = samples[-1].position
        if kind == "settle":
            if seg.timed_out:
                p = self.params
                self.get_logger().warn(
                    f"{seg.label.split(':')[0]}: the moving joints were not still (below {p['rest_speed']:g} rad/s "
                    f"for {p['rest_time']:g} s) {p['settle_time'] + p['settle_timeout']:g} s after the move; using "
                    "the stop anyway (settle_timeout, rest_speed)")
            err = np.abs(last - seg.q0)
            j = int(np.argmax(err))
            if not self.first_move_checked:
                self.first_move_checked = True
                commanded = np.abs(seg.q0 - self.start_q)
                if commanded.max() > 2 * self.params["reach_tolerance"] and err[j] > 0.5 * commanded.max():
                    self._fail(f"the arm did not follow joint_setpoint: {self.names[j]} is still "
                               f"{err[j]:.4g} rad from its setpoint after the first move of {commanded.max():.4g} "
                               "rad (is joint_controller running with trajectory.type:=setpoint?)")
                    return
            if err[j] > self.params["reach_tolerance"]:
                self.get_logger().warn(f"{seg.label.split(':')[0]}: {self.names[j]} ended {err[j]:.4g} rad from its "
                                       f"setpoint (reach_tolerance {self.params['reach_tolerance']:g} rad)")
            return
        if kind in ("stop", "static"):
            Q = np.array([s.position for s in samples])
            span = Q.max(axis=0) - Q.min(axis=0)
            if span.max() > self.params["mass.stop_tolerance"]:
                j = int(np.argmax(span))
                self.get_logger().warn(f"{seg.label.split(':')[0]}: {self.names[j]} moved {span[j]:.3g} rad while "
                                       "the stop was averaged: not at rest (increase settle_time?)")
            self.windows[kind].append(samples)
            W = np.array([s.wrench for s in samples])
            self.get_logger().info(
                f"{seg.label.split(':')[0]} at {np.round(Q.mean(axis=0) / DEG, 3).tolist()} deg: {len(samples)} "
                f"samples, Mx {W[:, 3].mean():.4f} My {W[:, 4].mean():.4f} N·m (scatter "
                f"{W[:, 3:5].std(axis=0).max():.2g})")
        elif kind == "motion":
            self.windows["motion"] = samples
            self.get_logger().info(f"excitation done: {len(samples)} samples over {len(samples) * (self.period or 0):.1f} s")
            Q = np.array([s.position for s in samples])
            span = Q.max(axis=0) - Q.min(axis=0)
            tol = self.params["inertial.fixed_tolerance"]
            for j in sorted(set(range(self.n)) - set(self.moving)):
                if span[j] > tol:
                    self.get_logger().warn(
                        f"held joint {self.names[j]} moved {span[j]:.3g} rad during the excitation (more than "
                        f"inertial.fixed_tolerance {tol:g} rad): the identification treats it as moving, with "
                        "more base parameters and a worse condition number; hold it stiffer (its gains), excite "
                        "more gently (excitation.velocity_margin) or raise inertial.fixed_tolerance")

    def _start_identification(self) -> None:
        self.phase = "identifying"
        self._set_progress("identifying")
        wall = time.monotonic() - self.t_run
        self.get_logger().info(f"data complete ({wall:.1f} s wall); identifying")
        self._run_job(self._identify)

    # ------------------------------------------------------------------ identification (background)
    def _identify(self):
        from identification.data import Dataset, write_csv

        p = self.params
        source = f"live:{self.get_fully_qualified_name()}"
        self.output.parent.mkdir(parents=True, exist_ok=True)
        record = str(self.record_path) if self.record_path is not None else "not kept"
        if self.mode == "mass":
            from identification.mass import identify_mass, validate_mass

            stops = stops_from_windows(self.windows["stop"], self.names, source)
            result = identify_mass(self.model, stops, offsets=p["mass.offset"] == "estimate", axes=self.axes,
                                   fixed_tolerance=p["mass.fixed_tolerance"], solver=p["mass.solver"])
            result.validation = validate_mass(result, stops)
            result.validation["on"] = "identification data (the stops of this run)"
            result.data["live"] = {"settle_time": p["settle_time"], "average_time": p["mass.average_time"],
                                   "planned_condition_number": self.plan_info["condition_number"],
                                   "planned_stops_deg": np.round(self.poses / DEG, 4),
                                   "rest": self._rest_report(self.windows["stop"])}
            if self.recorder is not None:
                self.record_path.parent.mkdir(parents=True, exist_ok=True)
                write_csv(self.record_path, self.recorder.dataset(source))
            header = HEADER.format(kind="mass", chapter="4.2", urdf=self.model.source, source=source,
                                   record=record, torques="static")
            result.save(self.output, header)
            if self.plot_path is not None:
                from identification.plots import plot_mass_validation

                plot_mass_validation(result.validation, self.plot_path,
                                     title="Live mass identification: measured vs predicted base moments")
            return result
        from identification.inertial import identify_inertial, validate_inertial

        motion = self.windows["motion"]
        vel = np.array([s.velocity for s in motion]) if all(s.velocity is not None for s in motion) else None
        ds = Dataset(np.array([s.stamp for s in motion]) / NS, list(self.names), np.array([s.position for s in motion]),
                     np.array([s.wrench for s in motion]), vel, source=source)
        static = None
        if p["inertial.static_pass"] == "stops":
            from identification.mass import identify_mass, predict_static

            sstops = stops_from_windows(self.windows["static"], self.names, source + " (static pass)")
            sres = identify_mass(self.model, sstops, offsets=True, fixed_tolerance=p["inertial.fixed_tolerance"],
                                 realise_links=False)
            static = predict_static(sres, ds.position)
        result = identify_inertial(
            self.model, ds, static, offsets=p["inertial.offset"] == "estimate", l=p["inertial.l"], d=p["inertial.d"],
            velocity=p["inertial.velocity"], fixed_tolerance=p["inertial.fixed_tolerance"], solver=p["inertial.solver"],
            sampling=p["inertial.sampling"], sensor_bandwidth=p["inertial.sensor_bandwidth"],
            delay=p["inertial.wrench_delay"])
        result.validation = validate_inertial(result, ds, static, p["inertial.velocity"])
        result.validation["on"] = "identification data (the excitation of this run)"
        result.method["excitation"] = self.traj.to_dict()
        if static is not None:
            result.data["static_pass"] = (f"{len(sstops)} stops along the path; their mass parameters predict "
                                          "w_g + w_o at every motion sample (eqs 4.29-4.30)")
        if self.record_path is not None:
            self.record_path.parent.mkdir(parents=True, exist_ok=True)
            write_csv(self.record_path, ds)
        header = HEADER.format(kind="inertial", chapter="4.3", urdf=self.model.source, source=source,
                               record=record, torques="motion-induced" if static is not None else "full")
        result.save(self.output, header)
        if self.plot_path is not None:
            from identification.plots import plot_inertial_validation

            plot_inertial_validation(result.validation, self.plot_path,
                                     title="Live inertial identification: filtered base wrench")
        return result

    def _rest_report(self, windows: list[list[Sample]]) -> dict:
        """How still the arm was while each stop was averaged: per stop and joint, the largest
        |velocity| (rad/s, from joint_states) and the position span (rad)."""
        speed, span = [], []
        for w in windows:
            Q = np.array([s.position for s in w])
            span.append(Q.max(axis=0) - Q.min(axis=0))
            V = [s.velocity for s in w if s.velocity is not None]
            speed.append(np.abs(np.array(V)).max(axis=0) if V else np.full(self.n, np.nan))
        speed, span = np.array(speed), np.array(span)
        return {"joints": list(self.names),
                "max_speed": {j: float(x) for j, x in zip(self.names, speed.max(axis=0))},
                "max_span": {j: float(x) for j, x in zip(self.names, span.max(axis=0))},
                "per_stop_max_speed": speed.max(axis=1)}

    # ------------------------------------------------------------------ the end
    def _finish(self, result) -> None:
        self.result = result
        self.phase = "done"
        lsq = result.lsq
        summary = (f"{len(result.values)} base parameters, condition number {lsq.condition_number:.4g} "
                   f"(unit-norm columns {lsq.condition_number_scaled:.4g}); wrote {self.output}")
        extra = [str(x) for x in (self.plot_path, self.record_path) if x is not None]
        self.get_logger().info(f"done: {summary}" + (f" (and {', '.join(extra)})" if extra else "")
                               + "\n" + result.table())
        self._set_progress(f"done: {summary}", force=True)
        self._end(0)

    def _fail(self, reason: str) -> None:
        self.phase = "failed"
        self.get_logger().error(f"identification failed: {reason}")
        self._set_progress(f"failed: {reason}", force=True)
        self._end(1)

    def _end(self, code: int) -> None:
        self.exit_code = code
        self.requested = False
        if self.params["exit_when_done"]:
            self.finish_at = time.monotonic() + 0.5  # let the last progress message go out
        else:
            self.get_logger().info("idle: call ~/start to run again")

    # ------------------------------------------------------------------ progress
    def _steps(self) -> tuple[int, int]:
        if self.program is None:
            return 0, 0
        seg = self.program.current
        kinds = [s.tag for s in self.program.segments if s.tag and s.tag[0] in ("stop", "static")]
        total = len(kinds)
        done = len(self.windows["stop"]) + len(self.windows["static"])
        if seg is None:
            return total, total
        return min(done + 1, total), total

    def _set_progress(self, message: str, stamp: int | None = None, force: bool = False) -> None:
        self.message = message
        self._publish_progress(force=force)

    def _publish_progress(self, force: bool = False) -> None:
        """On every change of phase or message (and once a second): ~/progress; moves in the log."""
        if not hasattr(self, "_last_progress"):
            return
        key = (self.phase, self.message)
        changed = key != self._last_progress
        if not (changed or force):
            return
        self._last_progress = key
        step, steps = self._steps()
        running = self.phase == "running" and self.program is not None
        percent = self.program.percent(self.last_stamp) if running else \
            {"done": 100.0, "identifying": 100.0}.get(self.phase, 0.0)
        text = f"{self.mode}: {self.message}" + (f" ({percent:.0f} %)" if running else "")
        if changed and running and not self.message.endswith(("settling", "averaging")):
            self.get_logger().info(text)
        status = DiagnosticStatus(name="identification", hardware_id=self.params["robot"])
        status.level = DiagnosticStatus.ERROR if self.phase == "failed" else DiagnosticStatus.OK
        status.message = text
        sim_time = "" if self.last_stamp is None else f"{self.last_stamp / NS:.3f}"
        status.values = [KeyValue(key="mode", value=self.mode), KeyValue(key="phase", value=self.phase),
                         KeyValue(key="step", value=str(step)), KeyValue(key="steps", value=str(steps)),
                         KeyValue(key="percent", value=f"{percent:.1f}"), KeyValue(key="sim_time", value=sim_time),
                         KeyValue(key="output", value=str(self.output))]
        if self.result is not None:
            status.values.append(KeyValue(key="condition_number", value=f"{self.result.lsq.condition_number:.6g}"))
        msg = DiagnosticArray(status=[status])
        if self.last_stamp is not None:
            msg.header.stamp = m.time_from_ns(self.last_stamp)
        self.pub_progress.publish(msg)


def _spin(node: IdentificationNode, executor) -> None:
    while not node.finished and node.context.ok():
        executor.spin_once(timeout_sec=0.1)


def main(argv=None) -> int:
    made: list[IdentificationNode] = []

    def make():
        made.append(IdentificationNode())
        return made[-1]

    code = spin_main("identification", make, argv, spin=_spin)
    return code if code or not made else made[0].exit_code


if __name__ == "__main__":
    sys.exit(main())
