"""The identification node's parameters: specs (defaults, ranges, descriptions; the names of
``config/identification.yaml``) and their start-up checks against the URDF, pure Python (no ROS):
:mod:`basesense_ros.params` declares the specs on the node, :func:`check_setup` turns the values into
the :class:`identification.motion.Experiment` the motion program is planned from, or a
:class:`SetupError` naming the parameter and what was expected.
"""
from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import numpy as np

from basesense_ros.param_spec import Param
from basesense_ros.robot import robot_description_params
from identification.pipeline import OptionError, parse_axes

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


def _choices(name, default, description, choices):
    """A string parameter limited to ``choices``."""
    return Param(name, default, description, choices=tuple(choices))


def node_params() -> list[Param]:
    """Every parameter of the identification node, with its default, range and description."""
    P = Param
    return [
        *robot_description_params(),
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
        # the fit (both modes; see basesense identify --help)
        _choices("fit", "consistent", "consistent: least squares constrained to physical links (every link's "
                 "pseudo-inertia positive definite; mass mode: every mass positive), the loss against the "
                 "unconstrained fit reported; lsq: the unconstrained least squares", ("consistent", "lsq")),
        P("prior_weight", 0.0, "weight of the URDF's nominal values as a prior in the fit (0: none)", 0.0, 1e12),
        _choices("noise", "auto", "axis weights and standard deviations: auto (mass: the scatter within the stops; "
                 "inertial: the samples at rest, else the residuals), rest, residual, or given (noise_sigma)",
                 ("auto", "rest", "residual", "given")),
        P("noise_sigma", [0.5, 0.5, 0.5, 0.05, 0.05, 0.05], "sensor noise per axis (fx fy fz mx my mz, one sample) "
          "with noise: given", 1e-12, 1e6, length=6, unit="N, N·m"),
        _choices("robust", "none", "huber: stops / samples far off the fit downweighted (outliers)", ("none", "huber")),
        P("strict", False, "a warning (a parameter's std above its value, a poor condition number, a validation "
          "error far above the noise, links that are not physical) fails the run (the file is still written)"),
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
        # offline only (config/identification.yaml serves basesense identify too): the node takes its
        # stops from its own motion program; declared so that the shared file is not refused
        P("mass.min_stop_samples", 5, "offline only (basesense identify mass --min-stop-samples): groups of "
          "fewer samples are motion; not used by the node", 1, 10**9),
        P("mass.settle", 0, "offline only (basesense identify mass --settle): samples dropped at the start of "
          "each stop; not used by the node", 0, 10**9),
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
        _choices("inertial.sampling", "point", "how a wrench sample relates to the motion: point (the wrench at "
                 "the sample instants, as arm_sim and ROS drivers give it), zoh, sensor (see basesense identify "
                 "inertial --help)", ("point", "zoh", "sensor")),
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


class SetupError(OptionError):
    """A start-up problem the user can fix (printed, exit status 2)."""


def joint_box(model, prefix: str, values: dict, moving_required: bool = True):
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


def load_excitation(path: str, joints: int):
    """The Fourier excitation of ``excitation.file`` (an identification_inertial.yaml's
    ``method.excitation``, or its own mapping q0, a, b, omega) for ``joints`` joints."""
    import yaml

    from identification.excitation import FourierTrajectory

    try:
        doc = yaml.safe_load(Path(path).read_text())
        d = doc.get("method", {}).get("excitation", doc) if isinstance(doc, dict) else None
        traj = FourierTrajectory.from_dict(d)
    except (OSError, yaml.YAMLError, KeyError, TypeError, ValueError, AttributeError) as err:
        raise SetupError(f"excitation.file {path!r}: not a Fourier excitation ({err})") from None
    if traj.q0.size != joints:
        raise SetupError(f"excitation.file {path!r} is for {traj.q0.size} joints, the URDF has {joints}")
    return traj


def check_setup(model, values: dict):
    """Everything that can be checked before the arm moves, with the reason (SetupError): the joint
    box of the mode, its axes, the excitation file; in mode mass a dry run of the planned stops
    (URDF-predicted wrenches) through the library's own checks (too few stops for the base
    parameters, rank). Returns the :class:`identification.motion.Experiment`."""
    from identification.data import DataError
    from identification.lsq import RankDeficientError
    from identification.motion import Experiment

    mode = values["mode"]
    if mode == "mass":
        try:
            axes = parse_axes(values["mass.axes"], "mass.axes")
        except OptionError as err:
            raise SetupError(str(err)) from None
        moving, lower, upper, held = joint_box(model, "mass", values)
        exp = Experiment(model, mode, values, moving, lower, upper, held, axes=axes)
        lo, hi = exp.box(exp.rest_guess())
        poses, info = exp.plan_mass(lo, hi)
        try:
            exp.dry_run_mass(poses)
        except (DataError, RankDeficientError) as err:
            raise SetupError(f"mass.stops = {values['mass.stops']}: {err}") from None
        exp.planned = (lo, hi, poses, info)
        return exp
    moving, lower, upper, held = joint_box(model, "inertial", values)
    if values["inertial.sampling"] == "sensor" and values["inertial.sensor_bandwidth"] <= 0:
        raise SetupError("inertial.sampling = sensor needs inertial.sensor_bandwidth (Hz) > 0")
    excitation = load_excitation(values["excitation.file"], model.nq) if values["excitation.file"] else None
    return Experiment(model, mode, values, moving, lower, upper, held, excitation=excitation)


def fit_options(values: dict, mode: str) -> dict:
    """The pipeline's fit options (fit, prior_weight, noise, robust, strict) from the parameters."""
    noise = values["noise"]
    if noise == "given":
        noise = list(values["noise_sigma"])
    elif noise == "auto":
        noise = "rest" if mode == "mass" else "auto"
    return {"fit": values["fit"], "prior_weight": values["prior_weight"], "noise": noise,
            "robust": None if values["robust"] == "none" else values["robust"], "strict": bool(values["strict"])}


def mass_options(values: dict, axes):
    """The pipeline's :class:`identification.pipeline.MassOptions` from the node's parameters."""
    from identification.pipeline import MassOptions

    return MassOptions(offsets=values["mass.offset"] == "estimate", axes=axes,
                       fixed_tolerance=values["mass.fixed_tolerance"], solver=values["mass.solver"],
                       **fit_options(values, "mass"))


def inertial_options(values: dict):
    """The pipeline's :class:`identification.pipeline.InertialOptions` from the node's parameters."""
    from identification.pipeline import InertialOptions

    p = values
    return InertialOptions(
        offsets=p["inertial.offset"] == "estimate", l=p["inertial.l"], d=p["inertial.d"],
        velocity=p["inertial.velocity"], fixed_tolerance=p["inertial.fixed_tolerance"], solver=p["inertial.solver"],
        sampling=p["inertial.sampling"], sensor_bandwidth=p["inertial.sensor_bandwidth"],
        delay=p["inertial.wrench_delay"], **fit_options(p, "inertial"))
