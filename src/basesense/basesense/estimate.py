"""``basesense estimate``: joint torques from a recorded run, offline (no DDS), with ft_estimator.

    basesense estimate --urdf <file|robot> --input <samples.csv | bag_dir> --output <torques.csv>
                       [--mode static|tare|dynamic] [--params <identified.yaml>]
                       [--sensor-frame base_ft_sensor] [--remove-gravity] [--joints j1,j2,...]
                       [--joint-states-topic /joint_states] [--wrench-topic /base_wrench]
                       [--stamp-tolerance 0.001] [--filter-method svf|savgol] [--filter-cutoff 10]
                       [--measured-velocity] [--per-sample] [--no-plausibility]

Also runnable as ``python -m basesense.estimate ...``. The computation is the node's
(:class:`ft_estimator.TorqueEstimator`, one sample after the other, the first sample is the tare),
vectorised over all samples by :mod:`ft_estimator.batch` when the configuration allows it (``static``,
``tare``, and ``dynamic`` with the svf filter; the same numbers to rounding, about 1e-14 relative,
some hundred times faster); ``dynamic`` with ``--filter-method savgol``, or ``--per-sample``, feeds
the samples one by one (bit for bit the node's arithmetic).

CSV input convention (one row per sample, header row first, comma separated):
  - ``time``: sample time in s (strictly increasing);
  - ``<joint>.position`` for every joint of the URDF (rad), e.g. ``joint_1.position``;
    optionally ``<joint>.velocity`` (rad/s; used only with ``--measured-velocity``);
  - ``force.x force.y force.z torque.x torque.y torque.z``: the wrench the arm exerts on the sensor,
    in the sensor frame, about its centre (N, N·m), raw (the parameter file's sensor offset and
    calibration matrix are applied, as in the node);
  - any other column is ignored, except a ``<name>.position`` column whose joint is not in the
    URDF, which is an error (the file is probably from another robot).
Output CSV: ``time`` plus ``<joint>.effort`` (N·m) for each estimated joint, one row per input row.
A sample that fails ft_estimator's plausibility checks (:mod:`ft_estimator.plausibility`, the node's
default limits, checked in order like the node) is not fed to the estimator and its row is NaN; the
count and the first reasons go to stderr (``--no-plausibility``: use every sample).

Bag input (a rosbag2 directory, read with rosbags): sensor_msgs/JointState on
``--joint-states-topic`` and geometry_msgs/WrenchStamped on ``--wrench-topic``, paired by header
stamp within ``--stamp-tolerance`` like the node (one row per paired wrench; ``time`` is the wrench
stamp in s). Malformed messages are skipped and counted on stderr.

Inputs are read by basesense_io (the same checks for every command): errors name the file, the
place (line and column, topic) and what was expected. The output is refused if it is an input (any
name: symlink, hard link), written to a temporary file and renamed; a missing folder is created.
A bag whose recording was killed is pointed to ``basesense bag reindex``.
"""
from __future__ import annotations

import argparse
import csv
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from basesense_io import InputError

from .ros_env import CommandError

WRENCH_COLUMNS = ["force.x", "force.y", "force.z", "torque.x", "torque.y", "torque.z"]
NS = 1_000_000_000


@dataclass
class Samples:
    """Paired joint states and base wrenches of a recording, in time order, as the estimator takes them."""
    time: list[str]  # as written to the output
    seconds: np.ndarray  # (N,) s relative to the first sample (exact steps for the filter)
    position: np.ndarray  # (N, n)
    velocity: np.ndarray | None  # (N, n)
    wrench: np.ndarray  # (N, 6)


# ------------------------------------------------------------------ input
def read_csv(path: Path, joint_names: list[str]) -> Samples:
    """The samples CSV ``path`` (:func:`basesense_io.samples.read_samples_csv`: the convention and
    its checks are shared with ``basesense identify``)."""
    from basesense_io.samples import read_samples_csv

    cols = read_samples_csv(path, joint_names)
    return Samples(time=cols.time_text, seconds=cols.time - cols.time[0], position=cols.position,
                   velocity=cols.velocity, wrench=cols.wrench)


