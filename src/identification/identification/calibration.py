"""F/T sensor calibration on site (thesis Appendix B, eqs B.1-B.10) and a simulated calibration rig.

The sensor reading v relates to the applied wrench f by f = C (v - o) (B.1 with an offset o: the
reading without calibration load, e.g. with the arm bolted on). C is found

- row by row (B.10, the proposed method): for axis i, loads known *along axis i only* (with
  unknown loads on the other axes, needed to make V_i well conditioned) give
  f_i = C_i (v - o) = C_i v + b_i, solved by least squares over the records of that axis; the
  offset follows from the intercepts, o = -C^-1 b;
- or by the standard method (B.4): loads assumed pure (or with their nominal cross components), all
  components known, C = F V^-1 (least squares over the records), o from zero-load records.

Load CSV columns (one row per record, a record being the average of many readings):

- ``axis``: ``fx fy fz mx my mz`` (the axis whose load is known) or ``none`` (no calibration load);
- ``load``: the known load along that axis, N or N·m, sensor frame (0 for ``none``);
- ``reading.fx`` ... ``reading.mz``: the sensor output (its nominal units);
- optional ``nominal.fx`` ... ``nominal.mz``: the full wrench as designed (the standard method uses
  them; without them it assumes pure loads along ``axis``);
- optional ``kind``: ``primary`` (only the known load), ``cross`` (plus an unknown load on another
  axis), ``zero``; other columns (e.g. ``true.*`` from a simulated rig) are ignored.
"""
from __future__ import annotations

import csv
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

AXES = ("fx", "fy", "fz", "mx", "my", "mz")
#: condition number (unit-norm columns) of V_i above which a row is refused: with the unknown loads
#: of B.3 step 3 it is 10-50; without them the readings span too few directions (thousands)
COND_LIMIT = 1000.0


class CalibrationError(ValueError):
    pass


@dataclass
class LoadRecord:
    axis: int  # 0..5, or -1 for no calibration load
    load: float
    reading: np.ndarray  # (6,)
    nominal: np.ndarray | None = None  # (6,) as designed
    kind: str = "primary"
    true: np.ndarray | None = None  # (6,) the wrench really applied (simulation only)


@dataclass
class Calibration:
    C: np.ndarray  # (6, 6): wrench = C (reading - offset)
    offset: np.ndarray  # (6,)
    method: str
    rows: dict = field(default_factory=dict)

    def apply(self, reading: np.ndarray) -> np.ndarray:
        return (np.asarray(reading, float) - self.offset) @ self.C.T

    def to_dict(self) -> dict:
        return {"sensor": {"offset": [float(x) for x in self.offset],
                           "calibration_matrix": [float(x) for x in self.C.ravel()]},
                "method": self.method, "rows": self.rows}


def calibrate_b10(records: list[LoadRecord], intercept: bool = True) -> Calibration:
    """Each row of C by least squares from loads known along that axis only (eq B.10)."""
    C = np.zeros((6, 6))
    b = np.zeros(6)
    rows = {}
    zero = [r for r in records if r.axis < 0]
    for i, name in enumerate(AXES):
        use = [r for r in records if r.axis == i] + zero
        known = [r for r in records if r.axis == i]
        need = 7 if intercept else 6
        if len(use) < need:
            raise CalibrationError(f"axis {name}: {len(use)} records, at least {need} needed "
                                   f"(known loads along {name}, with unknown loads on the other axes)")
        V = np.array([r.reading for r in use])
        F = np.array([r.load if r.axis == i else 0.0 for r in use])
        A = np.hstack([V, np.ones((len(use), 1))]) if intercept else V
        An = A / np.maximum(np.linalg.norm(A, axis=0), 1e-300)
        s = np.linalg.svd(An, compute_uv=False)
        cond = float(s[0] / s[-1]) if s[-1] > 0 else float("inf")
        if not np.isfinite(cond) or cond > COND_LIMIT:
            raise CalibrationError(f"axis {name}: V_i is ill-conditioned (condition number {cond:.3g} with "
                                   f"unit-norm columns, limit {COND_LIMIT:g}): apply unknown loads on every "
                                   "other axis too (Appendix B.3 step 3)")
        x, *_ = np.linalg.lstsq(A, F, rcond=None)
        C[i] = x[:6]
        b[i] = x[6] if intercept else 0.0
        res = F - A @ x
        rows[name] = {"records": len(use), "known_loads": len(known), "condition_number": cond,
                      "residual_rms": float(np.sqrt(np.mean(res**2)))}
    offset = -np.linalg.solve(C, b) if intercept else np.zeros(6)
    return Calibration(C, offset, "B.10: row-wise least squares, loads known along one axis at a time", rows)


