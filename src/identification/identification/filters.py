"""The low-pass filter (.)_l = L^-1[ l/(s+l) L[.] ] of thesis eq 4.20, discretised, with state,
and the double filtering of eqs 4.25-4.27 applied consistently to the wrench and the regressor.

In continuous time (dh/dt)_l = l (h - (h)_l) (eq 4.23): the filtered derivative of the momentum
needs no acceleration. In discrete time two sampling models are offered:

- ``zoh`` (default): the wrench sample ending period k is the wrench over that period, which is
  what a digitally controlled arm gives (torque held by the D/A converter for the period, the sensor
  read before the next command; the acceleration jumps at every command update). The dynamic part
  is then exactly the period mean of dh/dt = (h_k - h_{k-1}) / T, and the filter is the exact
  discretisation for period-wise constant inputs (y_k = a y_{k-1} + (1 - a) u_k, a = exp(-l T)).
  The static part G(q) phi (gravity, offsets) is a point sample at the sample's positions. The first
  sample only initialises the state (no assumption about the motion before it).
- ``point``: samples of a smooth wrench; Tustin filters, for which l (h - (h)_l) is exactly the
  filtered Tustin derivative. The momentum is taken relative to its first sample and the filters
  start at rest, which is exact when the data start at rest.
- ``sensor``: the sensor (or its amplifier) low-passes the wrench with a known first-order filter
  of bandwidth ``sensor_bandwidth`` (Hz, w_s = 2 pi f) before it is sampled: the readings are
  (w)_s. Then eq 4.23 with the sensor's own filter as the first one, (dh/dt)_s = w_s (h - (h)_s),
  needs only samples of h, which is smooth (its derivative jumps, h does not), so the filters are
  discretised for inputs linear between samples (first-order hold, exact for such inputs). The l
  and d filters follow on both sides. This also handles what the other two cannot: a wrench that
  jumps inside a sample period (e.g. when Coulomb friction reverses at a velocity reversal).
"""
from __future__ import annotations

import numpy as np
from scipy.signal import lfilter

SAMPLING = ("zoh", "point", "sensor")