def read_bag(path: Path, joint_names: list[str], js_topic: str, wrench_topic: str, tolerance: float,
             sensor_frame: str, stderr=sys.stderr) -> Samples:
    """The samples of a rosbag2 bag: ``js_topic`` and ``wrench_topic`` paired by stamp within ``tolerance`` s
    (unpaired and malformed messages counted on ``stderr``)."""
    from basesense_io.bag import messages, open_bag, stamp_ns
    from basesense_ros.messages import select
    from basesense_ros.stamp_join import StampJoin

    with open_bag(path) as reader:
        topics = {c.topic: c for c in reader.connections}
        for topic, kind in ((js_topic, "sensor_msgs/msg/JointState"), (wrench_topic, "geometry_msgs/msg/WrenchStamped")):
            if topic not in topics:
                raise InputError(path, f"topic {topic}", f"not in the bag (expected {kind}); "
                                                         f"the topics are {sorted(topics)}")
            if topics[topic].msgtype != kind:
                raise InputError(path, f"topic {topic}", f"is {topics[topic].msgtype}, expected {kind}")
        join = StampJoin((wrench_topic, js_topic), int(round(tolerance * NS)))
        pairs, skipped = [], {}
        conns = [c for c in reader.connections if c.topic in (js_topic, wrench_topic)]
        for conn, _, msg in messages(reader, conns, path):
            stamp = stamp_ns(msg)
            try:
                if conn.topic == js_topic:
                    q = select(msg, "position", joint_names)
                    v = select(msg, "velocity", joint_names) if len(msg.velocity) else None
                    payload = (q, v)
                    if not np.all(np.isfinite(q)):
                        raise ValueError("non-finite joint positions")
                else:
                    f, t = msg.wrench.force, msg.wrench.torque
                    payload = np.array([f.x, f.y, f.z, t.x, t.y, t.z])
                    if msg.header.frame_id and msg.header.frame_id != sensor_frame:
                        raise ValueError(f"frame '{msg.header.frame_id}' is not the sensor frame '{sensor_frame}'")
                    if not np.all(np.isfinite(payload)):
                        raise ValueError("non-finite wrench")
            except ValueError as err:
                skipped.setdefault(conn.topic, []).append(str(err))
                continue
            offer = join.offer(conn.topic, stamp, payload)
            if offer.restarted:
                raise InputError(path, f"topic {conn.topic}", f"stamps jump back at {stamp / NS:.9f} s "
                                                              "(two runs in one bag?); expected one run")
            pairs += offer.joined
    for topic, reasons in skipped.items():
        print(f"basesense estimate: skipped {len(reasons)} malformed messages on {topic} (first: {reasons[0]})",
              file=stderr)
    if not pairs:
        raise InputError(path, f"topics {js_topic}, {wrench_topic}",
                         f"no joint_states/base_wrench pairs within {tolerance} s")
    stamps = np.array([p.stamp for p in pairs], dtype=np.int64)
    velocity = [p.values[js_topic][1] for p in pairs]
    return Samples(time=[f"{s // NS}.{s % NS:09d}" for s in stamps],
                   seconds=(stamps - stamps[0]) * 1e-9,
                   position=np.array([p.values[js_topic][0] for p in pairs]),
                   velocity=None if any(v is None for v in velocity) else np.array(velocity),
                   wrench=np.array([p.values[wrench_topic] for p in pairs]))


