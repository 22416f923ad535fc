"""Joint velocities and accelerations from sampled joint positions (for the ``dynamic`` mode, eq 2.8).

Differentiating encoder positions amplifies their quantisation (a 1e-4 rad count over an 8 ms period
is 0.013 rad/s of velocity and 1.6 rad/s² of acceleration), so both derivatives come from a causal
filter. Two are offered (all per joint, vectorised over the joints, sample times may be irregular):

``svf`` (default) -- second-order state-variable filter (a filtered differentiator):
    x1' = x2,  x2' = wn² (q - x1) - 2 zeta wn x2,   wn = 2 pi cutoff,
    i.e. x1 = H(s) q with H(s) = wn² / (s² + 2 zeta wn s + wn²) (unit DC gain). The outputs are the
    derivatives of the filtered position: v = x2 = s H(s) q and a = x2' = s² H(s) q. It is
    discretised exactly (matrix exponential of the filter augmented with the input's value, slope
    and curvature) for a position that follows, over each step, the parabola through the last three
    samples (a second-order hold; a zero-order hold would add half a sample of delay, a first-order
    hold a (wn dt)²/12 gain error on the acceleration: 2 % at 10 Hz and 8 ms). A constant
    acceleration is reproduced exactly in steady state (the velocity then lags the ramp by
    2 zeta / wn); for a sinusoid of frequency w << wn the derivatives lag by about 2 zeta / wn
    (10 Hz, zeta = 1: 32 ms) and the quantisation noise on the acceleration is attenuated by the
    second-order roll-off above ``cutoff``.

``savgol`` -- causal (one-sided) Savitzky-Golay differentiator: a least-squares polynomial of degree
    ``order`` through the last ``window`` samples (at their actual times), differentiated at the newest
    sample. No lag for polynomial motion of degree <= order, but a larger noise gain than ``svf``.

Both start at rest (v = a = 0) on the first sample, and restart there after a gap longer than
``max_gap`` seconds or when time does not advance (the caller resets on a clock jump backwards).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.linalg import expm

METHODS = ("svf", "savgol")


@dataclass(frozen=True)
class FilterConfig:
    """Settings of the differentiator (see the module docstring)."""

    method: str = "svf"
    cutoff: float = 10.0  # Hz, svf natural frequency wn / 2 pi
    damping: float = 1.0  # svf damping ratio zeta (1 = critically damped, no overshoot)
    window: int = 15  # savgol: samples in the fit
    order: int = 2  # savgol: polynomial degree (>= 2 for an acceleration)
    max_gap: float = 0.1  # s: a longer gap between samples restarts the filter at rest

    def validate(self) -> None:
        """Raise ValueError with the reason if a setting is out of range."""
        if self.method not in METHODS:
            raise ValueError(f"filter method '{self.method}' is not one of {list(METHODS)}")
        if not (self.cutoff > 0 and np.isfinite(self.cutoff)):
            raise ValueError(f"filter cutoff must be > 0 Hz, got {self.cutoff}")
        if not (self.damping > 0 and np.isfinite(self.damping)):
            raise ValueError(f"filter damping must be > 0, got {self.damping}")
        if self.order < 2:
            raise ValueError(f"savgol order must be >= 2 to give an acceleration, got {self.order}")
        if self.window < self.order + 1:
            raise ValueError(f"savgol window ({self.window} samples) must exceed the order ({self.order})")
        if not self.max_gap > 0:
            raise ValueError(f"filter max_gap must be > 0 s, got {self.max_gap}")


def svf_matrices(config: FilterConfig, key: int) -> tuple[np.ndarray, np.ndarray]:
    """Phi (2, 2) and Gamma (2, 3) of the ``svf`` filter discretised exactly over a step of ``key`` ns:
    x_k = Phi x_{k-1} + Gamma (u, slope, curvature) of the input's parabola over the step.

    The step is keyed in integer nanoseconds so that equal steps share their matrices (a cache key).
    """
    wn = 2.0 * np.pi * config.cutoff
    zeta = config.damping
    # state (x1, x2, u, du, ddu): x1' = x2, x2' = wn² (u - x1) - 2 zeta wn x2, u' = du, du' = ddu
    M = np.zeros((5, 5))
    M[0, 1] = 1.0
    M[1, 0], M[1, 1], M[1, 2] = -wn * wn, -2.0 * zeta * wn, wn * wn
    M[2, 3] = 1.0
    M[3, 4] = 1.0
    E = expm(M * (key * 1e-9))
    return E[:2, :2].copy(), E[:2, 2:].copy()


class Differentiator:
    """Causal velocity/acceleration estimates from positions: ``update(t, q) -> (v, a)``.

    The same filter over a whole run at once (offline, vectorised): :func:`svf_run`.
    """

    def __init__(self, config: FilterConfig, n: int):
        config.validate()
        self.config = config
        self.n = n
        self._cache: dict[int, tuple[np.ndarray, np.ndarray, np.ndarray]] = {}
        self.reset()

    def reset(self) -> None:
        """Forget the history: the next sample starts the filter at rest."""
        self._t: float | None = None
        self._x = np.zeros((2, self.n))  # svf state: filtered position, velocity
        self._u: np.ndarray | None = None
        self._u_prev: np.ndarray | None = None
        self._dt_prev = 0.0
        self._hist_t: list[float] = []
        self._hist_q: list[np.ndarray] = []
        self.velocity = np.zeros(self.n)
        self.acceleration = np.zeros(self.n)

    @property
    def position(self) -> np.ndarray:
        """The ``svf``'s filtered position x1 = H(s) q (n,), whose derivatives are the velocity and
        acceleration (``savgol``: the newest sample)."""
        if self.config.method == "svf":
            return self._x[0].copy()
        return self._hist_q[-1].copy() if self._hist_q else np.zeros(self.n)

    def update(self, t: float, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Velocity (rad/s) and acceleration (rad/s²), (n,) each, after the sample q (rad) at time t (s)."""
        q = np.asarray(q, dtype=float)
        dt = None if self._t is None else t - self._t
        if dt is None or dt <= 0.0 or dt > self.config.max_gap:
            self.reset()
            self._start(t, q)
        elif self.config.method == "svf":
            self._svf(dt, q)
        else:
            self._savgol(t, q)
        self._t = t
        return self.velocity, self.acceleration

    # ------------------------------------------------------------------ methods
    def _start(self, t: float, q: np.ndarray) -> None:
        self._x = np.vstack([q, np.zeros(self.n)])
        self._u = q.copy()
        self._hist_t = [t]
        self._hist_q = [q.copy()]
        self.velocity = np.zeros(self.n)
        self.acceleration = np.zeros(self.n)

    def _svf_matrices(self, dt: float):
        key = int(round(dt * 1e9))
        if key not in self._cache:
            if len(self._cache) > 64:
                self._cache.clear()
            self._cache[key] = svf_matrices(self.config, key)
        return self._cache[key]

    def _svf(self, dt: float, q: np.ndarray) -> None:
        phi, gamma = self._svf_matrices(dt)
        chord = (q - self._u) / dt
        if self._u_prev is None:
            curvature = np.zeros(self.n)
        else:  # the parabola through (t - dt - h1, u_prev), (t - dt, u), (t, q)
            h1 = self._dt_prev
            curvature = 2.0 * (chord - (self._u - self._u_prev) / h1) / (h1 + dt)
        slope = chord - 0.5 * curvature * dt  # at the start of the step
        self._x = phi @ self._x + gamma @ np.vstack([self._u, slope, curvature])
        self._u_prev, self._dt_prev = self._u, dt
        self._u = q.copy()
        wn = 2.0 * np.pi * self.config.cutoff
        self.velocity = self._x[1].copy()
        self.acceleration = wn * wn * (q - self._x[0]) - 2.0 * self.config.damping * wn * self._x[1]

    def _savgol(self, t: float, q: np.ndarray) -> None:
        self._hist_t.append(t)
        self._hist_q.append(q.copy())
        if len(self._hist_t) > self.config.window:
            del self._hist_t[0], self._hist_q[0]
        m = len(self._hist_t)
        degree = min(self.config.order, m - 1)
        tau = np.asarray(self._hist_t) - t
        V = np.vander(tau, degree + 1, increasing=True)
        coef = np.linalg.lstsq(V, np.asarray(self._hist_q), rcond=None)[0]
        self.velocity = coef[1].copy()
        self.acceleration = 2.0 * coef[2] if degree >= 2 else np.zeros(self.n)


