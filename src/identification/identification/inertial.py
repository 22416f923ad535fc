"""Inertial parameter identification from the base wrench during motion (thesis chapter 4.3).

The base wrench is w = G(q) phi - d/dt (H(q, qdot) phi) (:mod:`identification.regressor`). The
double low-pass filtering of eqs 4.19-4.28 removes the acceleration: with h = H phi taken from its
first sample on (h~ = h - h(t0)),

    ((w)_l)_d = ( (G)_l - l (H~ - (H~)_l) )_d phi         (general form of eqs 4.23 / 4.26)

so only positions and velocities are needed (velocities by central differences of the encoder
positions unless the data's own are chosen). Gravity and sensor offset are removed either by a
static pass at the same positions (eqs 4.29-4.30, structure 'dynamic': the thesis' method) or by
keeping G and six offset columns in the regression (structure 'full'). Base parameters are found
numerically for the joints that actually move (the others held at their median angle), and the
regression streams through the data in chunks (memory O(r^2), time linear in the samples).
"""
from __future__ import annotations

import sys

import numpy as np

from identification.base_params import BaseParameters, find_base_parameters
from identification.data import DataError, Dataset
from identification.filters import DoubleFilter
from identification.lsq import AxisLeastSquares, RankDeficientError
from identification.parameters import ParameterSpace
from identification.regressor import WrenchRegressor
from identification.result import Identification, axis_dict

#: thesis chapter 4.3.2
THESIS_L, THESIS_D = 1.0, 50.0
#: samples of filtered residuals used for their autocorrelation time when the data are too large
#: to keep in memory (one more pass over a prefix instead of all of it)
RESIDUAL_PREFIX = 200_000


def sample_period(t: np.ndarray, source: str = "data") -> float:
    """The constant sample period of ``t`` (DataError for irregular or non-increasing time)."""
    dt = np.diff(t)
    if dt.size == 0:
        raise DataError(f"{source}: a single sample; inertial identification needs a time series")
    T = float(np.median(dt))
    if T <= 0:
        raise DataError(f"{source}: time does not increase")
    if np.any(dt <= 0):
        raise DataError(f"{source}: time is not strictly increasing at {int(np.argmax(dt <= 0))}")
    if np.abs(dt - T).max() > 0.5 * T:
        k = int(np.argmax(np.abs(dt - T)))
        raise DataError(f"{source}: irregular sampling (period {T:.6g} s, gap of {dt[k]:.6g} s at "
                        f"t = {t[k]:.6g} s); the filters need a constant sample period")
    return T


def joint_velocities(ds: Dataset, mode: str = "positions") -> np.ndarray:
    """'positions': central differences of the positions (second order); 'columns': the data's own."""
    if mode == "columns":
        if ds.velocity is None:
            raise DataError(f"{ds.source} has no <joint>.velocity columns (use velocity from positions)")
        return ds.velocity
    if mode != "positions":
        raise ValueError(f"velocity mode must be 'positions' or 'columns', got {mode!r}")
    return np.gradient(ds.position, ds.time, axis=0, edge_order=2)


def match_static(ds: Dataset, static: Dataset, tolerance: float = 1e-3) -> np.ndarray:
    """The static-pass wrench for every sample of ``ds``: row by row when the static pass has the
    same positions, else the nearest static position (DataError if farther than ``tolerance``)."""
    if len(static) == len(ds) and np.abs(static.position - ds.position).max() <= tolerance:
        return static.wrench
    from scipy.spatial import cKDTree

    dist, idx = cKDTree(static.position).query(ds.position)
    if dist.max() > tolerance:
        k = int(np.argmax(dist))
        raise DataError(f"static pass {static.source} has no pose within {tolerance} rad of sample {k} "
                        f"(t = {ds.time[k]:.4g} s; nearest is {dist[k]:.3g} rad away)")
    return static.wrench[idx]


