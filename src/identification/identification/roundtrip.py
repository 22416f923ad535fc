"""The written parameter file checked by reading it back, and the warnings that make a result
untrustworthy.

Round trip: the file's ``links`` replace the URDF's (every link's 10 parameters from its mass, COM
and inertia about the COM, fixed links merged into their body), the sensor offset is read from its
``sensor`` block, and the base parameters
phi_b = K phi (thesis eq 4.14) are recomputed from them, then the validation (Table 4.2 / Fig 4.9)
with those values. A file therefore never says what its links do not do: the mismatch is reported
beside the values, and a warning is raised when it exceeds :data:`ROUND_TRIP_TOL`.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import yaml

#: relative mismatch (largest |difference| / largest |value|) above which the file disagrees with itself
ROUND_TRIP_TOL = 1e-9
#: unit-norm-column condition number above which the data excite the parameters poorly (eq 4.11)
POOR_CONDITION = 1e3
#: validation error above this many times the noise level counts as "far above the noise"
NOISE_FACTOR = 5.0
#: a parameter is "not determined" when its std exceeds its |value| and this fraction of the largest
#: |value| (a parameter that is truly near zero has a std above its value without being a problem)
UNDETERMINED = 1e-3


def links_to_bodies(model, links: dict) -> np.ndarray:
    """(n_bodies, 10) body parameters of a file's ``links`` (each link's URDF-form mass, COM, inertia
    about the COM; fixed children merged into their body at their placement, the URDF's own values
    for any link the file does not list). Any values, physical or not: this is a check."""
    import pinocchio as pin

    from identification.parameters import body_links, fixed_children, link_parameters, urdf_link_parameters

    urdf = urdf_link_parameters(model)

    def own(name):
        e = links.get(name)
        return urdf[name] if e is None else link_parameters(e["mass"], e["com"], e["inertia"])

    children = fixed_children(model)
    out = []
    for name in body_links(model):
        body = own(name)
        for child, placement in children.get(name, []):
            body = body + placement.act(pin.Inertia.FromDynamicParameters(own(child))).toDynamicParameters()
        out.append(body)
    return np.array(out)


def file_base_parameters(result, path) -> tuple[np.ndarray, dict]:
    """The base parameters of the links and sensor offset written in ``path`` (the result's URDF,
    the file's links in place of its own), and the parsed file."""
    doc = yaml.safe_load(Path(path).read_text())
    space = result.base.space
    bodies = links_to_bodies(result.model, doc["links"])
    phi = bodies[:, :space.per_body].ravel()
    if space.offsets:
        sensor = doc.get("sensor", {})
        C = np.asarray(sensor.get("calibration_matrix", np.eye(6).ravel()), float).reshape(6, 6)
        raw = np.zeros(6) if result.calibration is None else np.asarray(result.calibration["offset"], float)
        phi = np.concatenate([phi, C @ (np.asarray(sensor.get("offset", np.zeros(6)), float) - raw)])
    return result.base.map(phi), doc


def round_trip(result, path, validate=None) -> dict:
    """Reload ``path`` and compare: the base parameters its links give against the values it
    reports, and (``validate(values) -> validation dict``) the validation recomputed from them."""
    values, doc = file_base_parameters(result, path)
    reported = np.array([p["value"] for p in doc["base_parameters"]], float)
    diff = np.abs(values - reported)
    scale = max(np.abs(reported).max(), 1e-300)
    out = {"base_parameters_from_links": values,
           "max_relative_mismatch": float(diff.max() / scale),
           "max_mismatch": float(diff.max()),
           "links_consistent": all(all(v for k, v in c.items() if k != "principal_moments")
                                   for c in doc.get("consistency", {}).values())}
    if validate is not None:
        v = validate(values)
        out["validation"] = {k: v[k] for k in ("rms_error", "max_error", "relative_rms_error") if k in v}
    return out


def trust_warnings(result) -> list[str]:
    """What makes ``result`` untrustworthy, each a sentence: links that are not physical, a file
    that disagrees with itself, parameters the data do not determine (std above |value|), a poor
    condition number, a validation error far above the noise, a consistent fit far from the data."""
    out = []
    if result.realisation:
        for link, c in result.realisation["consistency"].items():
            bad = [k for k in ("mass_positive", "inertia_positive_definite", "triangle_inequalities") if not c[k]]
            if bad:
                mass = result.realisation["links"][link]["mass"]
                out.append(f"links.{link} is not a physical body ({', '.join(bad)} false; mass {mass:.4g} kg): "
                           "an estimator loading it computes nonsense (use the consistent fit)")
    rt = result.round_trip
    if rt is not None and rt["max_relative_mismatch"] > ROUND_TRIP_TOL:
        out.append(f"the written links do not reproduce the reported base parameters (mismatch "
                   f"{rt['max_relative_mismatch']:.3g} of the largest, tolerance {ROUND_TRIP_TOL:g})")
    top = max(np.abs(result.values).max(), 1e-300) if len(result.values) else 1.0
    for i, (v, s, name) in enumerate(zip(result.values, result.std, result.names)):
        if not np.isfinite(s) or (s > abs(v) and s > UNDETERMINED * top):
            out.append(f"base parameter {i + 1} ({name}) is not determined by the data: value {v:.4g}, std {s:.3g}")
    cond = result.lsq.condition_number_scaled
    if not np.isfinite(cond) or cond > POOR_CONDITION:
        out.append(f"condition number {cond:.4g} (unit-norm columns) is poor (above {POOR_CONDITION:g}): the "
                   "data excite some parameter combinations barely; use more varied poses or trajectories")
    out += _validation_warnings(result)
    fit = result.fit or {}
    if "delta_chi2" in fit:
        from scipy.stats import chi2

        r = len(result.values)
        limit = float(chi2.ppf(0.999, r))
        if fit["delta_chi2"] > limit:
            out.append(f"the physically consistent fit is far from the data (delta chi-square {fit['delta_chi2']:.4g} "
                       f"for {r} parameters, 99.9 % level {limit:.4g}): the model or the noise level is wrong")
    return out


def _validation_warnings(result) -> list[str]:
    """A validation error far above what the noise explains (only when the noise is known)."""
    v, noise = result.validation, result.data.get("noise")
    if not v or not noise:
        return []
    top = max(noise.values())
    noise = {a: max(x, 1e-6 * top) for a, x in noise.items()}  # rounding-level axes as the fit weights them
    if result.kind == "mass":
        count = result.data.get("samples", 1) / max(result.data.get("stops", 1), 1)
        expected = {a: s / np.sqrt(count) for a, s in noise.items()}
    else:
        gain = result.data.get("filtered_noise", {}).get("fx", 1.0) / max(result.data["noise"]["fx"], 1e-300)
        expected = {a: x * gain for a, x in noise.items()}
    out = []
    for axis, err in v.get("rms_error", {}).items():
        level = expected.get(axis, 0.0)
        if level > 0 and err > NOISE_FACTOR * level:
            out.append(f"validation RMS error on {axis} is {err:.4g}, {err / level:.1f} x the noise level {level:.3g}: "
                       "the parameters do not explain the data as well as the noise allows")
    return out
