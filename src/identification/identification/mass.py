"""Mass parameter identification from static base wrenches (thesis chapter 4.2, eqs 4.2-4.15).

The arm stops at a set of poses; at each stop the base wrench is oversampled and averaged. The
static regressor w = Y(q) phi (eq 4.7, built from the URDF by :mod:`identification.regressor`)
is reduced to its identifiable groups (for the PUMA with the wrist held: the six groups of eq 4.14
plus the total mass and the pedestal's horizontal first moments), then solved by weighted least
squares (eq 4.15; each stop weighted by its sample count, each axis by its residual variance).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from identification.base_params import BaseParameters, find_base_parameters
from identification.data import DataError, Dataset
from identification.lsq import AxisLeastSquares, RankDeficientError
from identification.parameters import AXES, ParameterSpace
from identification.regressor import WrenchRegressor
from identification.result import Identification, axis_dict

#: thesis chapter 4.2.2: the PUMA's first three joints within these bounds, wrist held
THESIS_BOUNDS_DEG = {"joint_1": (-90.0, -270.0), "joint_2": (-35.0, 85.0), "joint_3": (0.0, -90.0)}


@dataclass
class Stops:
    """Averaged static samples, one row per stop."""

    position: np.ndarray  # (S, n) mean joint positions
    wrench: np.ndarray  # (S, 6) mean wrench
    count: np.ndarray  # (S,) samples averaged
    scatter: np.ndarray  # (S, 6) standard deviation of the samples within the stop
    time: np.ndarray  # (S, 2) first and last sample time
    joint_names: list[str]
    source: str = "<memory>"

    def __len__(self) -> int:
        return len(self.count)

    def select(self, index) -> "Stops":
        """The stops at ``index``."""
        return Stops(self.position[index], self.wrench[index], self.count[index], self.scatter[index],
                     self.time[index], self.joint_names, self.source)


def group_stops(ds: Dataset, tolerance: float = 1e-3, min_samples: int = 5, settle: int = 0) -> Stops:
    """Group consecutive samples whose positions stay within ``tolerance`` (rad, every joint) of the
    stop's first sample; stops with fewer than ``min_samples`` samples (motion) are dropped, and
    the first ``settle`` samples of each stop are discarded before averaging."""
    Q, N = ds.position, len(ds)
    bounds = []
    s = 0
    while s < N:
        win = 16
        end = N
        while True:
            stop = min(s + win, N)
            dev = np.abs(Q[s:stop] - Q[s]).max(axis=1)
            out = np.flatnonzero(dev > tolerance)
            if out.size:
                end = s + int(out[0])
                break
            if stop == N:
                end = N
                break
            win *= 4
        if end - s - settle >= min_samples:
            bounds.append((s + settle, end))
        s = max(end, s + 1)
    if not bounds:
        raise DataError(f"{ds.source}: no stop found (no {min_samples} consecutive samples within "
                        f"{tolerance} rad); is this static data? (--stop-tolerance, --min-stop-samples)")
    return _average(ds, [np.arange(a, b) for a, b in bounds])


def rest_mask(ds: Dataset, rest_speed: float = 2e-3, window: float = 0.05) -> np.ndarray:
    """Per sample: is the arm at rest? Every joint's speed, from the position change over
    ``window`` s centred on the sample, at most ``rest_speed`` rad/s (a window, not one period, so
    that an encoder count flickering does not read as motion)."""
    t, Q = ds.time, ds.position
    N = len(ds)
    if N < 2:
        return np.zeros(N, bool)
    T = float(np.median(np.diff(t)))
    w = max(1, int(round(0.5 * window / T)))
    # the window stays inside a stretch of regular samples (a gap in time is no motion seen)
    block = np.concatenate([[0], np.cumsum(np.diff(t) > 1.5 * T)])
    first = np.searchsorted(block, block, side="left")
    last = np.searchsorted(block, block, side="right") - 1
    k = np.arange(N)
    lo, hi = np.maximum(k - w, first), np.minimum(k + w, last)
    speed = np.abs(Q[hi] - Q[lo]).max(axis=1) / np.maximum(t[hi] - t[lo], 1e-12)
    return np.where(hi > lo, speed, 0.0) <= rest_speed


def find_stops(ds: Dataset, rest_speed: float = 2e-3, min_time: float = 0.0, settle: float = 0.0,
               window: float = 0.05, merge: float = 1e-3, min_samples: int = 5, trim: float = 0.0) -> Stops:
    """Stops where the arm is at rest (:func:`rest_mask`) for at least ``min_time`` s and
    ``min_samples`` samples, averaged
    after dropping their first ``settle`` s (thesis 4.2.2: the arm settles, then the sensor is
    oversampled). Moves are left out however slowly they end, so the samples of a stop hold the
    static wrench of eq 4.7 only. Rests at the same pose (mean positions within ``merge`` rad), cut
    by a moment of motion (a joint slipping, an arm hunting), are one stop without that moment.
    ``trim`` s are dropped at the end of each stop too (where the next move may already begin)."""
    ranges = rest_ranges(ds, rest_speed, min_time, settle, window, merge, min_samples, trim)
    if not ranges:
        raise DataError(f"{ds.source}: no stop found (the arm never at rest, below {rest_speed:g} rad/s, for "
                        f"{min_time:g} s and {min_samples} samples); is this static data? (--rest-speed, "
                        "--min-stop-time, --min-stop-samples)")
    return _average(ds, ranges)


def rest_ranges(ds: Dataset, rest_speed: float = 2e-3, min_time: float = 0.0, settle: float = 0.0,
                window: float = 0.05, merge: float = 1e-3, min_samples: int = 5, trim: float = 0.0) -> list:
    """The sample indices of each stop of :func:`find_stops` (same arguments)."""
    rest = rest_mask(ds, rest_speed, window)
    edges = np.flatnonzero(np.diff(np.concatenate([[0], rest.astype(int), [0]])))
    runs = []
    if len(ds) > 1:  # a gap in time ends a run too
        gaps = np.flatnonzero(np.diff(ds.time) > 1.5 * float(np.median(np.diff(ds.time)))) + 1
    else:
        gaps = np.zeros(0, int)
    for a, b in zip(edges[::2], edges[1::2]):
        cuts = [a] + [int(g) for g in gaps if a < g < b] + [b]
        runs += list(zip(cuts[:-1], cuts[1:]))
    groups: list[list[tuple[int, int]]] = []
    for a, b in runs:
        if b - a < 2:
            continue
        if groups:
            pa, pb = groups[-1][-1]
            if np.abs(ds.position[a:b].mean(axis=0) - ds.position[pa:pb].mean(axis=0)).max() <= merge:
                groups[-1].append((a, b))
                continue
        groups.append([(a, b)])
    ranges = []
    for g in groups:
        start = int(np.searchsorted(ds.time, ds.time[g[0][0]] + settle - 1e-12))
        end = int(np.searchsorted(ds.time, ds.time[g[-1][1] - 1] - trim + 1e-12, side="right"))
        pieces = [(max(a, start), min(b, end)) for a, b in g if min(b, end) - max(a, start) >= 1]
        rest_time = sum(ds.time[b - 1] - ds.time[a] for a, b in g)
        if pieces and rest_time >= min_time - 1e-9 and sum(b - a for a, b in pieces) >= max(min_samples, 2):
            ranges.append(np.concatenate([np.arange(a, b) for a, b in pieces]))
    return ranges


def rest_noise(ds: Dataset, **kw) -> np.ndarray | None:
    """Per-axis noise of one wrench sample where the data hold the arm at rest (:func:`rest_ranges`),
    from successive differences, robustly (1.4826 MAD / sqrt 2: blind to a slow change of the wrench
    and to a step, such as a motion starting from rest inside the rest window); None without a rest
    of a few samples."""
    ranges = rest_ranges(ds, **kw)
    diffs = [np.diff(ds.wrench[idx], axis=0)[np.diff(idx) == 1] for idx in ranges]
    diffs = [d for d in diffs if len(d)]
    if not diffs or sum(len(d) for d in diffs) < 10:
        return None
    d = np.concatenate(diffs)
    sigma = 1.4826 * np.median(np.abs(d - np.median(d, axis=0)), axis=0) / np.sqrt(2.0)
    return sigma if np.any(sigma > 0) else None


def labelled_stops(ds: Dataset, column: str = "stop") -> Stops:
    """Stops by the data's own ``column`` (the identification node writes one: the index of the stop
    each sample was averaged in, -1 elsewhere): exactly the node's stops."""
    label = np.asarray(ds.extra[column])
    ids = [k for k in np.unique(label) if k >= 0]
    if not ids:
        raise DataError(f"{ds.source}: column {column!r} marks no stop")
    return _average(ds, [np.flatnonzero(label == k) for k in ids])


