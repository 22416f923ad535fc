"""The measures of the force experiments, on plain time series (offline runs or DDS recordings).

Every function takes sample times t (s) and a force signal f (N) as arrays; nothing here knows
where they came from, so the DDS experiments (:mod:`experiments.force_catalog`) apply the same
definitions to a bag.

Step response (thesis Figs 3.7-3.9), for a step from f0 to f1 at t_step, run ending at t_end, and a
final window of length ``window`` (default: the last half of the time after the step):
- ``overshoot_pct``: 100·(max f − f1)/(f1 − f0) over t >= t_step (0 if never above f1);
- ``rise_time``: t(first f >= f0 + 0.9 Δ) − t(first f >= f0 + 0.1 Δ), Δ = f1 − f0 (inf if never);
- ``settling_time``: time after t_step from which f stays within ±2 % of Δ about the target f1 until
  the end (inf, not settled, if f is outside that band anywhere in the final window);
- ``steady_state_error_pct``: 100·(mean f over the final window − f1)/Δ (the DC error);
- ``oscillates``: a sustained oscillation in the final window, defined as at least two alternations
  of the error e = f − f1 between the two sides of the ±2 % band (e > +band, then e < −band, then
  e > +band, or the reverse), i.e. at least one full cycle across the target within the window.
  Ringing, bouncing and stick-slip hunting across the target all count; a slow one-sided creep
  does not. ``alternations``, ``peak_to_peak`` and ``std`` of the final window are reported too.

Force resolution (thesis ch. 3.5.2 and Figs 3.15-3.17, 3.22). The force signal is first filtered by
a causal second-order Butterworth low-pass at ``cutoff`` Hz (default 2 Hz; the measurement filter of
Fig 3.22, initialised at the first sample, applied to every signal alike). A ladder experiment holds
the desired force at base, base + s, base, base + s, ... for ``hold`` s each (H holds). For hold k the
steady response m_k is the mean of the filtered force over the second half of the hold and σ_k its
standard deviation there (the noise/ripple band). With increments Δ_k = m_k − m_{k−1} and commanded
increments c_k = ±s (k = 1..H−1):
- tracked within 20 %: RMS_k(Δ_k − c_k) <= 0.2·s;
- distinguishable from the noise: mean_k |Δ_k| >= 2·RMS_k(σ_k) (the step is at least twice the
  band the signal wanders in while it is supposed to hold);
- a size s is *resolved* when both hold; the force resolution is the smallest ladder size s that is
  resolved together with every ladder size in (s, 10 s] (tracked over at least a decade above it, so
  a lucky pass between failures does not count); inf if no size qualifies. A size whose run
  diverged (e.g. the torque loop saturating on a 20 N step: a large-signal stability limit, not a
  resolution) is left out of the decade check and reported next to the resolution; s itself must
  not have diverged.
"""
from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np

BAND = 0.02  # settling / oscillation band, fraction of the step
TRACK_TOL = 0.2  # increments within 20 % (RMS)
DISTINGUISH = 2.0  # |increment| >= 2 sigma
CUTOFF = 2.0  # Hz, measurement filter


def butterworth(f, period: float, cutoff: float = CUTOFF) -> np.ndarray:
    """Causal 2nd-order Butterworth low-pass (bilinear, cut-off ``cutoff`` Hz at sample period
    ``period`` s), started at rest at the first sample's value."""
    from scipy.signal import butter, lfilter, lfilter_zi

    f = np.asarray(f, dtype=float)
    if f.size == 0:
        return f.copy()
    nyquist = 0.5 / period
    if not 0 < cutoff < nyquist:
        raise ValueError(f"cut-off {cutoff} Hz must be in (0, {nyquist}) Hz")
    b, a = butter(2, cutoff, fs=1.0 / period)
    y, _ = lfilter(b, a, f, zi=lfilter_zi(b, a) * f[0])
    return y


def band_alternations(e, band: float) -> int:
    """How many times e switches between e > +band and e < −band."""
    side, count = 0, 0
    for x in np.asarray(e, dtype=float):
        s = 1 if x > band else (-1 if x < -band else 0)
        if s != 0 and s != side:
            if side != 0:
                count += 1
            side = s
    return count


@dataclass(frozen=True)
class StepMetrics:
    """The step-response measures of one force signal (module docstring): target f1 and step Δ (N), overshoot (%),
    rise and settling times (s, inf = never), steady-state error (% of Δ), final-window mean (N), oscillation
    flag, alternations, peak-to-peak and std (N) and the final window (s, s)."""

    target: float
    step: float
    overshoot_pct: float
    rise_time: float
    settling_time: float
    steady_state_error_pct: float
    final_mean: float
    oscillates: bool
    alternations: int
    peak_to_peak: float
    std: float
    window: tuple[float, float]

    def as_dict(self) -> dict:
        """The measures as plain values (non-finite floats as strings, for JSON)."""
        return {k: (v if not isinstance(v, float) or math.isfinite(v) else str(v)) for k, v in asdict(self).items()}