def tustin_coefficients(bandwidth: float, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """(b, a) of l/(s+l) at sample period dt (bilinear transform)."""
    if bandwidth <= 0 or dt <= 0:
        raise ValueError(f"filter bandwidth and period must be > 0, got {bandwidth}, {dt}")
    k = bandwidth * dt / 2.0
    b = np.array([k, k]) / (1.0 + k)
    a = np.array([1.0, -(1.0 - k) / (1.0 + k)])
    return b, a


def foh_coefficients(bandwidth: float, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """(b, a) of l/(s+l) for inputs linear between samples (first-order hold, exact for them)."""
    if bandwidth <= 0 or dt <= 0:
        raise ValueError(f"filter bandwidth and period must be > 0, got {bandwidth}, {dt}")
    x = bandwidth * dt
    a = np.exp(-x)
    em1 = -np.expm1(-x)  # 1 - a, accurate for small x
    b0 = 1.0 - em1 / x
    b1 = em1 / x - a
    return np.array([b0, b1]), np.array([1.0, -a])


def zoh_coefficients(bandwidth: float, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """(b, a) of l/(s+l) for inputs constant over each period (exact at the period ends)."""
    if bandwidth <= 0 or dt <= 0:
        raise ValueError(f"filter bandwidth and period must be > 0, got {bandwidth}, {dt}")
    a = np.exp(-bandwidth * dt)
    return np.array([1.0 - a]), np.array([1.0, -a])


class LowPass:
    """First-order low pass l/(s+l) along axis 0 of arrays of any trailing shape, stateful."""

    def __init__(self, bandwidth: float, dt: float, sampling: str = "zoh"):
        if sampling not in SAMPLING:
            raise ValueError(f"sampling must be one of {SAMPLING}, got {sampling!r}")
        self.bandwidth = float(bandwidth)
        coef = {"zoh": zoh_coefficients, "point": tustin_coefficients, "sensor": foh_coefficients}[sampling]
        self.b, self.a = coef(bandwidth, dt)
        self.zi = None

    def __call__(self, x: np.ndarray) -> np.ndarray:
        x = np.asarray(x, float)
        shape = x.shape
        if shape[0] == 0:
            return x
        flat = x.reshape(shape[0], -1)
        if self.zi is None:
            self.zi = np.zeros((max(len(self.a), len(self.b)) - 1, flat.shape[1]))
        y, self.zi = lfilter(self.b, self.a, flat, axis=0, zi=self.zi)
        return y.reshape(shape)


class DoubleFilter:
    """((.)_l)_d for the wrench and for the regressor of w = G phi - dh/dt, chunk by chunk.

    ``regressor(G, H)``: G (m, 6, r) or None (gravity and offset removed beforehand, eq 4.30),
    H (m, 6, r) the momentum regressor at the same samples; returns the filtered regressor
    (general form of eq 4.26). ``data(w)`` returns ((w)_l)_d. In 'zoh' sampling the very first
    sample of the stream is consumed as initial state by both (outputs are one row shorter).
    """

    def __init__(self, l: float, d: float, dt: float, sampling: str = "zoh", sensor_bandwidth: float = 0.0):
        self.l, self.d, self.dt, self.sampling = float(l), float(d), float(dt), sampling
        if sampling == "sensor" and sensor_bandwidth <= 0:
            raise ValueError("sampling 'sensor' needs the sensor's bandwidth (Hz)")
        self.ws = 2 * np.pi * float(sensor_bandwidth)
        self._fl_reg, self._fd_reg = LowPass(l, dt, sampling), LowPass(d, dt, sampling)
        self._fl_dat, self._fd_dat = LowPass(l, dt, sampling), LowPass(d, dt, sampling)
        self._fs_reg = LowPass(self.ws, dt, "sensor") if sampling == "sensor" else None
        self._fs_static = LowPass(self.ws, dt, "sensor") if sampling == "sensor" else None
        self._h_ref = None  # zoh: previous sample's H; point, sensor: the first sample's H
        self._g0 = None
        self._first_data = True

    def static(self, w_static: np.ndarray) -> np.ndarray:
        """A static-pass wrench as the sensor would read it along the motion ((.)_s in 'sensor')."""
        if self.sampling != "sensor":
            return np.asarray(w_static, float)
        if self._fs_static.zi is None:  # start settled at the first static value
            self._fs_static.zi = _settled_state(self._fs_static, np.asarray(w_static, float)[:1])
        return self._fs_static(w_static)

    def regressor(self, G: np.ndarray | None, H: np.ndarray) -> np.ndarray:
        """The filtered regressor ((G)_l - l (H~ - (H~)_l))_d of the next chunk (eq 4.26, per sampling model)."""
        H = np.asarray(H, float)
        l = self.l
        if self.sampling == "sensor":
            if self._h_ref is None:
                self._h_ref = H[0].copy()
            Ht = H - self._h_ref
            ws = self.ws
            inner = ws * Ht if G is None else G + ws * Ht
            if self._fs_reg.zi is None:  # the sensor's filter settled at the first sample
                self._fs_reg.zi = _settled_state(self._fs_reg, inner[:1])
            first = self._fs_reg(inner) - ws * Ht
            return self._fd_reg(self._fl_reg(first))
        if self.sampling == "point":
            if self._h_ref is None:
                self._h_ref = H[0].copy()
            Ht = H - self._h_ref
            inner = l * Ht if G is None else G + l * Ht
            return self._fd_reg(self._fl_reg(inner) - l * Ht)
        if self._h_ref is None:
            self._h_ref = H[0].copy()
            H = H[1:]
            G = None if G is None else G[1:]
        prev = np.concatenate([self._h_ref[None], H[:-1]]) if len(H) else H
        if len(H):
            self._h_ref = H[-1].copy()
        dh = (H - prev) / self.dt
        inner = -dh if G is None else G - dh
        return self._fd_reg(self._fl_reg(inner))

    def data(self, w: np.ndarray) -> np.ndarray:
        """((w)_l)_d of the next chunk of wrench samples (zoh: the first sample is the initial state)."""
        w = np.asarray(w, float)
        if self.sampling == "zoh" and self._first_data:
            self._first_data = False
            w = w[1:]
        return self._fd_dat(self._fl_dat(w))

    def apply_transpose(self, Y: np.ndarray) -> np.ndarray:
        """F^T Y for the data filter F = d-filter after l-filter from rest (a lower-triangular
        Toeplitz matrix): the time-reversed filtering of Y (N, ...) with fresh filters."""
        fl, fd = LowPass(self.l, self.dt, self.sampling), LowPass(self.d, self.dt, self.sampling)
        return fd(fl(np.asarray(Y, float)[::-1]))[::-1]

    def noise_gain(self, samples: int | None = None) -> float:
        """RMS gain of the data filters for white noise, sqrt(sum of the squared impulse response)."""
        n = samples or int(20.0 / (min(self.l, self.d) * self.dt)) + 10
        impulse = np.zeros(n)
        impulse[0] = 1.0
        fl, fd = LowPass(self.l, self.dt, self.sampling), LowPass(self.d, self.dt, self.sampling)
        return float(np.sqrt((fd(fl(impulse)) ** 2).sum()))


def _settled_state(f: LowPass, x0: np.ndarray) -> np.ndarray:
    """lfilter state of a first-order filter whose output has settled at the input x0."""
    x0 = np.asarray(x0, float).reshape(1, -1)
    # direct form II transposed, y = x0 constant: z = y - b0 x = x0 (1 - b0)
    return x0 * (1.0 - f.b[0])