def _average(ds: Dataset, ranges) -> Stops:
    """Stops from the sample indices of each: mean position and wrench, count, scatter, times."""
    Q = ds.position
    pos, wr, cnt, sc, tm = [], [], [], [], []
    for idx in ranges:
        idx = np.asarray(idx)
        pos.append(Q[idx].mean(axis=0))
        wr.append(ds.wrench[idx].mean(axis=0))
        cnt.append(len(idx))
        sc.append(ds.wrench[idx].std(axis=0, ddof=1) if len(idx) > 1 else np.zeros(6))
        tm.append((ds.time[idx[0]], ds.time[idx[-1]]))
    return Stops(np.array(pos), np.array(wr), np.array(cnt), np.array(sc), np.array(tm),
                 list(ds.joint_names), ds.source)


# ---------------------------------------------------------------------------------- pose design
def _path_stops(waypoints: np.ndarray, count: int) -> np.ndarray:
    seg = np.linalg.norm(np.diff(waypoints, axis=0), axis=1)
    s = np.concatenate([[0.0], np.cumsum(seg)])
    targets = np.linspace(0.0, s[-1], count)
    return np.array([np.interp(targets, s, waypoints[:, j]) for j in range(waypoints.shape[1])]).T


def static_condition(model, poses: np.ndarray, base: BaseParameters, axes=None) -> float:
    """Condition number (unit-norm columns) of the stacked base regressor at ``poses`` (eq 4.11)."""
    reg = WrenchRegressor(model, base.space)
    G = reg.gravity_regressor(poses, base.independent)
    use = np.ones(6, bool) if axes is None else np.isin(AXES, axes)
    Y = G[:, use, :].reshape(-1, base.size)
    Y = Y / np.maximum(np.linalg.norm(Y, axis=0), 1e-300)
    s = np.linalg.svd(Y, compute_uv=False)
    return float(s[0] / s[-1]) if s[-1] > 0 else float("inf")


