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

Errors name what is wrong: a missing column, a non-numeric value (line and column), an unknown
joint, a missing topic.
"""
from __future__ import annotations

import argparse
import csv
import math
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .ros_env import CommandError

WRENCH_COLUMNS = ["force.x", "force.y", "force.z", "torque.x", "torque.y", "torque.z"]
NS = 1_000_000_000


@dataclass
class Samples:
    time: list[str]  # as written to the output
    seconds: np.ndarray  # (N,) s relative to the first sample (exact steps for the filter)
    position: np.ndarray  # (N, n)
    velocity: np.ndarray | None  # (N, n)
    wrench: np.ndarray  # (N, 6)


# ------------------------------------------------------------------ input
def read_csv(path: Path, joint_names: list[str]) -> Samples:
    try:
        f = open(path, newline="")
    except OSError as err:
        raise CommandError(f"cannot read {path}: {err.strerror}") from None
    with f:
        reader = csv.reader(f)
        header = next(reader, None)
        if not header:
            raise CommandError(f"{path}: empty file (expected a header row)")
        header = [h.strip() for h in header]
        index = {name: k for k, name in enumerate(header)}
        unknown = [h for h in header if h.endswith(".position") and h[: -len(".position")] not in joint_names]
        if unknown:
            raise CommandError(f"{path}: unknown joint '{unknown[0][:-len('.position')]}' (column "
                               f"'{unknown[0]}'); the URDF's joints are {joint_names}")
        required = ["time"] + [f"{j}.position" for j in joint_names] + WRENCH_COLUMNS
        missing = [c for c in required if c not in index]
        if missing:
            raise CommandError(f"{path}: missing column '{missing[0]}'"
                               + (f" (and {len(missing) - 1} more: {missing[1:]})" if len(missing) > 1 else ""))
        vel_cols = [f"{j}.velocity" for j in joint_names]
        has_velocity = all(c in index for c in vel_cols)
        wanted = required + (vel_cols if has_velocity else [])
        cols = [index[c] for c in wanted]
        times, rows = [], []
        for lineno, row in enumerate(reader, start=2):
            if not row or all(not cell.strip() for cell in row):
                continue
            values = []
            for name, k in zip(wanted, cols):
                cell = row[k].strip() if k < len(row) else ""
                try:
                    x = float(cell)
                except ValueError:
                    raise CommandError(f"{path}: line {lineno}, column '{name}': {cell!r} is not a number") from None
                if not math.isfinite(x):
                    raise CommandError(f"{path}: line {lineno}, column '{name}': {cell!r} is not a finite number")
                values.append(x)
            if rows and values[0] <= rows[-1][0]:
                raise CommandError(f"{path}: line {lineno}: time {values[0]} s is not after the previous "
                                   f"row's {rows[-1][0]} s")
            times.append(row[index["time"]].strip())
            rows.append(values)
    if not rows:
        raise CommandError(f"{path}: no data rows")
    data = np.array(rows)
    n = len(joint_names)
    return Samples(time=times, seconds=data[:, 0] - data[0, 0], position=data[:, 1:1 + n],
                   velocity=data[:, 7 + n:7 + 2 * n] if has_velocity else None, wrench=data[:, 1 + n:7 + n])


def read_bag(path: Path, joint_names: list[str], js_topic: str, wrench_topic: str, tolerance: float,
             sensor_frame: str, stderr=sys.stderr) -> Samples:
    from rosbags.rosbag2 import Reader
    from rosbags.typesys import Stores, get_typestore

    from basesense_ros.messages import select
    from basesense_ros.stamp_join import StampJoin

    typestore = get_typestore(Stores.ROS2_JAZZY)
    try:
        reader = Reader(path)
        reader.open()
    except Exception as err:  # rosbags raises its own error types for a bad directory
        raise CommandError(f"cannot open bag {path}: {err}") from None
    try:
        topics = {c.topic: c for c in reader.connections}
        for topic, kind in ((js_topic, "sensor_msgs/msg/JointState"), (wrench_topic, "geometry_msgs/msg/WrenchStamped")):
            if topic not in topics:
                raise CommandError(f"bag {path} has no topic '{topic}'; topics: {sorted(topics)}")
            if topics[topic].msgtype != kind:
                raise CommandError(f"bag {path}: topic '{topic}' is {topics[topic].msgtype}, expected {kind}")
        join = StampJoin((wrench_topic, js_topic), int(round(tolerance * NS)))
        pairs, skipped = [], {}
        conns = [c for c in reader.connections if c.topic in (js_topic, wrench_topic)]
        for conn, _, raw in reader.messages(connections=conns):
            msg = typestore.deserialize_cdr(raw, conn.msgtype)
            stamp = msg.header.stamp.sec * NS + msg.header.stamp.nanosec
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
                raise CommandError(f"bag {path}: stamps on {conn.topic} jump back at "
                                   f"{stamp / NS:.9f} s (two runs in one bag?)")
            pairs += offer.joined
    finally:
        reader.close()
    for topic, reasons in skipped.items():
        print(f"basesense estimate: skipped {len(reasons)} malformed messages on {topic} (first: {reasons[0]})",
              file=stderr)
    if not pairs:
        raise CommandError(f"bag {path}: no joint_states/base_wrench pairs within {tolerance} s")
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
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(["time"] + [f"{j}.effort" for j in names])
    for t, row in zip(times, torques):
        writer.writerow([t] + [repr(float(x)) for x in row])


def run(args: argparse.Namespace) -> int:
    from arm_description import urdf_path
    from arm_description.model import ArmModel
    from ft_estimator import EstimatorConfig, FilterConfig, TorqueEstimator, load_parameters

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
    if source.is_dir():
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
        try:
            with open(args.output, "w", newline="") as out:
                write_csv(out, samples.time, estimator.output_names, torques)
        except OSError as err:
            raise CommandError(f"cannot write {args.output}: {err.strerror}") from None
        screened = "" if checked is None else f", {checked.invalid} implausible (NaN)"
        print(f"basesense estimate: {len(torques)} samples{screened}, mode {config.mode}, joints "
              f"{estimator.output_names} -> {args.output}", file=sys.stderr)
    return 0


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        "estimate", help="joint torques from a recorded CSV or bag (ft_estimator, offline)",
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--urdf", required=True, help="URDF file or robot name (puma550, titan2, testarm)")
    p.add_argument("--input", required=True, help="samples CSV file or rosbag2 directory")
    p.add_argument("--output", required=True, help="torques CSV file ('-' for standard output)")
    p.add_argument("--mode", default="static", choices=["static", "tare", "dynamic"])
    p.add_argument("--params", help="identified parameter YAML (sensor offset/calibration, link inertias)")
    p.add_argument("--sensor-frame", default="base_ft_sensor", help="URDF link at the sensor centre")
    p.add_argument("--remove-gravity", action="store_true", help="subtract the gravity torque (eq 2.6)")
    p.add_argument("--joints", help="comma-separated joints to estimate (default: all)")
    p.add_argument("--joint-states-topic", default="/joint_states")
    p.add_argument("--wrench-topic", default="/base_wrench")
    p.add_argument("--stamp-tolerance", type=float, default=0.001, help="bag pairing tolerance [s]")
    p.add_argument("--filter-method", default="svf", choices=["svf", "savgol"])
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
    parser = argparse.ArgumentParser(prog="basesense")
    add_parser(parser.add_subparsers(dest="command"))
    args = parser.parse_args(["estimate", *(sys.argv[1:] if argv is None else argv)])
    try:
        return args.func(args)
    except CommandError as exc:
        print(f"basesense estimate: error: {exc}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
