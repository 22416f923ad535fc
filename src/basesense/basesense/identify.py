"""``basesense identify mass|inertial``: mass and inertial parameters of an arm from its base sensor.

    basesense identify mass     --urdf <robot or file> --input <csv or bag dir> --output <params.yaml> [--plot file.png]
    basesense identify inertial --urdf <robot or file> --input <csv or bag dir> --output <params.yaml> [--plot file.png]
                                [--static <csv or bag>]

Input CSV: a ``time`` column (s); per joint ``<joint>.position`` (rad), optionally
``<joint>.velocity`` (rad/s); the wrench the arm exerts on the sensor in the sensor frame as
``force.x force.y force.z`` (N) ``torque.x torque.y torque.z`` (N·m); other columns are ignored.
A bag directory gives ``joint_states`` (sensor_msgs/JointState) and ``base_wrench``
(geometry_msgs/WrenchStamped), matched by stamp.

``mass``: stops are found where the arm is at rest (``--stop-detection rest``; or ``tolerance``:
positions within ``--stop-tolerance`` of the stop's first sample) and averaged (thesis 4.2).
``inertial``: a time series at a constant period; with ``--static`` (the same positions at rest)
gravity and offset are subtracted (eq 4.30), otherwise they are identified with the rest.

The fit is weighted by each axis' noise (``--noise``: measured at rest, or given) and, by default,
constrained to physically consistent links (``--fit consistent``: a semidefinite program on every
link's pseudo-inertia; its loss against the unconstrained least squares is reported). The output
YAML holds the base parameters (names, expressions, values of the written links, the unconstrained
least-squares values, standard deviations), the condition number, the data used, for ft_estimator
``sensor`` (offset, calibration matrix) and ``links``, and ``round_trip``: the file read back (its
links' base parameters and the validation from them). Warnings (a parameter's std above its value,
a poor condition number, a validation error far above the noise, links that are not physical) are
printed and kept in the file; ``--strict`` makes them an error (exit 1, the file still written).
"""
from __future__ import annotations

import argparse
import sys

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
    p.add_argument("--fit", choices=("consistent", "lsq"), default="consistent",
                   help="consistent (default): least squares constrained to physical links (every link's "
                        "pseudo-inertia positive definite, a semidefinite program; mass: every mass positive), "
                        "its loss against the unconstrained fit reported; lsq: the unconstrained least squares")
    p.add_argument("--prior-weight", type=float, default=0.0,
                   help="weight of the URDF's nominal values as a prior in the fit (1: the prior's "
                        "uncertainty scales as standard deviations; 0: no prior)")
    p.add_argument("--robust", choices=("none", "huber"), default="none",
                   help="huber: samples (stops) far off the fit are downweighted (outliers)")
    p.add_argument("--strict", action="store_true",
                   help="exit non-zero when a warning is raised (a parameter's std above its value, a poor "
                        "condition number, a validation error far above the noise, links that are not physical)")