def line_poses(model, lower, upper, stops: int = 50, candidates: int = 32, seed: int = 0,
               offsets: bool = True) -> tuple[np.ndarray, dict]:
    """Stops equally spaced along straight joint-space lines inside the box [lower, upper].

    Joints with lower == upper are held. Candidate paths: the box diagonal and polylines through
    its corners in random orders; the one whose stops give the best-conditioned base regressor
    (eq 4.11) is returned with {'condition_number', 'waypoints', 'diagonal_condition_number'}.
    """
    lower, upper = np.asarray(lower, float), np.asarray(upper, float)
    moving = np.abs(upper - lower) > 0
    k = int(moving.sum())
    if k == 0:
        raise ValueError("no joint moves: lower == upper for every joint")
    space = ParameterSpace.from_model(model, "mass", offsets)
    base = find_base_parameters(model, space, "static", moving, lower)
    rng = np.random.default_rng(seed)
    mi = np.flatnonzero(moving)
    corners = np.repeat(lower[None], 2**k, axis=0)
    for c in range(2**k):
        for b, j in enumerate(mi):
            if (c >> b) & 1:
                corners[c, j] = upper[j]
    diag = np.vstack([lower, upper])
    best_way, best_cond = diag, static_condition(model, _path_stops(diag, stops), base)
    diag_cond = best_cond
    for _ in range(candidates):
        order = rng.permutation(2**k)
        length = min(2**k, max(3, int(rng.integers(3, 2**k + 2))))
        way = corners[order[:length]]
        cond = static_condition(model, _path_stops(way, stops), base)
        if cond < best_cond:
            best_way, best_cond = way, cond
    return _path_stops(best_way, stops), {"condition_number": best_cond, "waypoints": best_way,
                                         "diagonal_condition_number": diag_cond}