class FilteredStream:
    """Chunks of (filtered base regressor (m, 6, r), filtered wrench (m, 6)) for one dataset."""

    def __init__(self, model, base: BaseParameters, l: float, d: float, chunk: int = 10000,
                 sampling: str = "zoh", delay: float = 0.0, sensor_bandwidth: float = 0.0):
        self.model, self.base, self.l, self.d, self.chunk = model, base, l, d, chunk
        self.sampling, self.delay, self.sensor_bandwidth = sampling, float(delay), float(sensor_bandwidth)
        self.reg = WrenchRegressor(model, base.space)

    def __call__(self, Q, QD, W, T, static=None, progress=None, split: bool = False):
        sel = self.base.independent
        full = self.base.structure == "full"
        filt = DoubleFilter(self.l, self.d, T, self.sampling, self.sensor_bandwidth)
        static_filt = DoubleFilter(self.l, self.d, T, self.sampling, self.sensor_bandwidth) if split else None
        N = len(Q)
        Qg = Q
        if self.delay:
            # the reading's static part belongs to the positions `delay` s before the sample
            f = self.delay / T
            Qg = Q - f * np.diff(Q, axis=0, prepend=Q[:1])
            if static is not None:
                static = static - f * np.diff(static, axis=0, prepend=static[:1])
        for a in range(0, N, self.chunk):
            b = min(a + self.chunk, N)
            kin = self.reg.kinematics(Q[a:b])
            H = self.reg.momentum_regressor(Q[a:b], QD[a:b], sel, kin)
            G = None
            if full:
                G = self.reg.gravity_regressor(Qg[a:b], sel, None if self.delay else kin)
            Y = filt.regressor(G, H)
            w = W[a:b] if static is None else W[a:b] - filt.static(static[a:b])
            out = (Y, filt.data(w))
            if split:
                out = out + ((static_filt.regressor(G, 0.0 * H) if full else np.zeros_like(Y)),)
            if progress:
                progress(b, N)
            yield out


def _autocorr_time(e: np.ndarray, max_lag: int | None = None) -> float:
    """Integrated autocorrelation time (samples) of a residual series, up to its first small lag."""
    e = e - e.mean()
    n = len(e)
    if n < 4 or not np.any(e):
        return 1.0
    f = np.fft.rfft(e, 2 * n)
    ac = np.fft.irfft(f * np.conj(f))[:n]
    ac /= ac[0]
    max_lag = n // 4 if max_lag is None else max_lag
    tau = 1.0
    for k in range(1, max_lag):
        if ac[k] < 0.05:
            break
        tau += 2 * ac[k]
    return float(tau)


def _progress_printer(label: str):
    tty = sys.stderr.isatty()
    state = {"last": -1}

    def show(done: int, total: int):
        pct = int(100 * done / max(total, 1))
        if pct == state["last"] or (not tty and pct % 25 and done != total):
            return
        state["last"] = pct
        end = "\r" if tty and done < total else "\n"
        print(f"{label}: {done}/{total} samples ({pct}%)", end=end, file=sys.stderr, flush=True)

    return show