# ------------------------------------------------------------------ computation and output
def estimate(estimator, samples: Samples, batch: bool | None = None, valid: np.ndarray | None = None) -> np.ndarray:
    """Output-joint torques (N, k) of a fresh ``estimator`` fed the samples one after the other like the
    node does. ``batch``: None = vectorised (:func:`ft_estimator.batch.estimate_run`) when
    :func:`ft_estimator.batch.supported` allows the configuration, True = require it (ValueError if
    not), False = the per-sample loop. ``valid`` (N,) bool (e.g. :func:`screen_samples`): the other
    samples are not fed to the estimator (as the node skips an implausible one) and come out as NaN."""
    from ft_estimator.batch import estimate_run, supported

    if valid is not None:
        keep = np.asarray(valid, dtype=bool)
        out = np.full((len(samples.seconds), len(estimator.output_names)), np.nan)
        if keep.any():
            out[keep] = estimate(estimator, Samples([t for t, k in zip(samples.time, keep) if k],
                                                    samples.seconds[keep], samples.position[keep],
                                                    None if samples.velocity is None else samples.velocity[keep],
                                                    samples.wrench[keep]), batch)
        return out
    if batch is None:
        batch = supported(estimator.config)
    if batch:
        return np.ascontiguousarray(estimate_run(estimator, samples.seconds, samples.position, samples.wrench,
                                                 samples.velocity))
    out = np.empty((len(samples.seconds), len(estimator.output_names)))
    for k in range(len(samples.seconds)):
        v = None if samples.velocity is None else samples.velocity[k]
        est = estimator.update(samples.seconds[k], samples.position[k], samples.wrench[k], v)
        out[k] = estimator.output(est)
    return out


def screen_samples(estimator, samples: Samples):
    """The plausibility of every sample (``ft_estimator.plausibility.screen`` with the node's default
    limits for the estimator's arm, on the calibrated wrenches, in order like the node)."""
    from ft_estimator.batch import calibrate
    from ft_estimator.plausibility import Plausibility, screen

    return screen(Plausibility(estimator.model), samples.seconds, samples.position,
                  calibrate(estimator.calibration, samples.wrench))


def write_csv(out, times: list[str], names: list[str], torques: np.ndarray) -> None:
    """Write the joint torques (N·m), one row per sample: ``time`` then ``<joint>.effort``."""
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(["time"] + [f"{j}.effort" for j in names])
    for t, row in zip(times, torques):
        writer.writerow([t] + [repr(float(x)) for x in row])


def run(args: argparse.Namespace) -> int:
    """Estimate joint torques from the CSV or bag of ``args`` with ft_estimator's offline path; the exit
    status."""
    from arm_description import urdf_path
    from arm_description.model import ArmModel
    from basesense_io.outputs import atomic_output, check_outputs
    from ft_estimator import EstimatorConfig, FilterConfig, TorqueEstimator, load_parameters

    check_outputs({"--output": args.output}, [args.input, args.params, args.urdf if args.urdf.endswith(".urdf") else None])
    try:
        model = ArmModel.from_urdf(urdf_path(args.urdf), args.sensor_frame)
    except (FileNotFoundError, ValueError) as err:
        raise CommandError(str(err)) from None
    joints = None
    if args.joints:
        joints = tuple(j.strip() for j in args.joints.split(",") if j.strip())
    try:
        config = EstimatorConfig(mode=args.mode, remove_gravity=args.remove_gravity, joints=joints,
                                 filter=FilterConfig(method=args.filter_method, cutoff=args.filter_cutoff),
                                 use_measured_velocity=args.measured_velocity,
                                 stamp_tolerance=args.stamp_tolerance)
        parameters = load_parameters(args.params) if args.params else None
        estimator = TorqueEstimator(model, config, parameters=parameters)
    except (ValueError, FileNotFoundError) as err:
        raise CommandError(str(err)) from None
    source = Path(args.input)
    if source.is_dir() or source.suffix in (".mcap", ".db3"):
        samples = read_bag(source, model.joint_names, args.joint_states_topic, args.wrench_topic,
                           args.stamp_tolerance, args.sensor_frame)
    elif source.is_file():
        samples = read_csv(source, model.joint_names)
    else:
        raise CommandError(f"input {source} does not exist (a CSV file or a rosbag2 directory)")
    if args.measured_velocity and samples.velocity is None:
        raise CommandError(f"--measured-velocity needs recorded velocities: {source} has no "
                           f"'<joint>.velocity' for every joint")
    checked = None if args.no_plausibility else screen_samples(estimator, samples)
    torques = estimate(estimator, samples, batch=False if args.per_sample else None,
                       valid=None if checked is None else checked.valid)
    if checked is not None and checked.invalid:
        print(f"basesense estimate: {checked.summary()}: their rows are NaN", file=sys.stderr)
    if args.output == "-":
        write_csv(sys.stdout, samples.time, estimator.output_names, torques)
    else:
        with atomic_output(args.output, "w", newline="") as out:
            write_csv(out, samples.time, estimator.output_names, torques)
        screened = "" if checked is None else f", {checked.invalid} implausible (NaN)"
        print(f"basesense estimate: {len(torques)} samples{screened}, mode {config.mode}, joints "
              f"{estimator.output_names} -> {args.output}", file=sys.stderr)
    return 0


