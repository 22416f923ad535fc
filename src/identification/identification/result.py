"""The outcome of an identification and its YAML parameter file.

YAML layout (every number SI; ``sensor`` and ``links`` are what ``ft_estimator`` loads)::

    kind: mass | inertial
    robot: {name, urdf}
    data: {source, samples, stops, time_span, duration, moving_joints, fixed_joints, ...}
    method: {...}
    condition_number: cond(Y) of the base regressor as used (thesis eq 4.11)
    condition_number_scaled: the same with unit-norm columns
    residual_rms: {fx: .., ..., mz: ..}
    base_parameters:            # phi_b = K phi, identified
      - name: <leading standard parameter>
        expression: "<readable combination of standard parameter names>"
        coefficients: {<standard name>: coefficient, ...}   # full precision
        value: ..
        std: ..                 # from the residual covariance
    unidentifiable: [standard parameters without influence on the data]
    determined: {static_torque|torque: {joint: true/false}}
    validation: {...}
    sensor: {offset: [6], calibration_matrix: [36, row-major; wrench = C (reading - offset)]}
    links: {<urdf link>: {mass: kg, com: [m, link frame], inertia: [ixx, ixy, ixz, iyy, iyz, izz]
                           (kg m^2, about the COM, link axes)}}
    consistency: {<urdf link>: {mass_positive, inertia_positive_definite, triangle_inequalities}}
"""
from __future__ import annotations

import datetime as _dt
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import yaml

from identification.base_params import BaseParameters
from identification.lsq import LsqResult
from identification.parameters import AXES


def _clean(obj):
    """Plain Python types for YAML."""
    if isinstance(obj, dict):
        return {str(k): _clean(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_clean(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return [_clean(v) for v in obj.tolist()]
    if isinstance(obj, (np.floating,)):
        return float(obj)
    if isinstance(obj, (np.integer,)):
        return int(obj)
    if isinstance(obj, (np.bool_,)):
        return bool(obj)
    if isinstance(obj, float) and not np.isfinite(obj):
        return str(obj)
    return obj


@dataclass
class Identification:
    """One identification (thesis chapter 4): base parameters, their fit, data, method, validation, the written links and what makes them trustworthy or not."""
    kind: str
    model: object
    base: BaseParameters
    lsq: LsqResult
    data: dict
    method: dict
    residual_rms: dict
    realisation: dict | None = None
    determined: dict = field(default_factory=dict)
    validation: dict | None = None
    calibration: dict | None = None  # {offset, calibration_matrix} applied to the readings
    notes: list[str] = field(default_factory=list)
    estimate: np.ndarray | None = None  # base parameters of the written links (consistent fit), if not lsq.x
    fit: dict | None = None  # how the written values were fitted, their loss against the least squares
    round_trip: dict | None = None  # the written file reloaded (identification.roundtrip)
    warnings: list[str] = field(default_factory=list)  # what makes the result untrustworthy

    @property
    def values(self) -> np.ndarray:
        """The identified base parameters: those of the written links (the consistent fit's by default)."""
        return self.lsq.x if self.estimate is None else self.estimate

    @property
    def std(self) -> np.ndarray:
        """Standard deviations of the base parameters (from the noise, or from the residuals)."""
        return self.lsq.std

    @property
    def names(self) -> list[str]:
        """Leading standard parameter of each base parameter."""
        return self.base.names

    @property
    def expressions(self) -> list[str]:
        """Readable combination of standard parameters of each base parameter (eq 4.14)."""
        return self.base.expressions

    def truth(self, model=None, offset=None) -> np.ndarray:
        """The ground truth of a (simulated) model mapped through the same grouping."""
        model = self.model if model is None else model
        return self.base.map(self.base.space.true_vector(model, offset))

    def table(self, truth: np.ndarray | None = None) -> str:
        """The parameter table (value, std, optionally the truth and error/std, expression)."""
        lines = [f"{'#':>3} {'value':>12} {'std':>10} " + (f"{'true':>12} {'err/std':>8} " if truth is not None else "")
                 + "expression"]
        for i, (v, s, e) in enumerate(zip(self.values, self.std, self.expressions)):
            row = f"{i + 1:>3} {v:>12.6g} {s:>10.3g} "
            if truth is not None:
                z = (v - truth[i]) / s if s > 0 else float("nan")
                row += f"{truth[i]:>12.6g} {z:>8.2f} "
            lines.append(row + e)
        return "\n".join(lines)

    def to_dict(self) -> dict:
        """The parameter file's content (plain types), laid out as in the module docstring."""
        model = self.model
        out = {
            "kind": self.kind,
            "created": _dt.datetime.now().isoformat(timespec="seconds"),
            "robot": {"name": model.model.name, "urdf": str(model.source)},
            "data": self.data,
            "method": self.method,
            "condition_number": self.lsq.condition_number,
            "condition_number_scaled": self.lsq.condition_number_scaled,
            "residual_rms": self.residual_rms,
            "base_parameters": [
                {"name": n, "expression": e, "coefficients": self.base.coefficients(i),
                 "value": float(v), "std": float(s), "least_squares": float(x)}
                for i, (n, e, v, s, x) in enumerate(zip(self.names, self.expressions, self.values, self.std,
                                                        self.lsq.x))
            ],
            "unidentifiable": list(self.base.unidentifiable),
            "determined": self.determined,
        }
        if self.fit is not None:
            out["fit"] = self.fit
        if self.validation is not None:
            out["validation"] = {k: v for k, v in self.validation.items() if not k.startswith("_")}
        if self.realisation is not None:
            offset = self.realisation.get("offset")
            C = np.eye(6) if self.calibration is None else np.asarray(self.calibration["calibration_matrix"]).reshape(6, 6)
            raw_offset = np.zeros(6) if self.calibration is None else np.asarray(self.calibration["offset"], float)
            if offset is not None or self.calibration is not None:
                # identified offset is in wrench units after calibration: reading offset = o_raw + C^-1 o
                o = raw_offset + (np.linalg.solve(C, offset) if offset is not None else 0.0)
                out["sensor"] = {"offset": o, "calibration_matrix": C.ravel()}
            out["links"] = self.realisation["links"]
            out["realisation"] = {"method": self.realisation["method"],
                                  "max_base_parameter_mismatch": self.realisation["residual"]}
            out["consistency"] = self.realisation["consistency"]
        if self.round_trip is not None:
            out["round_trip"] = self.round_trip
        if self.warnings:
            out["warnings"] = self.warnings
        if self.notes:
            out["notes"] = self.notes
        return _clean(out)

    def save(self, path: str | Path, header: str = "") -> None:
        """Write the parameter YAML, ``header`` as a comment block on top."""
        text = yaml.safe_dump(self.to_dict(), sort_keys=False, width=140)
        comment = "".join(f"# {line}\n" if line else "#\n" for line in header.splitlines())
        from basesense_io.outputs import write_text

        write_text(path, comment + text)


def load(path: str | Path) -> dict:
    """A parameter file as a dict (with numpy arrays for the sensor block)."""
    with open(path) as f:
        doc = yaml.safe_load(f)
    if not isinstance(doc, dict) or "base_parameters" not in doc:
        raise ValueError(f"{path} is not a basesense identification file")
    return doc


def axis_dict(values) -> dict:
    """Six per-axis values as {fx: .., ..., mz: ..}."""
    return {a: float(v) for a, v in zip(AXES, values)}