def identify_inertial(model, ds: Dataset, static: Dataset | np.ndarray | None = None, offsets: bool = True,
                      l: float = THESIS_L, d: float = THESIS_D, velocity: str = "positions",
                      fixed_tolerance: float = 1e-2, solver: str = "qr", ridge: float = 0.0,
                      chunk: int = 10000, progress=None, residuals: bool = True,
                      calibration: dict | None = None, realise_links: bool = True,
                      base: BaseParameters | None = None, sampling: str = "point",
                      delay: float = 0.0, sensor_bandwidth: float = 0.0, fit: str = "consistent",
                      prior_weight: float = 0.0, noise="auto", robust: str | None = None) -> Identification:
    """Identify the inertial base parameters from one motion dataset.

    ``static``: the static pass (a Dataset at the same positions, or the (N, 6) wrench per sample):
    gravity and offset are then subtracted (eq 4.30) and only motion-induced parameters are
    identified. Without it, gravity and (with ``offsets``) sensor offsets stay in the regression.
    ``progress(done, total)`` or True for a progress line on stderr. ``sampling``: 'point' (default:
    samples of the wrench at the sample instants), 'zoh' or 'sensor' (:mod:`identification.filters`);
    ``delay``: s by which the wrench reading lags the sampled positions (sensor / converter latency).

    ``noise``: six values (N, N·m, one raw sample), 'rest' (measured where the data hold the arm at
    rest, :func:`identification.mass.rest_noise`), 'auto' (rest if the data have such stretches,
    else residual) or 'residual'. With a noise the axes are weighted by it and the covariance is the
    exact one of white sensor noise through the filters, (Y^T W Y)^-1 Y^T W F F^T W Y (Y^T W Y)^-1
    (F the filters; the filtered noise is strongly correlated); otherwise by the residual variance
    inflated by the residuals' autocorrelation time. ``robust`` 'huber': filtered samples far off the
    fit are downweighted. ``fit``: 'consistent' (every link's pseudo-inertia positive definite,
    :mod:`identification.consistent`) or 'lsq'; ``prior_weight``: the URDF as a weighted prior.
    """
    from identification.consistent import apply_fit
    from identification.realize import determined_torques
    from identification.robust import huber_weights

    fit_mode = fit  # the name `fit` is the least squares below

    if list(ds.joint_names) != list(model.joint_names):
        ds = ds.reorder(model.joint_names)
    T = sample_period(ds.time, ds.source)
    if len(ds) < 10:
        raise DataError(f"{ds.source}: {len(ds)} samples are too few for inertial identification")
    QD = joint_velocities(ds, velocity)
    span = ds.position.max(axis=0) - ds.position.min(axis=0)
    moving = span > fixed_tolerance
    fixed = np.median(ds.position, axis=0)
    if not moving.any():
        raise DataError(f"{ds.source}: no joint moves by more than {fixed_tolerance} rad")
    W_static = None
    if static is not None:
        W_static = match_static(ds, static) if isinstance(static, Dataset) else np.asarray(static, float)
        if W_static.shape != ds.wrench.shape:
            raise DataError(f"static pass has {W_static.shape} wrenches for {ds.wrench.shape} samples")
    structure = "dynamic" if W_static is not None else "full"
    space = ParameterSpace.from_model(model, "inertial", offsets and structure == "full")
    if base is None:
        base = find_base_parameters(model, space, structure, moving, fixed)
    if len(ds) * 6 < 3 * base.size:
        raise DataError(f"too few samples: {len(ds)} samples ({6 * len(ds)} equations) for "
                        f"{base.size} base parameters")
    if progress is True:
        progress = _progress_printer("identify inertial")
    if sampling == "sensor" and sensor_bandwidth <= 0:
        raise DataError("sampling 'sensor' needs the sensor's bandwidth (Hz)")
    sigma = raw_noise(ds, noise)
    stream = FilteredStream(model, base, l, d, chunk, sampling, delay, sensor_bandwidth)
    acc = AxisLeastSquares(base.size)
    keep = (residuals or robust) and len(ds) * 6 * base.size * 8 < 4e8
    if robust and not keep:
        raise DataError(f"{ds.source}: the robust fit keeps the filtered data in memory; {len(ds)} samples "
                        "are too many (split the data)")
    kept = []
    for Y, wf in stream(ds.position, QD, ds.wrench, T, W_static, progress):
        acc.add(Y, wf)
        if keep:
            kept.append((Y, wf))
    rss = (lambda x: sum(((wf - Y @ x) ** 2).sum(axis=0) for Y, wf in kept)) if keep else None
    gain = DoubleFilter(l, d, T, sampling, sensor_bandwidth).noise_gain()
    try:
        fit = acc.solve(solver=solver, ridge=ridge, residuals=rss, noise=sigma)
        down = 0
        if robust:
            row_w = [np.ones(len(wf)) for _, wf in kept]
            for _ in range(20):
                scale = sigma * gain if sigma is not None else fit.sigma
                new = [huber_weights(np.abs((wf - Y @ fit.x) / np.maximum(scale, 1e-300)).max(axis=1))
                       for Y, wf in kept]
                if all(np.allclose(a, b, rtol=1e-6) for a, b in zip(new, row_w)):
                    break
                row_w = new
                acc = AxisLeastSquares(base.size)
                for (Y, wf), w in zip(kept, row_w):
                    acc.add(Y, wf, weights=w)
                rss = lambda x: sum((w[:, None] * (wf - Y @ x) ** 2).sum(axis=0) for (Y, wf), w in zip(kept, row_w))
                fit = acc.solve(solver=solver, ridge=ridge, residuals=rss, noise=sigma)
            down = int(sum((w < 0.999).sum() for w in row_w))
    except RankDeficientError as exc:
        raise RankDeficientError(f"{exc}. Moving joints: "
                                 f"{[n for n, m in zip(model.joint_names, moving) if m]}") from None
    inflation = None
    if sigma is not None and keep and not robust:
        fit = noise_covariance(fit, kept, sigma, DoubleFilter(l, d, T, sampling, sensor_bandwidth))
    elif residuals:
        if keep:
            chunks = kept
        else:  # the autocorrelation time from a prefix of the data (a second pass over all is costly)
            m = min(len(ds), RESIDUAL_PREFIX)
            chunks = stream(ds.position[:m], QD[:m], ds.wrench[:m], T,
                            None if W_static is None else W_static[:m])
        res = np.concatenate([wf - Y @ fit.x for Y, wf in chunks])
        inflation = np.array([_autocorr_time(res[:, a]) for a in range(6)])
        fit = acc.solve(solver=solver, ridge=ridge, inflation=inflation, residuals=rss, noise=sigma)
    data = ds.summary()
    data.update({"sample_period": T, "moving_joints": [n for n, m in zip(model.joint_names, moving) if m],
                 "fixed_joints": base.fixed_joints(model.joint_names),
                 "static_pass": None if static is None else (static.source if isinstance(static, Dataset) else "array"),
                 "velocity": {"positions": "central differences of positions", "columns": "data columns"}[velocity]})
    method = {"regressor": "w = G(q) phi - d/dt(H(q, qdot) phi) from the URDF; filtered form "
                           "((w)_l)_d = ((G)_l - l (H - (H)_l))_d phi (eqs 4.19-4.28), no accelerations",
              "structure": structure,
              "gravity_and_offset": "static pass subtracted (eq 4.30)" if structure == "dynamic" else
              ("gravity and offset columns in the regression" if space.offsets else "gravity in the regression, offset assumed zero"),
              "filter": {"l": l, "d": d, "sampling": sampling, "wrench_delay": delay,
                         "sensor_bandwidth": sensor_bandwidth,
                         "discretisation": {"zoh": "exact for period-wise constant wrench (zero-order hold)",
                                            "point": "Tustin",
                                            "sensor": "sensor's first-order filter, then l and d; first-order hold"}[sampling]},
              "solver": {"qr": "weighted least squares (QR), eq 4.34", "svd": "truncated SVD",
                         "ridge": f"ridge {ridge}"}[solver],
              "std": ("the noise through the filters (exact for white sensor noise)" if sigma is not None and keep
                      and not robust else "the noise" if sigma is not None and inflation is None else
                      "residual covariance per axis" + (", inflated by the residual autocorrelation time"
                                                        if inflation is not None else ""))}
    if sigma is not None:
        data["noise"] = axis_dict(sigma)
        data["noise_source"] = "given" if not isinstance(noise, str) else "measured at rest in the data"
        data["filtered_noise"] = axis_dict(sigma * gain)
    if robust:
        method["robust"] = f"{robust}: {down} of {int(acc.rows[0])} filtered samples below full weight"
    rms = np.sqrt(acc.rss(fit.x) / np.maximum(acc.rows, 1))
    result = Identification("inertial", model, base, fit, data, method,
                            {"filtered": axis_dict(rms)}, calibration=calibration)
    if inflation is not None:
        result.data["residual_autocorrelation_samples"] = axis_dict(inflation)
    result.determined = {("torque" if structure == "full" else "motion_torque"): determined_torques(model, base)}
    if realise_links:
        apply_fit(result, fit_mode, prior_weight, rss or acc.rss)
    return result


