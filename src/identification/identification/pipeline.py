"""The one identification pipeline: identify -> validate -> write the parameter YAML -> plot -> report.

Shared by ``basesense identify mass|inertial`` (which only parses its arguments) and the live
identification node (which only collects the samples): both give the same file for the same samples.

- mass (thesis 4.2): averaged stops -> :func:`identification.mass.identify_mass` (eq 4.15) ->
  :func:`identification.mass.validate_mass` (Table 4.2) on validation stops or the same stops;
- inertial (thesis 4.3): a motion dataset, optionally its static pass (eq 4.30) ->
  :func:`identification.inertial.identify_inertial` (eqs 4.19-4.34) ->
  :func:`identification.inertial.validate_inertial` (Fig 4.9) on validation data or the same data.

Then the YAML (:meth:`identification.result.Identification.save`, with a header saying what the
grouped parameters are good for), read back at once (:mod:`identification.roundtrip`: the base
parameters and the validation recomputed from the written links, kept in the file), the warnings
that make it untrustworthy (in the file, and an error with ``strict``), optionally the samples used
(CSV), a validation PNG and a markdown report. File-level entry points (:func:`mass_from_files`,
:func:`inertial_from_files`) read the inputs (CSV or bag), apply a sensor calibration and find the
stops first.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

import numpy as np

from identification.data import DataError, Dataset, read_csv, read_input, write_csv
from identification.parameters import AXES

HEADER = """basesense identification ({kind} parameters), thesis chapter {chapter}.
robot: {urdf}
data: {source}
Base parameters: phi_b = K phi, each a combination of standard parameters (per link: m, m*c (link
frame), inertia about the link origin) that the data determine; 'expression' is the readable form,
'coefficients' the exact one. They are valid for motions of the moving joints with the fixed joints
at the angles listed under data.fixed_joints.
Grouped parameters suffice for: the base wrench, and the {torques} of the joints marked true under
'determined' (their proximal chain is covered by the experiment), for such motions.
They do not suffice for: the joints marked false (e.g. a wrist held during the experiment), poses
with a fixed joint at another angle, or anything needing the individual link values.
'links' is one physically plausible standard realisation (the URDF prior moved the least onto the
identified base parameters): exact where the grouped parameters suffice, the prior elsewhere.
'sensor.offset' is the identified sensor offset where it is separable (Fx, Fy, Mz); on Fz, Mx, My
it is grouped with the total mass and the pedestal's first moments and only the group is known."""


class OptionError(ValueError):
    """An identification option that cannot be used, with the reason."""


class StrictError(RuntimeError):
    """``strict``: the result was written, but it has warnings (listed in the message)."""

    def __init__(self, message: str, result=None):
        super().__init__(message)
        self.result = result


@dataclass
class MassOptions:
    """How :func:`identification.mass.identify_mass` fits the stops (thesis eq 4.15)."""

    offsets: bool = True  # sensor offsets as parameters (else the readings are taken as zeroed)
    axes: tuple[str, ...] | None = None  # equations used; None = all six
    fixed_tolerance: float = 1e-3  # rad: joints whose stops span less are held
    solver: str = "qr"  # qr | svd | ridge
    ridge: float = 0.0
    fit: str = "consistent"  # consistent (every link's mass > 0) | lsq (unconstrained)
    prior_weight: float = 0.0  # the URDF as a weighted prior in the fit (0: none)
    noise: object = "rest"  # rest (within-stop scatter) | residual | six values
    robust: str | None = None  # huber: outlying stops downweighted
    strict: bool = False  # warnings are an error (after writing)