def step_metrics(t, f, f1: float, t_step: float, f0: float = 0.0, window: float | None = None) -> StepMetrics:
    """Step-response measures of force ``f`` (N) at times ``t`` (s) for a step from ``f0`` to ``f1`` at ``t_step``
    (module docstring); ``window``: final window length (s), default the last half of the time after the step."""
    t = np.asarray(t, dtype=float)
    f = np.asarray(f, dtype=float)
    delta = f1 - f0
    if delta == 0:
        raise ValueError("a step needs f1 != f0")
    after = t >= t_step - 1e-12
    ta, fa = t[after], f[after]
    sign = 1.0 if delta > 0 else -1.0
    rel = sign * (fa - f0) / abs(delta)  # 0 at the start, 1 at the target
    overshoot = max(0.0, 100.0 * (float(rel.max()) - 1.0)) if rel.size else math.nan

    def first(level):
        idx = np.flatnonzero(rel >= level)
        return float(ta[idx[0]]) if idx.size else math.inf

    rise = first(0.9) - first(0.1)
    band = BAND * abs(delta)
    t_end = float(t[-1])
    w = 0.5 * (t_end - t_step) if window is None else window
    sel = t >= t_end - w
    outside = np.flatnonzero(np.abs(fa - f1) > band)
    if outside.size == 0:
        settling = 0.0
    elif ta[outside[-1]] >= t_end - w:
        settling = math.inf  # still leaves the band in the final window: not settled
    else:
        settling = float(ta[outside[-1] + 1] - t_step)
    fw = f[sel]
    mean = float(fw.mean())
    alt = band_alternations(fw - f1, band)
    return StepMetrics(f1, delta, overshoot, rise, settling, 100.0 * (mean - f1) / abs(delta), mean, alt >= 2, alt,
                       float(np.ptp(fw)), float(fw.std()), (t_end - w, t_end))


@dataclass(frozen=True)
class LadderResult:
    """The resolution measure of one ladder (module docstring): per hold the commanded level, mean m_k and std σ_k of
    the filtered force (N); the increments Δ_k and commanded c_k (N); the tracking error in % of the size and
    mean|Δ|/RMS(σ), and the two verdicts."""

    size: float
    levels: list[float]  # commanded level of every hold
    means: list[float]  # m_k
    stds: list[float]  # sigma_k
    increments: list[float]  # Δ_k
    commanded: list[float]  # c_k
    tracking_rms_pct: float  # 100·RMS(Δ − c)/s
    distinguish_ratio: float  # mean|Δ| / RMS(σ)
    tracked: bool
    distinguishable: bool

    @property
    def resolved(self) -> bool:
        """Tracked within 20 % and distinguishable from the noise: the size is resolved."""
        return self.tracked and self.distinguishable

    def as_dict(self) -> dict:
        """The result as plain values with ``resolved`` (non-finite floats as strings)."""
        d = asdict(self)
        d["resolved"] = self.resolved
        return {k: (v if not isinstance(v, float) or math.isfinite(v) else str(v)) for k, v in d.items()}


def ladder_result(t, f, windows, size: float, period: float | None = None, cutoff: float | None = CUTOFF,
                  ) -> LadderResult:
    """The resolution measure of one ladder run. ``windows``: (t_begin, t_end, level) per hold;
    ``cutoff`` None skips the filter (already filtered)."""
    t = np.asarray(t, dtype=float)
    f = np.asarray(f, dtype=float)
    if cutoff is not None:
        period = float(np.median(np.diff(t))) if period is None else period
        f = butterworth(f, period, cutoff)
    means, stds, levels = [], [], []
    for a, b, level in windows:
        sel = (t >= a + 0.5 * (b - a)) & (t < b)
        if not sel.any():
            raise ValueError(f"no samples in hold window [{a}, {b}) s")
        means.append(float(f[sel].mean()))
        stds.append(float(f[sel].std()))
        levels.append(float(level))
    inc = np.diff(means)
    cmd = np.diff(levels)
    s = abs(size)
    track = float(np.sqrt(np.mean((inc - cmd) ** 2))) / s
    noise = float(np.sqrt(np.mean(np.square(stds))))
    ratio = float(np.mean(np.abs(inc))) / noise if noise > 0 else math.inf
    return LadderResult(float(size), levels, means, stds, inc.tolist(), cmd.tolist(), 100.0 * track, ratio,
                        track <= TRACK_TOL, ratio >= DISTINGUISH)


def resolution(results) -> float:
    """Smallest size resolved together with every ladder size in (s, 10 s] (module docstring).

    ``results``: LadderResult or (size, LadderResult | None) pairs (None = the run diverged)."""
    pairs = [(r.size, r) if isinstance(r, LadderResult) else (float(r[0]), r[1]) for r in results]
    ok = {size: r.resolved for size, r in pairs if r is not None}  # diverged sizes left out
    for size in sorted(ok):
        if ok[size] and all(ok[s] for s in ok if size < s <= 10.0 * size * (1 + 1e-9)):
            return size
    return math.inf