def raw_noise(ds: Dataset, noise) -> np.ndarray | None:
    """The per-axis noise of one raw wrench sample for ``noise`` (see :func:`identify_inertial`)."""
    from identification.mass import rest_noise

    if noise is None or (isinstance(noise, str) and noise == "residual"):
        return None
    if isinstance(noise, str):
        if noise not in ("rest", "auto"):
            raise ValueError(f"noise must be 'rest', 'auto', 'residual' or six values, got {noise!r}")
        sigma = rest_noise(ds)
        if sigma is None and noise == "rest":
            raise DataError(f"{ds.source}: no stretch with the arm at rest to measure the sensor noise on "
                            "(give the noise per axis, or record a rest before the motion)")
        return sigma
    sigma = np.asarray(noise, float).reshape(-1)
    if sigma.size != 6 or np.any(sigma <= 0) or not np.all(np.isfinite(sigma)):
        raise DataError(f"noise needs six positive values (fx fy fz mx my mz), got {sigma.tolist()}")
    return sigma


def noise_covariance(fit, kept, sigma: np.ndarray, filt: DoubleFilter):
    """``fit`` with the covariance of white raw noise ``sigma`` through the data filters ``filt``:
    A^-1 B A^-1, A = sum_a Y_a^T Y_a / sigma_a^2 (the weights used), B = sum_a (F^T Y_a)^T (F^T Y_a)
    / sigma_a^2 (F lower-triangular Toeplitz, so F^T Y is the time-reversed filtering of Y)."""
    import dataclasses

    from identification.lsq import RANK_COND

    Y = np.concatenate([y for y, _ in kept])  # (N, 6, r)
    A = fit.information
    B = np.zeros_like(A)
    for a in range(6):
        if not fit.rows[a]:
            continue
        Ft = filt.apply_transpose(Y[:, a, :])
        B += Ft.T @ Ft / sigma[a] ** 2
    d = np.sqrt(np.maximum(np.diag(A), 1e-300))
    lam, V = np.linalg.eigh(A / np.outer(d, d))
    keep = lam > lam[-1] / RANK_COND**2
    Ainv = ((V[:, keep] / lam[keep]) @ V[:, keep].T) / np.outer(d, d)
    cov = Ainv @ B @ Ainv
    info = np.linalg.pinv(cov, rcond=1e-14, hermitian=True)
    return dataclasses.replace(fit, cov=cov, std=np.sqrt(np.maximum(np.diag(cov), 0.0)), information=info)