@dataclass
class InertialOptions:
    """How :func:`identification.inertial.identify_inertial` fits the motion (eqs 4.19-4.34).

    ``sampling`` None: 'sensor' when a ``sensor_bandwidth`` is given, else 'zoh'."""

    offsets: bool = True
    l: float = 1.0  # rad/s, first filter (thesis: 1)
    d: float = 50.0  # rad/s, second filter (thesis: 50)
    velocity: str = "positions"  # positions (central differences) | columns
    fixed_tolerance: float = 1e-2  # rad
    solver: str = "qr"
    ridge: float = 0.0
    sampling: str | None = None
    sensor_bandwidth: float = 0.0  # Hz
    delay: float = 0.0  # s, wrench reading behind the positions
    progress: object = None  # True: a progress line on stderr; or progress(done, total)
    fit: str = "consistent"  # consistent (every link's pseudo-inertia positive definite) | lsq
    prior_weight: float = 0.0
    noise: object = "auto"  # auto (rest if the data hold some, else residual) | rest | residual | six values
    robust: str | None = None
    strict: bool = False

    def resolved_sampling(self) -> str:
        """The sampling model used, checked against the sensor bandwidth: 'sensor' with a bandwidth,
        else 'point' (right for streams that sample the wrench at instants, as ROS drivers do)."""
        sampling = self.sampling or ("sensor" if self.sensor_bandwidth > 0 else "point")
        if sampling == "sensor" and self.sensor_bandwidth <= 0:
            raise OptionError("sampling 'sensor' needs the sensor's bandwidth (Hz, --sensor-bandwidth)")
        return sampling


@dataclass
class Outputs:
    """What the pipeline writes: the parameter YAML, and optionally the samples used (CSV), the
    validation plot and a markdown report. ``source`` is the header's data line (default: the data's
    own source)."""

    parameters: Path
    plot: Path | None = None
    plot_title: str = ""
    report: Path | None = None
    samples: Path | None = None
    source: str | None = None

    def __post_init__(self):
        self.parameters = Path(self.parameters)
        for name in ("plot", "report", "samples"):
            value = getattr(self, name)
            if value is not None:
                setattr(self, name, Path(value))


#: the CSV column in which the identification node marks the stop of each sample (-1: none)
STOP_COLUMN = "stop"


@dataclass
class StopGrouping:
    """How a sample stream is cut into stops: ``detection`` 'auto' (default: the data's ``stop``
    column when they have one, as the identification node writes, else 'rest'), 'column', 'rest'
    (where the arm is at rest, :func:`identification.mass.find_stops`) or 'tolerance' (consecutive
    samples within ``tolerance`` of a stop's first one, :func:`identification.mass.group_stops`)."""

    detection: str = "auto"
    rest_speed: float = 2e-3  # rad/s (rest): every joint slower than this
    min_time: float = 0.0  # s (rest): shorter rests are not stops
    settle_time: float = 0.0  # s (rest): dropped at the start of each stop
    tolerance: float = 1e-3  # rad (tolerance): samples within this of a stop's first sample belong to it
    min_samples: int = 5  # shorter groups (rests) are not stops
    settle: int = 0  # (tolerance) samples dropped at the start of each stop

    def stops(self, ds):
        """The stops of ``ds``."""
        from identification.mass import find_stops, group_stops, labelled_stops

        detection = self.resolved(ds)
        if detection == "tolerance":
            return group_stops(ds, self.tolerance, self.min_samples, self.settle)
        if detection == "column":
            if STOP_COLUMN not in ds.extra:
                raise DataError(f"{ds.source} has no {STOP_COLUMN!r} column (stop detection 'column')")
            return labelled_stops(ds, STOP_COLUMN)
        return find_stops(ds, self.rest_speed, self.min_time, self.settle_time, min_samples=self.min_samples)

    def resolved(self, ds) -> str:
        """The detection used for ``ds`` ('auto' resolved)."""
        if self.detection not in ("auto", "column", "rest", "tolerance"):
            raise OptionError(f"stop detection must be auto, column, rest or tolerance, got {self.detection!r}")
        if self.detection == "auto":
            return "column" if STOP_COLUMN in ds.extra else "rest"
        return self.detection


def parse_axes(text: str, option: str = "axes") -> tuple[str, ...] | None:
    """'all' (None), 'moments' (Mx, My as eq 4.12) or a list like 'mx,my,fz'; OptionError naming
    ``option`` otherwise."""
    text = text.strip().lower()
    if text == "all":
        return None
    if text == "moments":
        return ("mx", "my")
    axes = tuple(a.strip() for a in text.split(",") if a.strip())
    bad = [a for a in axes if a not in AXES]
    if bad or not axes:
        raise OptionError(f"{option} = {text!r}: unknown axes {bad}; use all, moments or a list of {list(AXES)}")
    return axes


