"""``basesense calibrate``: the base F/T sensor's calibration matrix from known loads (thesis App. B).

    basesense calibrate --input <loads.csv> --output <calibration.yaml> [--standard]

Each row of C comes from loads known along that axis only, with unknown loads on the other axes
(eq B.10); the offset from the intercepts. ``--standard`` also computes the standard method (B.4)
from the records without cross loads and prints the two side by side.

Load CSV, one row per record (the average of many readings under one load):

  axis                      fx fy fz mx my mz: the axis whose load is known; none: no load
  load                      the known load along that axis (N or N·m, sensor frame)
  reading.fx .. reading.mz  the sensor output
  nominal.fx .. nominal.mz  optional: the full nominal wrench (for --standard)
  kind                      optional: primary | cross | zero
  (other columns, e.g. true.* from a simulated rig, are ignored)

Output YAML: ``sensor: {offset: [6], calibration_matrix: [36, row-major]}`` with
wrench = C (reading - offset), as ``basesense identify --calibration`` and ft_estimator load it.
"""
from __future__ import annotations

import argparse
import sys

try:
    from .ros_env import CommandError
except ImportError:  # pragma: no cover
    class CommandError(Exception):
        pass


def add_parser(subparsers) -> None:
    """The ``calibrate`` command on ``subparsers``."""
    p = subparsers.add_parser("calibrate", help="F/T sensor calibration matrix from known loads (App. B)",
                              description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--input", required=True, help="load CSV (see above)")
    p.add_argument("--output", required=True, help="calibration YAML to write")
    p.add_argument("--no-intercept", action="store_true",
                   help="readings are already offset-free (no intercept in eq B.10)")
    p.add_argument("--standard", action="store_true", help="also compute the standard method (B.4)")
    p.add_argument("--true-matrix", help="YAML/CSV with the true C (36 numbers), to report errors (simulation)")
    p.set_defaults(func=run)


def _format(C) -> str:
    return "\n".join("  " + " ".join(f"{x:10.5f}" for x in row) for row in C)


def read_true_matrix(path) -> list[float]:
    """--true-matrix: 36 numbers (C row-major) as YAML (``calibration_matrix:`` at the top or under
    ``sensor:``, as ``basesense calibrate`` writes it, or a list, flat or 6x6) or as plain numbers
    separated by commas or blanks; InputError naming the key and what was expected otherwise."""
    from basesense_io import InputError
    from basesense_io.text import read_text
    from basesense_io.yamldoc import key, numbers, parse_yaml

    text = read_text(path, "true matrix file")
    try:
        doc = parse_yaml(text, path)
    except InputError:
        doc = text  # not YAML: plain numbers
    if isinstance(doc, str):
        try:
            return numbers([float(x) for x in doc.replace(",", " ").split()], path, "(numbers)", 36)
        except ValueError:
            raise InputError(path, "", "expected 36 numbers (C row-major), as YAML or separated by commas or "
                                       "blanks") from None
    if isinstance(doc, dict):
        where = "sensor.calibration_matrix" if "sensor" in doc else "calibration_matrix"
        doc = key(doc, where, path, "36 numbers (C row-major)")
    else:
        where = "(top level)"
    if isinstance(doc, list) and all(isinstance(row, list) for row in doc):
        doc = [x for row in doc for x in row]
    return numbers(doc, path, where, 36)


def run(args) -> int:
    """Fit the F/T sensor calibration matrix (thesis Appendix B) from the load CSV of ``args`` and write its
    YAML; the exit status."""
    import numpy as np
    import yaml

    from basesense_io.outputs import check_outputs, write_text
    from identification.calibration import (AXES, CalibrationError, calibrate_b10, calibrate_standard,
                                            frobenius_error, read_loads_csv)

    check_outputs({"--output": args.output}, [args.input, args.true_matrix])
    true = np.asarray(read_true_matrix(args.true_matrix)).reshape(6, 6) if args.true_matrix else None
    try:
        records = read_loads_csv(args.input)
        cal = calibrate_b10(records, intercept=not args.no_intercept)
        std = calibrate_standard(records) if args.standard else None
        std_pure = calibrate_standard(records, use_nominal=False) if args.standard else None
    except CalibrationError as exc:
        raise CommandError(str(exc)) from None
    doc = cal.to_dict()
    doc["data"] = {"source": str(args.input), "records": len(records),
                   "zero_load_records": sum(r.axis < 0 for r in records)}
    print(f"calibrate: {len(records)} records; eq B.10, row by row:")
    for name in AXES:
        r = cal.rows[name]
        print(f"  {name}: {r['records']} records, cond(V_i) {r['condition_number']:.3g}, "
              f"residual RMS {r['residual_rms']:.4g}")
    print("C (B.10):")
    print(_format(cal.C))
    print("offset:", " ".join(f"{x:.5g}" for x in cal.offset))
    if std is not None:
        doc["standard_method"] = {"nominal_components": {"calibration_matrix": std.C.ravel().tolist(),
                                                         "offset": std.offset.tolist()},
                                  "pure_loads": {"calibration_matrix": std_pure.C.ravel().tolist()}}
        print("C (B.4, nominal load components):")
        print(_format(std.C))
        diff = frobenius_error(std.C, cal.C)
        print(f"B.4 vs B.10: relative Frobenius difference {diff:.4g}")
    if true is not None:
        errs = {"B.10": frobenius_error(cal.C, true)}
        if std is not None:
            errs["B.4 nominal components"] = frobenius_error(std.C, true)
            errs["B.4 pure loads"] = frobenius_error(std_pure.C, true)
        doc["error_against_true"] = errs
        print("relative Frobenius error against the true C: " + ", ".join(f"{k} {v:.4g}" for k, v in errs.items()))
    header = ("# basesense calibration (thesis Appendix B, eq B.10): wrench = C (reading - offset)\n"
              "# sensor.calibration_matrix is C row-major (6x6), sensor.offset the reading at zero load.\n")
    write_text(args.output, header + yaml.safe_dump(doc, sort_keys=False, width=140))
    print(f"wrote {args.output}", file=sys.stderr)
    return 0


def main(argv: list[str] | None = None) -> int:
    """``basesense calibrate`` as a program of its own (``argv`` without the command word); the exit status."""
    parser = argparse.ArgumentParser(prog="basesense")
    sub = parser.add_subparsers(dest="command")
    add_parser(sub)
    args = parser.parse_args(["calibrate"] + list(sys.argv[1:] if argv is None else argv))
    from basesense_io import InputError

    try:
        return int(args.func(args) or 0)
    except (CommandError, InputError) as exc:
        print(f"basesense calibrate: error: {exc}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