def thesis_poses(model, stops: int = 50, **kw) -> tuple[np.ndarray, dict]:
    """The thesis' mass experiment for the PUMA: joints 1-3 within THESIS_BOUNDS_DEG, others at 0."""
    lo = np.zeros(model.nq)
    hi = np.zeros(model.nq)
    for j, name in enumerate(model.joint_names):
        if name in THESIS_BOUNDS_DEG:
            lo[j], hi[j] = np.radians(THESIS_BOUNDS_DEG[name])
    return line_poses(model, lo, hi, stops, **kw)


# ---------------------------------------------------------------------------------- identification
def moving_joints(position: np.ndarray, tolerance: float) -> tuple[np.ndarray, np.ndarray]:
    """(joints whose stops span more than ``tolerance``, median position of each joint)."""
    span = position.max(axis=0) - position.min(axis=0)
    return span > tolerance, np.median(position, axis=0)


def stop_noise(stops: Stops) -> np.ndarray | None:
    """Per-axis noise of one sample, measured at rest: the within-stop scatter pooled over the stops
    (None when the stops hold single samples or the readings do not scatter at all)."""
    dof = np.maximum(stops.count - 1, 0)
    if dof.sum() < 2:
        return None
    sigma = np.sqrt((dof[:, None] * stops.scatter**2).sum(axis=0) / dof.sum())
    return sigma if np.any(sigma > 0) else None


def identify_mass(model, stops: Stops, offsets: bool = True, axes=None, fixed_tolerance: float = 1e-3,
                  solver: str = "qr", ridge: float = 0.0, calibration: dict | None = None,
                  realise_links: bool = True, fit: str = "consistent", prior_weight: float = 0.0,
                  noise="rest", robust: str | None = None) -> Identification:
    """Mass parameters from averaged stops (eq 4.15). ``axes`` limits the equations (e.g. ('mx',
    'my') as in eq 4.12); default all six (the force rows then fix the total mass, or with
    ``offsets`` the constant axes fix the sensor offsets).

    ``noise``: 'rest' (default) weights each axis by its noise measured at rest (:func:`stop_noise`;
    a stop's mean has variance sigma^2 / count) and gives standard deviations from that noise;
    'residual' weights by the fit's own residual variance per axis; or six values (N, N·m, one
    sample). ``robust`` 'huber': stops far off the fit (a bump, a stop not at rest) are downweighted
    (iteratively reweighted least squares). ``fit``: 'consistent' (every link's mass positive,
    :mod:`identification.consistent`) or 'lsq'; ``prior_weight``: the URDF as a weighted prior."""
    from identification.consistent import apply_fit
    from identification.realize import determined_torques
    from identification.robust import huber_weights

    if list(stops.joint_names) != list(model.joint_names):
        raise DataError(f"stops are for joints {stops.joint_names}, the URDF has {model.joint_names}")
    moving, fixed = moving_joints(stops.position, fixed_tolerance)
    if not moving.any():
        raise DataError(f"all {len(stops)} stops are at the same pose (within {fixed_tolerance} rad): "
                        "move the arm between stops")
    space = ParameterSpace.from_model(model, "mass", offsets)
    base = find_base_parameters(model, space, "static", moving, fixed)
    use = np.ones(6, bool) if axes is None else np.isin(AXES, list(axes))
    need = int(np.ceil(base.size / 2.0))
    if len(stops) < need:
        raise DataError(f"too few poses: {len(stops)} stops for {base.size} base parameters "
                        f"(each stop gives at most two configuration-dependent equations, Mx and My); "
                        f"need at least {need}, better several times more")
    reg = WrenchRegressor(model, space)
    G = reg.gravity_regressor(stops.position, base.independent)
    sigma = _noise(noise, stops)
    weights = stops.count.astype(float)
    rss = lambda x: (weights[:, None] * (stops.wrench - G @ x) ** 2).sum(axis=0)
    try:
        for _ in range(20 if robust else 1):
            acc = AxisLeastSquares(base.size)
            acc.add(G, stops.wrench, weights=weights)
            lsq = acc.solve(solver=solver, ridge=ridge, use_axes=use, residuals=rss, noise=sigma)
            if not robust:
                break
            scale = sigma if sigma is not None else lsq.sigma
            z = np.sqrt(stops.count)[:, None] * (stops.wrench - G @ lsq.x) / np.maximum(scale, 1e-300)
            new = stops.count * huber_weights(np.abs(z[:, use]).max(axis=1))
            if np.allclose(new, weights, rtol=1e-6):
                break
            weights = new
    except RankDeficientError as exc:
        raise RankDeficientError(f"{exc}. Moving joints: "
                                 f"{[n for n, m in zip(model.joint_names, moving) if m]}") from None
    fit_lsq = lsq
    pred = G @ fit_lsq.x
    res = stops.wrench - pred
    data = {"source": stops.source, "stops": len(stops), "samples": int(stops.count.sum()),
            "samples_per_stop": {"min": int(stops.count.min()), "max": int(stops.count.max())},
            "time_span": [float(stops.time[0, 0]), float(stops.time[-1, 1])],
            "duration": float(stops.time[-1, 1] - stops.time[0, 0]),
            "moving_joints": [n for n, m in zip(model.joint_names, moving) if m],
            "fixed_joints": base.fixed_joints(model.joint_names),
            "axes": [a for a, u in zip(AXES, use) if u],
            "within_stop_scatter": axis_dict(np.sqrt(np.average(stops.scatter**2, axis=0,
                                                                weights=np.maximum(stops.count - 1, 0) + 1e-12)))}
    method = {"regressor": "static, w = Y(q) phi (eq 4.7) from the URDF", "structure": "static",
              "offset": "estimated (offset columns)" if offsets else "none (readings assumed zeroed)",
              "solver": {"qr": "weighted least squares (QR), eq 4.15", "svd": "truncated SVD",
                         "ridge": f"ridge {ridge}"}[solver],
              "weights": ("stop sample count x inverse noise variance per axis (noise "
                          + ("measured at rest, within the stops)" if isinstance(noise, str) else "given)")
                          if sigma is not None else "stop sample count x inverse residual variance per axis"),
              "std": "from the noise" if sigma is not None else "from the residuals"}
    if robust:
        method["robust"] = (f"{robust}: stops downweighted by their residual ({int((weights < 0.999 * stops.count).sum())}"
                            f" of {len(stops)} below full weight)")
    if sigma is not None:
        data["noise"] = axis_dict(sigma)
    result = Identification("mass", model, base, fit_lsq, data, method,
                            {"per_stop": axis_dict(np.sqrt((res**2).mean(axis=0))),
                             "sigma_single_sample": axis_dict(fit_lsq.sigma)}, calibration=calibration)
    result.determined = {"static_torque": determined_torques(model, base)}
    if realise_links:
        apply_fit(result, fit, prior_weight, rss)
    return result