def header(result, source: str) -> str:
    """The comment block of a parameter file: what the grouped parameters are and what they suffice for."""
    if result.kind == "mass":
        chapter, torques = "4.2", "static torques"
    else:
        chapter = "4.3"
        torques = "motion-induced torques" if result.base.structure == "dynamic" else "torques"
    return HEADER.format(kind=result.kind, chapter=chapter, urdf=result.model.source, source=source, torques=torques)


def summary(result) -> str:
    """Base parameter count, condition numbers (eq 4.11), the fit's loss, the parameter table, the
    round trip of the written file and the warnings."""
    lines = [f"{len(result.values)} base parameters, condition number {result.lsq.condition_number:.4g} "
             f"(unit-norm columns {result.lsq.condition_number_scaled:.4g})"]
    fit = result.fit or {}
    if "delta_chi2" in fit:
        lines.append(f"physically consistent fit: delta chi-square {fit['delta_chi2']:.4g} against the unconstrained "
                     f"least squares" + (f", weighted loss {100 * fit['loss_increase']:+.3g} %" if "loss_increase" in fit
                                          else ""))
    lines.append(result.table())
    rt = result.round_trip
    if rt is not None:
        text = (f"written file read back: its links give the reported base parameters within "
                f"{rt['max_relative_mismatch']:.2g} of the largest")
        if "validation" in rt:
            key = "relative_rms_error" if "relative_rms_error" in rt["validation"] else "rms_error"
            text += "; validation from the file: " + ", ".join(
                f"{a} {x:.4g}" for a, x in rt["validation"][key].items())
        lines.append(text)
    lines += [f"WARNING: {w}" for w in result.warnings]
    return "\n".join(lines)


def validation_text(result) -> str:
    """One line: the validation errors (Table 4.2 for mass, Fig 4.9's relative RMS for inertial)."""
    v = result.validation
    if result.kind == "mass":
        return (f"validation ({v['on']}): RMS error Mx {v['rms_error']['mx']:.4g} My {v['rms_error']['my']:.4g} "
                f"N·m, max Mx {v['max_error']['mx']:.4g} My {v['max_error']['my']:.4g} N·m")
    return (f"validation ({v['on']}): RMS error relative to the measured filtered wrench: "
            + ", ".join(f"{a} {100 * x:.2f} %" for a, x in v["relative_rms_error"].items()))


def write_report(path, result, title: str) -> None:
    """A markdown report: parameters with their std, validation, determined torques, consistency."""
    lines = [f"# {title}", "", f"- robot: `{result.model.source}`", f"- data: `{result.data.get('source')}`",
             f"- condition number: {result.lsq.condition_number:.4g} (unit-norm columns "
             f"{result.lsq.condition_number_scaled:.4g})", "", "## Base parameters", "",
             "| # | value | std | expression |", "|---|---|---|---|"]
    for i, (v, s, e) in enumerate(zip(result.values, result.std, result.expressions)):
        lines.append(f"| {i + 1} | {v:.6g} | {s:.3g} | `{e}` |")
    if result.validation:
        lines += ["", "## Validation", ""]
        for key in ("rms_error", "max_error", "relative_rms_error"):
            if key in result.validation:
                lines.append(f"- {key}: " + ", ".join(f"{a} {v:.4g}" for a, v in result.validation[key].items()))
    for key, det in result.determined.items():
        lines += ["", f"## Determined by the base parameters ({key})", ""]
        lines += [f"- {j}: {'yes' if ok else 'no (prior values)'}" for j, ok in det.items()]
    if result.realisation:
        lines += ["", "## Physical consistency of the realised links", "",
                  "| link | mass [kg] | mass > 0 | inertia PD | triangle ineq. |", "|---|---|---|---|---|"]
        yn = lambda b: "yes" if b else "**no**"
        for link, c in result.realisation["consistency"].items():
            m = result.realisation["links"][link]["mass"]
            lines.append(f"| {link} | {m:.4g} | {yn(c['mass_positive'])} | {yn(c['inertia_positive_definite'])} "
                         f"| {yn(c['triangle_inequalities'])} |")
        lines += ["", f"Realisation: {result.realisation['method']}."]
    from basesense_io.outputs import write_text

    write_text(path, "\n".join(lines) + "\n")


