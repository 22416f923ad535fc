"""The outer position loop shared by every controller of a comparison (the same Kp, Kd for all, so a
comparison measures what each controller adds to it), no ROS.

Rule (documented, automatic, no hand-picking):

    J_eff = M_ii(q0) + J_rotor,i          (link inertia about the joint at the start configuration
                                            plus the reflected rotor inertia)
    Kp = J_eff·ω²,  Kd = 2ζ·J_eff·ω,  ζ = 0.7

and ω is the largest natural frequency for which the loop keeps classic stability margins,
phase margin >= 30 deg AND gain margin >= 2 (6 dB), on the frictionless discrete-time model of what
limits gains in the simulator and on hardware:

    L(z) = [Kp + Kd (1 − z⁻¹)/T] · z^(−d) · G_lag(z) · T²(z + 1) / (2 J_eff (z − 1)²)

i.e. a double integrator 1/(J_eff s²) behind a zero-order hold at the control period T, the
computation delay of d periods (``command_delay``), the velocity taken as the backward difference of
the sampled position (what the controller sees), and for a hydraulic joint the servo valve's first-order
lag τ_v (G_lag(z) = (1 − a)/(z − a), a = e^(−T/τ_v); an approximation, the dead band is ignored).
Friction is left out on purpose: the torque loop removes it, so the shared outer loop must be stable
without it. ω therefore follows from the sample rate and the delay alone; for the PUMA joint 1 at
T = 8 ms with d = 1 it is about 25 rad/s (4 Hz), the phase margin being the binding constraint.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class OuterLoopRule:
    """The documented rule: damping ratio ζ and the stability margins (phase margin in deg, gain margin as a ratio)
    the largest ω must keep."""

    zeta: float = 0.7
    phase_margin_deg: float = 30.0
    gain_margin: float = 2.0


@dataclass(frozen=True)
class OuterLoop:
    """The designed outer loop of one joint: Kp = J_eff·ω², Kd = 2ζ·J_eff·ω, with the margins and the gain-crossover
    frequency the loop actually has."""

    kp: float  # N·m/rad
    kd: float  # N·m·s/rad
    omega: float  # rad/s
    inertia: float  # kg·m², J_eff
    phase_margin_deg: float
    gain_margin: float
    crossover: float  # rad/s


def open_loop(inertia: float, kp: float, kd: float, period: float, delay: int, lag: float,
              w: np.ndarray) -> np.ndarray:
    """L(e^{jωT}) of the discrete PD loop (see the module docstring) at frequencies ``w`` (rad/s)."""
    z = np.exp(1j * w * period)
    plant = period**2 * (z + 1) / (2 * inertia * (z - 1) ** 2)
    ctrl = kp + kd * (1 - 1 / z) / period
    L = ctrl * plant * z ** (-delay)
    if lag > 0:
        a = math.exp(-period / lag)
        L = L * (1 - a) / (z - a)
    return L


def margins(inertia: float, kp: float, kd: float, period: float, delay: int = 1, lag: float = 0.0
            ) -> tuple[float, float, float]:
    """Phase margin (deg), gain margin (ratio) and gain-crossover frequency (rad/s), on a log grid up
    to the Nyquist frequency, crossings refined by bisection."""
    nyquist = math.pi / period

    def L(w):
        return open_loop(inertia, kp, kd, period, delay, lag, np.atleast_1d(w))

    w = np.logspace(-4, math.log10(nyquist), 4000)
    Lw = L(w)
    mag = np.abs(Lw)
    phase = np.unwrap(np.angle(Lw))
    phase = phase - 2 * np.pi * np.round(phase[0] / (2 * np.pi) + 0.5)  # start just above -pi

    def phase_at(x, k):  # unwrapped phase near grid point k
        return float(phase[k] + np.angle(L(x)[0] / Lw[k]))

    def refine(lo, hi, f):
        for _ in range(50):
            mid = math.sqrt(lo * hi)
            lo, hi = (mid, hi) if f(mid) else (lo, mid)
        return lo

    cross = np.flatnonzero((mag[:-1] >= 1) & (mag[1:] < 1))
    if cross.size == 0:
        return math.inf, math.inf, 0.0
    i = cross[-1]
    wc = refine(w[i], w[i + 1], lambda x: abs(L(x)[0]) >= 1)
    pm = math.degrees(phase_at(wc, i) + math.pi)
    top = int(np.argmax(phase))
    below = np.flatnonzero((phase[:-1] > -np.pi) & (phase[1:] <= -np.pi) & (np.arange(w.size - 1) >= top))
    if below.size == 0:
        return pm, math.inf, wc
    k = below[0]
    w180 = refine(w[k], w[k + 1], lambda x: phase_at(x, k) > -math.pi)
    return pm, 1.0 / abs(L(w180)[0]), wc


def design(inertia: float, period: float, delay: int = 1, lag: float = 0.0,
           rule: OuterLoopRule = OuterLoopRule()) -> OuterLoop:
    """The outer loop of the rule: the largest ω (bisection) meeting both margins."""
    if not (inertia > 0 and math.isfinite(inertia)):
        raise ValueError(f"effective inertia must be > 0, got {inertia}")

    def ok(omega):
        pm, gm, _ = margins(inertia, inertia * omega**2, 2 * rule.zeta * inertia * omega, period, delay, lag)
        return pm >= rule.phase_margin_deg and gm >= rule.gain_margin

    lo, hi = 1e-3, math.pi / period
    if not ok(lo):
        raise ValueError("no outer-loop bandwidth meets the margins")
    for _ in range(40):
        mid = math.sqrt(lo * hi)
        lo, hi = (mid, hi) if ok(mid) else (lo, mid)
    omega = lo
    kp, kd = inertia * omega**2, 2 * rule.zeta * inertia * omega
    pm, gm, wc = margins(inertia, kp, kd, period, delay, lag)
    return OuterLoop(kp, kd, omega, inertia, pm, gm, wc)


def effective_inertia(model, q0, joint: int) -> float:
    """J_eff = M_ii(q0) + reflected rotor inertia (kg·m²)."""
    return float(model.mass_matrix(q0)[joint, joint] + model.joints[joint].rotor_inertia)