# ------------------------------------------------------------------ the svf over a whole run
def _affine_scan(P: list, b0: np.ndarray, b1: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """x_k = Phi_k x_{k-1} + b_k from x_{-1} = 0: Phi as its four entries P = [p00, p01, p10, p11]
    (N,) each, b and x as their two rows (n, N) each, sample last.

    Blocked: sqrt(N) blocks are scanned side by side from a zero state (with the running products of
    Phi), then each block's carry-in (its predecessor's last state) is propagated in order and added
    through those products: about 2 sqrt(N) small vectorised steps, and within a block the same
    sequence of operations as the filter itself.
    """
    n, N = b0.shape
    L = max(1, int(np.ceil(np.sqrt(N))))
    B = -(-N // L)
    pad = B * L - N
    if pad:  # identity steps with no input
        P = [np.concatenate([p, np.full(pad, 1.0 if k in (0, 3) else 0.0)]) for k, p in enumerate(P)]
        b0, b1 = (np.concatenate([b, np.zeros((n, pad))], axis=1) for b in (b0, b1))
    # position in the block first: (L, B) and (L, n, B), each step a contiguous slab
    p00, p01, p10, p11 = (np.ascontiguousarray(p.reshape(B, L).T) for p in P)  # -> running products
    y0, y1 = (np.ascontiguousarray(b.reshape(n, B, L).transpose(2, 0, 1)) for b in (b0, b1))
    for i in range(1, L):
        a00, a01, a10, a11 = p00[i], p01[i], p10[i], p11[i]
        u0, u1 = y0[i - 1], y1[i - 1]
        y0[i] += a00 * u0 + a01 * u1
        y1[i] += a10 * u0 + a11 * u1
        c00, c01, c10, c11 = p00[i - 1], p01[i - 1], p10[i - 1], p11[i - 1]
        p00[i], p01[i] = a00 * c00 + a01 * c10, a00 * c01 + a01 * c11
        p10[i], p11[i] = a10 * c00 + a11 * c10, a10 * c01 + a11 * c11
    c0, c1 = np.zeros((n, B)), np.zeros((n, B))  # the state before each block
    e00, e01, e10, e11 = p00[-1], p01[-1], p10[-1], p11[-1]
    z0, z1 = y0[-1], y1[-1]
    for k in range(1, B):
        e = k - 1
        c0[:, k] = e00[e] * c0[:, e] + e01[e] * c1[:, e] + z0[:, e]
        c1[:, k] = e10[e] * c0[:, e] + e11[e] * c1[:, e] + z1[:, e]
    x0 = y0 + p00[:, None, :] * c0 + p01[:, None, :] * c1
    x1 = y1 + p10[:, None, :] * c0 + p11[:, None, :] * c1
    return (x.transpose(1, 2, 0).reshape(n, B * L)[:, :N] for x in (x0, x1))


def svf_run(config: FilterConfig, t: np.ndarray, Qt: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Velocities and accelerations (n, N) of a fresh ``svf`` :class:`Differentiator` fed the columns
    of Qt (n, N) rad at the times t (N,) s in order, all steps at once (sample index last).

    Each step of the filter is the linear recurrence x_k = Phi_k x_{k-1} + b_k (the exact
    discretisation, :func:`svf_matrices`; the second-order-hold inputs b_k are computed for all
    samples at once; a restart after a gap is Phi_k = 0), evaluated by a blocked scan. Equal to the
    per-sample filter to rounding. Inputs are trusted (checked by the caller).
    """
    n, N = Qt.shape
    dt = np.diff(t)
    restart = np.ones(N, dtype=bool)
    restart[1:] = (dt <= 0.0) | (dt > config.max_gap)
    ri = np.flatnonzero(restart)  # usually just [0]: integer columns are cheaper than a mask
    P = [np.zeros(N) for _ in range(4)]
    b0, b1 = np.empty((n, N)), np.empty((n, N))
    if N > 1:  # column k - 1 of the step arrays is step k
        ok = ~restart[1:]
        h = np.where(ok, dt, 1.0)  # restart steps get a harmless step (overwritten below)
        u = Qt[:, :-1]
        chord = (Qt[:, 1:] - u) / h
        curvature = np.empty_like(chord)
        curvature[:, 0] = 0.0
        # the parabola through the last three samples, unless the previous sample was a restart
        curvature[:, 1:] = 2.0 * (chord[:, 1:] - chord[:, :-1]) / (h[:-1] + h[1:])
        curvature[:, ri[ri < N - 1]] = 0.0
        slope = chord - 0.5 * curvature * h
        keys = np.rint(h * 1e9).astype(np.int64)  # the filter's matrix cache key (ns)
        uniq, inverse = np.unique(keys[ok], return_inverse=True) if ok.any() else (keys[:1], None)
        mats = [svf_matrices(config, int(key)) for key in uniq]
        if len(uniq) == 1:
            phi, g = mats[0]
        else:
            index = np.zeros(N - 1, dtype=np.int64)
            index[ok] = inverse
            phi = np.array([m[0] for m in mats])[index].transpose(1, 2, 0)  # (2, 2, N - 1)
            g = np.array([m[1] for m in mats])[index].transpose(1, 2, 0)  # (2, 3, N - 1)
        for k, (a, c) in enumerate(((0, 0), (0, 1), (1, 0), (1, 1))):
            P[k][1:] = phi[a, c]
        b0[:, 1:] = g[0, 0] * u + g[0, 1] * slope + g[0, 2] * curvature
        b1[:, 1:] = g[1, 0] * u + g[1, 1] * slope + g[1, 2] * curvature
    # a restart: x = (q, 0), whatever came before
    for p in P:
        p[ri] = 0.0
    b0[:, ri] = Qt[:, ri]
    b1[:, ri] = 0.0
    x0, x1 = _affine_scan(P, b0, b1)
    wn = 2.0 * np.pi * config.cutoff
    V = np.ascontiguousarray(x1)
    Acc = wn * wn * (Qt - x0) - 2.0 * config.damping * wn * x1
    V[:, ri] = 0.0
    Acc[:, ri] = 0.0
    return V, Acc