def _write(result, outputs: Outputs, samples: Dataset | None, title: str, validate=None, strict=False) -> None:
    """The files of one result, in order: samples, parameters (read back, then rewritten with the
    round trip and the warnings), plot, report; StrictError afterwards with ``strict`` and warnings."""
    from identification.roundtrip import round_trip, trust_warnings

    outputs.parameters.parent.mkdir(parents=True, exist_ok=True)
    if outputs.samples is not None and samples is not None:
        outputs.samples.parent.mkdir(parents=True, exist_ok=True)
        write_csv(outputs.samples, samples, extra=samples.extra or None)
    source = outputs.source if outputs.source is not None else str(result.data.get("source"))
    result.save(outputs.parameters, header(result, source))
    if result.realisation is not None:
        result.round_trip = round_trip(result, outputs.parameters, validate)
    result.warnings = list(dict.fromkeys(result.warnings + trust_warnings(result)))
    result.save(outputs.parameters, header(result, source))
    if outputs.plot is not None:
        from identification import plots

        plot = plots.plot_mass_validation if result.kind == "mass" else plots.plot_inertial_validation
        plot(result.validation, outputs.plot, title=outputs.plot_title)
    if outputs.report is not None:
        write_report(outputs.report, result, title)
    if strict and result.warnings:
        raise StrictError(f"{len(result.warnings)} warning(s) (strict; {outputs.parameters} written): "
                          + "; ".join(result.warnings), result)


def _with_values(result, values):
    """The result as if its values were ``values`` (for validating what a file holds)."""
    import dataclasses

    return dataclasses.replace(result, estimate=np.asarray(values, float))


def identify_mass_stops(model, stops, outputs: Outputs, options: MassOptions | None = None, validation=None,
                        validation_on: str | None = None, calibration: dict | None = None,
                        data_extra: dict | None = None, samples: Dataset | None = None):
    """Mass parameters from averaged stops (eq 4.15), validated on ``validation`` stops (or the same
    ones), written to ``outputs``. ``samples``: the raw samples, kept as CSV when ``outputs.samples``."""
    from identification.mass import identify_mass, validate_mass

    o = options or MassOptions()
    result = identify_mass(model, stops, offsets=o.offsets, axes=o.axes, fixed_tolerance=o.fixed_tolerance,
                           solver=o.solver, ridge=o.ridge, calibration=calibration, fit=o.fit,
                           prior_weight=o.prior_weight, noise=o.noise, robust=o.robust)
    on = validation if validation is not None else stops
    result.validation = validate_mass(result, on)
    result.validation["on"] = validation_on or ("validation data" if validation is not None else "identification data")
    if data_extra:
        result.data.update(data_extra)
    _write(result, outputs, samples, "Mass parameter identification",
           lambda values: validate_mass(_with_values(result, values), on), o.strict)
    return result


def identify_inertial_data(model, ds: Dataset, outputs: Outputs, options: InertialOptions | None = None,
                           static=None, validation: Dataset | None = None, validation_static=None,
                           validation_on: str | None = None, calibration: dict | None = None,
                           data_extra: dict | None = None, method_extra: dict | None = None,
                           keep_samples: bool = True):
    """Inertial parameters from one motion dataset (eqs 4.19-4.34; with ``static``, the static pass
    of eq 4.30, as a Dataset or an (N, 6) wrench per sample), validated on ``validation`` (with its
    own static pass) or the same data, written to ``outputs`` (the samples too when
    ``outputs.samples`` and ``keep_samples``)."""
    from identification.inertial import identify_inertial, validate_inertial

    o = options or InertialOptions()
    if validation is not None and static is not None and validation_static is None:
        raise OptionError("validation data for parameters identified with a static pass need their own static "
                          "pass (--validate-static)")
    sampling = o.resolved_sampling()
    result = identify_inertial(model, ds, static, offsets=o.offsets, l=o.l, d=o.d, velocity=o.velocity,
                               fixed_tolerance=o.fixed_tolerance, solver=o.solver, ridge=o.ridge,
                               calibration=calibration, progress=o.progress, sampling=sampling,
                               sensor_bandwidth=o.sensor_bandwidth, delay=o.delay, fit=o.fit,
                               prior_weight=o.prior_weight, noise=o.noise, robust=o.robust)
    on, on_static = (validation, validation_static) if validation is not None else (ds, static)
    result.validation = validate_inertial(result, on, on_static, o.velocity)
    result.validation["on"] = validation_on or ("validation data" if validation is not None else "identification data")
    if method_extra:
        result.method.update(method_extra)
    if data_extra:
        result.data.update(data_extra)
    _write(result, outputs, ds if keep_samples else None, "Inertial parameter identification",
           lambda values: validate_inertial(_with_values(result, values), on, on_static, o.velocity), o.strict)
    return result


