"""``basesense identify mass|inertial``: mass and inertial parameters of an arm from its base sensor.

    basesense identify mass     --urdf <robot or file> --input <csv or bag dir> --output <params.yaml> [--plot file.png]
    basesense identify inertial --urdf <robot or file> --input <csv or bag dir> --output <params.yaml> [--plot file.png]
                                [--static <csv or bag>]

Input CSV: a ``time`` column (s); per joint ``<joint>.position`` (rad), optionally
``<joint>.velocity`` (rad/s); the wrench the arm exerts on the sensor in the sensor frame as
``force.x force.y force.z`` (N) ``torque.x torque.y torque.z`` (N·m); other columns are ignored.
A bag directory gives ``joint_states`` (sensor_msgs/JointState) and ``base_wrench``
(geometry_msgs/WrenchStamped), matched by stamp.

``mass``: samples are grouped into stops (positions within ``--stop-tolerance`` of the stop's first
sample) and averaged (thesis 4.2). ``inertial``: a time series at a constant period; with
``--static`` (the same positions at rest) gravity and offset are subtracted (eq 4.30), otherwise
they are identified with the rest. The output YAML holds the base parameters (names, expressions,
values, standard deviations), the condition number, the data used and, for ft_estimator, ``sensor``
(offset, calibration matrix) and ``links`` (one physically consistent realisation).
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

try:
    from .ros_env import CommandError
except ImportError:  # pragma: no cover - basesense without its ROS helpers
    class CommandError(Exception):
        pass


def _common(p: argparse.ArgumentParser) -> None:
    p.add_argument("--urdf", required=True, help="robot name (puma550, titan2, testarm) or URDF path")
    p.add_argument("--input", required=True, help="CSV file or rosbag2 directory")
    p.add_argument("--output", required=True, help="parameter YAML to write")
    p.add_argument("--plot", help="validation PNG to write")
    p.add_argument("--report", help="markdown report to write (parameters, consistency)")
    p.add_argument("--validate", help="other data (CSV/bag) to validate the parameters on")
    p.add_argument("--sensor-frame", default="base_ft_sensor", help="URDF link of the sensor centre")
    p.add_argument("--offset", choices=("estimate", "none"), default="estimate",
                   help="estimate sensor offsets as extra parameters, or assume zeroed readings")
    p.add_argument("--solver", choices=("qr", "svd", "ridge"), default="qr",
                   help="least squares (error if rank deficient), truncated SVD or ridge regression")
    p.add_argument("--ridge", type=float, default=0.0, help="ridge parameter (with --solver ridge)")
    p.add_argument("--calibration", help="calibration YAML (basesense calibrate) applied to the readings")
    p.add_argument("--joint-states-topic", help="bag topic of sensor_msgs/JointState")
    p.add_argument("--wrench-topic", help="bag topic of geometry_msgs/WrenchStamped")


def add_parser(subparsers) -> None:
    parser = subparsers.add_parser(
        "identify", help="identify mass or inertial parameters from base-sensor data",
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="kind", metavar="<mass|inertial>")
    sub.required = True
    m = sub.add_parser("mass", help="mass parameters from static poses (thesis 4.2)",
                       description="Mass parameters from static poses (thesis 4.2, eqs 4.2-4.15).")
    _common(m)
    m.add_argument("--stop-tolerance", type=float, default=1e-3,
                   help="rad: samples within this of a stop's first sample belong to the stop")
    m.add_argument("--min-stop-samples", type=int, default=5, help="shorter groups are motion, dropped")
    m.add_argument("--settle", type=int, default=0, help="samples dropped at the start of each stop")
    m.add_argument("--fixed-tolerance", type=float, default=1e-3,
                   help="rad: joints whose stops span less are held (grouped accordingly)")
    m.add_argument("--axes", default="all",
                   help="equations used: all, moments (Mx, My as eq 4.12), or a list like mx,my,fz")
    m.set_defaults(func=run_mass)
    i = sub.add_parser("inertial", help="inertial parameters from motion (thesis 4.3)",
                       description="Inertial parameters from motion (thesis 4.3, eqs 4.10-4.34).")
    _common(i)
    i.add_argument("--static", help="static pass at the same positions (CSV/bag): removes gravity and offset (eq 4.30)")
    i.add_argument("--validate-static", help="static pass of the --validate data")
    i.add_argument("--l", type=float, default=1.0, help="first filter bandwidth l, rad/s (thesis: 1)")
    i.add_argument("--d", type=float, default=50.0, help="second filter bandwidth d, rad/s (thesis: 50)")
    i.add_argument("--sampling", choices=("zoh", "point", "sensor"),
                   help="how a wrench sample relates to the motion: zoh (default) the wrench over the period "
                        "it ends (digital control, ideal sensor); point: samples of a smooth wrench; sensor "
                        "(default with --sensor-bandwidth): the sensor's known first-order filter")
    i.add_argument("--sensor-bandwidth", type=float, default=0.0,
                   help="Hz: the sensor's (anti-aliasing) first-order filter, modelled exactly")
    i.add_argument("--wrench-delay", type=float, default=0.0,
                   help="s: latency of the wrench reading behind the sampled positions")
    i.add_argument("--velocity", choices=("positions", "columns"), default="positions",
                   help="joint velocities from central differences of positions, or the data's own")
    i.add_argument("--fixed-tolerance", type=float, default=1e-2,
                   help="rad: joints moving less are held (grouped accordingly)")
    i.add_argument("--no-progress", action="store_true", help="no progress line on stderr")
    i.set_defaults(func=run_inertial)


def _load_model(args):
    from arm_description import urdf_path
    from arm_description.model import ArmModel

    try:
        return ArmModel.from_urdf(urdf_path(args.urdf), sensor_frame=args.sensor_frame)
    except (FileNotFoundError, ValueError) as exc:
        raise CommandError(str(exc)) from None


def _errors(fn):
    def wrapped(args) -> int:
        from identification.calibration import CalibrationError
        from identification.data import DataError
        from identification.lsq import RankDeficientError
        from identification.pipeline import OptionError

        try:
            return fn(args)
        except (DataError, RankDeficientError, CalibrationError, OptionError) as exc:
            raise CommandError(str(exc)) from None
    return wrapped


def _outputs(args):
    from identification.pipeline import Outputs

    return Outputs(args.output, plot=args.plot, report=args.report)


def _inputs(args, **more):
    from identification.pipeline import Inputs

    return Inputs(args.input, validate=args.validate, calibration=args.calibration,
                  joint_states_topic=args.joint_states_topic, wrench_topic=args.wrench_topic,
                  say=lambda text: print(text, file=sys.stderr), **more)


def _report(result, args) -> int:
    from identification.pipeline import summary, validation_text

    print(summary(result))
    print(validation_text(result))
    print(f"wrote {args.output}", file=sys.stderr)
    return 0


@_errors
def run_mass(args) -> int:
    from identification.pipeline import MassOptions, StopGrouping, mass_from_files, parse_axes

    model = _load_model(args)
    options = MassOptions(offsets=args.offset == "estimate", axes=parse_axes(args.axes, "--axes"),
                          fixed_tolerance=args.fixed_tolerance, solver=args.solver, ridge=args.ridge)
    grouping = StopGrouping(args.stop_tolerance, args.min_stop_samples, args.settle)
    return _report(mass_from_files(model, _inputs(args), _outputs(args), options, grouping), args)


@_errors
def run_inertial(args) -> int:
    from identification.pipeline import InertialOptions, inertial_from_files

    model = _load_model(args)
    options = InertialOptions(offsets=args.offset == "estimate", l=args.l, d=args.d, velocity=args.velocity,
                              fixed_tolerance=args.fixed_tolerance, solver=args.solver, ridge=args.ridge,
                              sampling=args.sampling, sensor_bandwidth=args.sensor_bandwidth,
                              delay=args.wrench_delay, progress=not args.no_progress)
    inputs = _inputs(args, static=args.static, validate_static=args.validate_static)
    return _report(inertial_from_files(model, inputs, _outputs(args), options), args)


def main(argv: list[str] | None = None) -> int:
    """``python -m basesense.identify mass|inertial ...`` (same as ``basesense identify ...``)."""
    parser = argparse.ArgumentParser(prog="basesense")
    sub = parser.add_subparsers(dest="command")
    add_parser(sub)
    args = parser.parse_args(["identify"] + list(sys.argv[1:] if argv is None else argv))
    try:
        return int(args.func(args) or 0)
    except CommandError as exc:
        print(f"basesense identify: error: {exc}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