def calibrate_standard(records: list[LoadRecord], use_nominal: bool = True) -> Calibration:
    """The standard method (B.4), least squares over the records without deliberate cross loads.

    ``use_nominal``: every load taken as its nominal (designed) wrench, e.g. a hanging weight's own
    Fz and a cable's moment about the sensor centre, when the records have them; otherwise (or
    with ``use_nominal`` False) as a pure load along its axis, the assumption of B.4."""
    zero = [r for r in records if r.axis < 0]
    prim = [r for r in records if r.axis >= 0 and r.kind != "cross"]
    if len(prim) < 6:
        raise CalibrationError(f"standard method: {len(prim)} records without cross loads, 6 needed")
    offset = np.mean([r.reading for r in zero], axis=0) if zero else np.zeros(6)
    V = np.array([r.reading for r in prim]) - offset
    F = []
    for r in prim:
        if use_nominal and r.nominal is not None:
            F.append(r.nominal)
        else:
            f = np.zeros(6)
            f[r.axis] = r.load
            F.append(f)
    F = np.array(F)
    Ct, *_ = np.linalg.lstsq(V, F, rcond=None)
    how = "nominal components" if use_nominal and all(r.nominal is not None for r in prim) else "pure loads"
    return Calibration(Ct.T, offset, f"B.4: C = F V^-1 (least squares), every load taken as known ({how})")


def frobenius_error(C_est: np.ndarray, C_true: np.ndarray) -> float:
    return float(np.linalg.norm(C_est - C_true) / np.linalg.norm(C_true))


# -------------------------------------------------------------------------------- CSV
def read_loads_csv(path: str | Path) -> list[LoadRecord]:
    """The load CSV ``path`` (read by :func:`basesense_io.table.read_table`: text, header, duplicate
    columns and numbers checked with line and column); CalibrationError for a bad axis."""
    from basesense_io.table import read_table

    table = read_table(path, "load CSV")
    path = table.path
    table.require(["axis", "load"] + [f"reading.{a}" for a in AXES])
    has_nom = all(table.has(f"nominal.{a}") for a in AXES)
    has_true = all(table.has(f"true.{a}") for a in AXES)
    axes, kinds = table.text("axis"), table.text("kind") if table.has("kind") else [""] * len(table.rows)
    loads = [c if c else "0" for c in table.text("load")]
    readings = table.numbers([f"reading.{a}" for a in AXES])
    nominal = table.numbers([f"nominal.{a}" for a in AXES]) if has_nom else None
    true = table.numbers([f"true.{a}" for a in AXES]) if has_true else None
    out = []
    for k, (line, _) in enumerate(table.rows):
        ax = axes[k].lower()
        if ax not in AXES and ax not in ("none", "", "zero"):
            raise CalibrationError(f"{path} line {line}: axis {axes[k]!r} is not one of {AXES} or none")
        try:
            load = float(loads[k])
        except ValueError:
            raise CalibrationError(f"{path} line {line}, column 'load': {loads[k]!r} is not a number") from None
        if not np.isfinite(load):
            raise CalibrationError(f"{path} line {line}, column 'load': {loads[k]!r} is not a finite number")
        out.append(LoadRecord(AXES.index(ax) if ax in AXES else -1, load, readings[k],
                              nominal[k] if has_nom else None,
                              kinds[k] or ("zero" if ax not in AXES else "primary"),
                              true[k] if has_true else None))
    if not out:
        raise CalibrationError(f"{path} has no records")
    return out


def write_loads_csv(path: str | Path, records: list[LoadRecord]) -> None:
    cols = ["axis", "load", "kind"] + [f"reading.{a}" for a in AXES]
    nominal = all(r.nominal is not None for r in records)
    true = all(r.true is not None for r in records)
    cols += [f"nominal.{a}" for a in AXES] if nominal else []
    cols += [f"true.{a}" for a in AXES] if true else []
    from basesense_io.outputs import atomic_output

    with atomic_output(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(cols)
        for r in records:
            row = [AXES[r.axis] if r.axis >= 0 else "none", repr(float(r.load)), r.kind]
            row += [repr(float(x)) for x in r.reading]
            row += [repr(float(x)) for x in r.nominal] if nominal else []
            row += [repr(float(x)) for x in r.true] if true else []
            w.writerow(row)