def add_parser(subparsers) -> None:
    """The ``identify`` command (mass, inertial) on ``subparsers``."""
    parser = subparsers.add_parser(
        "identify", help="identify mass or inertial parameters from base-sensor data",
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="kind", metavar="<mass|inertial>")
    sub.required = True
    m = sub.add_parser("mass", help="mass parameters from static poses (thesis 4.2)",
                       description="Mass parameters from static poses (thesis 4.2, eqs 4.2-4.15).")
    _common(m)
    m.add_argument("--stop-detection", choices=("auto", "column", "rest", "tolerance"), default="auto",
                   help="auto (default): the CSV's 'stop' column if it has one (the identification node writes "
                        "it: the stop each sample was averaged in), else rest; column: that column; rest: a stop "
                        "is where every joint is slower than --rest-speed for --min-stop-time (moves are left out "
                        "however slowly they end; rests at one pose cut by a slip are one stop); tolerance: "
                        "consecutive samples within --stop-tolerance of the stop's first sample")
    m.add_argument("--rest-speed", type=float, default=2e-3, help="rad/s (rest): the arm is at rest below this")
    m.add_argument("--min-stop-time", type=float, default=0.0, help="s (rest): shorter rests are not stops")
    m.add_argument("--settle-time", type=float, default=0.0, help="s (rest): dropped at the start of each stop")
    m.add_argument("--stop-tolerance", type=float, default=1e-3,
                   help="rad (tolerance): samples within this of a stop's first sample belong to the stop")
    m.add_argument("--min-stop-samples", type=int, default=5, help="stops with fewer samples are dropped")
    m.add_argument("--settle", type=int, default=0, help="(tolerance) samples dropped at the start of each stop")
    m.add_argument("--noise", default="rest",
                   help="rest (default): each axis weighted by its noise measured within the stops, standard "
                        "deviations from that noise; residual: by the fit's residual variance; or six values "
                        "fx,fy,fz,mx,my,mz (N, N·m, one sample)")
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
                   help="how a wrench sample relates to the motion: point (default): the wrench at the sample "
                        "instants (ROS drivers, the simulator); zoh: the wrench averaged over the period it "
                        "ends (digital control with a sensor that integrates over the period); sensor "
                        "(default with --sensor-bandwidth): the sensor's known first-order filter")
    i.add_argument("--noise", default="auto",
                   help="auto (default): the noise measured where the data hold the arm at rest, else the "
                        "residuals; rest: measured at rest (an error without a rest); residual; or six values "
                        "fx,fy,fz,mx,my,mz (N, N·m, one sample). With a noise the standard deviations are those "
                        "of that noise through the filters")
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
        from basesense_io import InputError
        from basesense_io.outputs import check_outputs
        from identification.calibration import CalibrationError
        from identification.data import DataError
        from identification.lsq import RankDeficientError
        from identification.pipeline import OptionError, StrictError, summary

        try:
            inputs = [args.input, args.validate, args.calibration, args.urdf if args.urdf.endswith(".urdf") else None,
                      getattr(args, "static", None),
                      getattr(args, "validate_static", None)]
            check_outputs({"--output": args.output, "--plot": args.plot, "--report": args.report}, inputs)
            return fn(args)
        except StrictError as exc:
            print(summary(exc.result))
            raise CommandError(str(exc)) from None
        except (InputError, DataError, RankDeficientError, CalibrationError, OptionError) as exc:
            raise CommandError(str(exc)) from None
    return wrapped


def _noise(text: str):
    """--noise: a keyword or six comma-separated values."""
    from identification.pipeline import OptionError

    if "," not in text:
        return text.strip().lower()
    try:
        values = [float(x) for x in text.split(",")]
    except ValueError:
        values = []
    if len(values) != 6:
        raise OptionError(f"--noise {text!r}: a keyword or six values fx,fy,fz,mx,my,mz")
    return values


def _fit_options(args) -> dict:
    return {"fit": args.fit, "prior_weight": args.prior_weight, "noise": _noise(args.noise),
            "robust": None if args.robust == "none" else args.robust, "strict": args.strict}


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
    for warning in result.warnings:
        print(f"basesense identify: warning: {warning}", file=sys.stderr)
    print(f"wrote {args.output}", file=sys.stderr)
    return 0


@_errors
def run_mass(args) -> int:
    """Mass parameter identification from static stops (thesis 4.2) on the data of ``args``; the exit status."""
    from identification.pipeline import MassOptions, StopGrouping, mass_from_files, parse_axes

    model = _load_model(args)
    options = MassOptions(offsets=args.offset == "estimate", axes=parse_axes(args.axes, "--axes"),
                          fixed_tolerance=args.fixed_tolerance, solver=args.solver, ridge=args.ridge,
                          **_fit_options(args))
    grouping = StopGrouping(args.stop_detection, args.rest_speed, args.min_stop_time, args.settle_time,
                            args.stop_tolerance, args.min_stop_samples, args.settle)
    return _report(mass_from_files(model, _inputs(args), _outputs(args), options, grouping), args)


@_errors
def run_inertial(args) -> int:
    """Inertial parameter identification from an excitation trajectory (thesis 4.3) on the data of ``args``;
    the exit status."""
    from identification.pipeline import InertialOptions, inertial_from_files

    model = _load_model(args)
    options = InertialOptions(offsets=args.offset == "estimate", l=args.l, d=args.d, velocity=args.velocity,
                              fixed_tolerance=args.fixed_tolerance, solver=args.solver, ridge=args.ridge,
                              sampling=args.sampling, sensor_bandwidth=args.sensor_bandwidth,
                              delay=args.wrench_delay, progress=not args.no_progress, **_fit_options(args))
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