# ------------------------------------------------------------------------------ from files
def load_calibration(path) -> dict:
    """A calibration YAML (``basesense calibrate``): {offset, calibration_matrix (36), source}."""
    from basesense_io.yamldoc import key, load_yaml, numbers

    doc = load_yaml(path, "calibration file")
    C = np.asarray(numbers(key(doc, "sensor.calibration_matrix", path, "36 numbers (C, row-major)"), path,
                           "sensor.calibration_matrix", 36)).reshape(6, 6)
    o = np.asarray(numbers(key(doc, "sensor.offset", path, "6 numbers"), path, "sensor.offset", 6))
    return {"offset": o, "calibration_matrix": C.ravel(), "source": str(path)}


def apply_calibration(calibration: dict | None, datasets) -> None:
    """wrench = C (reading - offset) on every dataset given (in place; None entries skipped)."""
    if calibration is None:
        return
    C = np.asarray(calibration["calibration_matrix"], float).reshape(6, 6)
    o = np.asarray(calibration["offset"], float)
    for ds in datasets:
        if ds is not None:
            ds.wrench = (ds.wrench - o) @ C.T


@dataclass
class Inputs:
    """Files of one run: the data, optionally validation data, a calibration and bag topics."""

    data: str
    validate: str | None = None
    calibration: str | None = None
    joint_states_topic: str | None = None
    wrench_topic: str | None = None
    static: str | None = None  # inertial: the static pass of ``data``
    validate_static: str | None = None  # inertial: the static pass of ``validate``
    say: Callable[[str], None] = field(default=lambda text: None)

    def read(self, path, model) -> Dataset | None:
        """One input (CSV or bag) with the model's joints, or None for no path; a CSV's ``stop``
        column (the identification node's stops) is kept."""
        if not path:
            return None
        if Path(path).suffix.lower() == ".csv":
            return read_csv(path, model.joint_names, extra_columns=(STOP_COLUMN,))
        return read_input(path, model.joint_names, self.joint_states_topic, self.wrench_topic)


def mass_from_files(model, inputs: Inputs, outputs: Outputs, options: MassOptions | None = None,
                    grouping: StopGrouping | None = None):
    """:func:`identify_mass_stops` on a sample file (CSV or bag): calibration applied, stops found."""
    g = grouping or StopGrouping()
    ds, vds = inputs.read(inputs.data, model), inputs.read(inputs.validate, model)
    cal = load_calibration(inputs.calibration) if inputs.calibration else None
    apply_calibration(cal, [ds, vds])
    stops = g.stops(ds)
    inputs.say(f"identify mass: {len(ds)} samples -> {len(stops)} stops ({g.resolved(ds)})")
    vstops = g.stops(vds) if vds is not None else None
    return identify_mass_stops(model, stops, outputs, options, vstops,
                               "validation data" if vds is not None else "identification data (no --validate)", cal)


def inertial_from_files(model, inputs: Inputs, outputs: Outputs, options: InertialOptions | None = None):
    """:func:`identify_inertial_data` on sample files (CSV or bag), calibration applied."""
    ds, static = inputs.read(inputs.data, model), inputs.read(inputs.static, model)
    vds, vstatic = inputs.read(inputs.validate, model), inputs.read(inputs.validate_static, model)
    cal = load_calibration(inputs.calibration) if inputs.calibration else None
    apply_calibration(cal, [ds, static, vds, vstatic])
    return identify_inertial_data(model, ds, outputs, options, static, vds, vstatic,
                                  "validation data" if vds is not None else "identification data (no --validate)",
                                  cal, keep_samples=False)