def filtered_prediction(result: Identification, ds: Dataset, static=None, velocity: str = "positions"):
    """(measured ((w)_l)_d, predicted ((Y)_l)_d phi, predicted static part) for a dataset, with the
    identification's filters (for validation on a different trajectory, Fig 4.9)."""
    model, base = result.model, result.base
    if list(ds.joint_names) != list(model.joint_names):
        ds = ds.reorder(model.joint_names)
    T = sample_period(ds.time, ds.source)
    QD = joint_velocities(ds, velocity)
    if base.structure == "dynamic":
        if static is None:
            raise DataError("these parameters were identified with a static pass: validation needs one too")
        static = match_static(ds, static) if isinstance(static, Dataset) else np.asarray(static, float)
    else:
        static = None
    f = result.method["filter"]
    stream = FilteredStream(model, base, f["l"], f["d"], sampling=f.get("sampling", "zoh"),
                            delay=f.get("wrench_delay", 0.0), sensor_bandwidth=f.get("sensor_bandwidth", 0.0))
    meas, pred, stat = [], [], []
    for Y, wf, Ys in stream(ds.position, QD, ds.wrench, T, static, split=True):
        meas.append(wf)
        pred.append(Y @ result.values)
        stat.append(Ys @ result.values)
    return np.concatenate(meas), np.concatenate(pred), np.concatenate(stat)


def validate_inertial(result: Identification, ds: Dataset, static=None, velocity: str = "positions",
                      skip: float = 0.0) -> dict:
    """Predicted vs measured filtered wrench on a (different) trajectory, per axis: RMS error and
    RMS error relative to the RMS of the measured motion-induced wrench. ``skip`` s are left out
    at the start (none needed: the filters start consistently from rest)."""
    meas, pred, stat = filtered_prediction(result, ds, static, velocity)
    k0 = int(round(skip / sample_period(ds.time)))
    time = ds.time[len(ds) - len(meas):]
    motion = meas - stat
    err = (meas - pred)[k0:]
    rms_err = np.sqrt((err**2).mean(axis=0))
    rms_motion = np.sqrt((motion[k0:] ** 2).mean(axis=0))
    return {"source": ds.source, "samples": len(ds),
            "rms_error": axis_dict(rms_err),
            "rms_measured_motion": axis_dict(rms_motion),
            "relative_rms_error": axis_dict(rms_err / np.maximum(rms_motion, 1e-300)),
            "_time": time, "_measured": meas, "_predicted": pred, "_static": stat}