def add_parser(subparsers) -> None:
    """The ``estimate`` command on ``subparsers``."""
    p = subparsers.add_parser(
        "estimate", help="joint torques from a recorded CSV or bag (ft_estimator, offline)",
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--urdf", required=True, help="URDF file or robot name (puma550, titan2, testarm)")
    p.add_argument("--input", required=True, help="samples CSV file or rosbag2 directory")
    p.add_argument("--output", required=True, help="torques CSV file ('-' for standard output)")
    p.add_argument("--mode", default="static", choices=["static", "tare", "dynamic"],
                   help="estimator mode (see ft_estimator: static eq 2.7, tare eqs 2.10-2.11, dynamic eqs 2.7-2.9)")
    p.add_argument("--params", help="identified parameter YAML (sensor offset/calibration, link inertias)")
    p.add_argument("--sensor-frame", default="base_ft_sensor", help="URDF link at the sensor centre")
    p.add_argument("--remove-gravity", action="store_true", help="subtract the gravity torque (eq 2.6)")
    p.add_argument("--joints", help="comma-separated joints to estimate (default: all)")
    p.add_argument("--joint-states-topic", default="/joint_states", help="bag input: the JointState topic")
    p.add_argument("--wrench-topic", default="/base_wrench", help="bag input: the WrenchStamped topic")
    p.add_argument("--stamp-tolerance", type=float, default=0.001, help="bag pairing tolerance [s]")
    p.add_argument("--filter-method", default="svf", choices=["svf", "savgol"],
                   help="dynamic mode: velocity/acceleration filter (state-variable or Savitzky-Golay)")
    p.add_argument("--filter-cutoff", type=float, default=10.0, help="svf cutoff [Hz]")
    p.add_argument("--measured-velocity", action="store_true",
                   help="dynamic mode: use the recorded velocities instead of the filter's")
    p.add_argument("--per-sample", action="store_true",
                   help="feed the samples one by one like the node (bit-identical to it; default: "
                        "vectorised when the mode allows, equal to rounding)")
    p.add_argument("--no-plausibility", action="store_true",
                   help="use every sample (default: samples failing ft_estimator's plausibility checks with "
                        "their default limits -- sensor range, rate, the arm's model, effort limits -- are "
                        "not used and come out as NaN, counted on stderr)")
    p.set_defaults(func=run)


def main(argv: list[str] | None = None) -> int:
    """``basesense estimate`` as a program of its own; the exit status."""
    parser = argparse.ArgumentParser(prog="basesense")
    add_parser(parser.add_subparsers(dest="command"))
    args = parser.parse_args(["estimate", *(sys.argv[1:] if argv is None else argv)])
    try:
        return args.func(args)
    except (CommandError, InputError) as exc:
        print(f"basesense estimate: error: {exc}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