def _noise(noise, stops: Stops) -> np.ndarray | None:
    """The per-axis noise of one sample for the weights, or None (residual weighting)."""
    if noise is None or (isinstance(noise, str) and noise == "residual"):
        return None
    if isinstance(noise, str):
        if noise != "rest":
            raise ValueError(f"noise must be 'rest', 'residual' or six values, got {noise!r}")
        return stop_noise(stops)
    sigma = np.asarray(noise, float).reshape(-1)
    if sigma.size != 6 or np.any(sigma <= 0) or not np.all(np.isfinite(sigma)):
        raise DataError(f"noise needs six positive values (fx fy fz mx my mz), got {sigma.tolist()}")
    return sigma


def predict_static(result: Identification, position: np.ndarray) -> np.ndarray:
    """Predicted static wrench (N, 6) at joint positions, from the identified base parameters."""
    reg = WrenchRegressor(result.model, result.base.space)
    return reg.gravity_regressor(position, result.base.independent) @ result.values


def validate_mass(result: Identification, stops: Stops) -> dict:
    """Predicted vs measured moments on (other) stops: Table 4.2 (RMS and maximum error per axis)."""
    pred = predict_static(result, stops.position)
    err = stops.wrench - pred
    out = {"source": stops.source, "stops": len(stops),
           "rms_error": axis_dict(np.sqrt((err**2).mean(axis=0))),
           "max_error": axis_dict(np.abs(err).max(axis=0)),
           "_measured": stops.wrench, "_predicted": pred}
    return out
