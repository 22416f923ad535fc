"""The experiment measures (force_measures.py) on synthetic signals with known answers."""
import math

import numpy as np
import pytest

from experiments.force_measures import (band_alternations, butterworth, ladder_result, resolution,
                                              step_metrics)

T = 0.008


def test_first_order_step():
    tau = 0.7
    t = np.arange(0, 20, T)
    f = np.where(t >= 0.1, 10 * (1 - np.exp(-(t - 0.1) / tau)), 0.0)
    m = step_metrics(t, f, 10.0, 0.1)
    assert m.overshoot_pct == 0.0
    assert m.rise_time == pytest.approx(tau * math.log(9), abs=2 * T)  # 10-90 % of a first-order lag
    assert m.settling_time == pytest.approx(-tau * math.log(0.02), abs=2 * T)
    assert abs(m.steady_state_error_pct) < 1e-4
    assert not m.oscillates


def test_second_order_overshoot_and_oscillation():
    t = np.arange(0, 20, T)
    zeta, wn = 0.2, 10.0
    wd = wn * math.sqrt(1 - zeta**2)
    s = t - 0.1
    y = 1 - np.exp(-zeta * wn * s) * (np.cos(wd * s) + zeta / math.sqrt(1 - zeta**2) * np.sin(wd * s))
    f = np.where(t >= 0.1, 10 * y, 0.0)
    m = step_metrics(t, f, 10.0, 0.1)
    assert m.overshoot_pct == pytest.approx(100 * math.exp(-zeta * math.pi / math.sqrt(1 - zeta**2)), rel=1e-2)
    assert not m.oscillates  # decayed long before the final window
    # a sustained oscillation: the same plus a 0.5 N ringing that never decays
    m2 = step_metrics(t, f + 0.5 * np.sin(2 * np.pi * 2.0 * t), 10.0, 0.1)
    assert m2.oscillates and m2.alternations > 10
    assert m2.settling_time == math.inf


def test_one_sided_creep_is_not_an_oscillation_and_ss_error():
    t = np.arange(0, 20, T)
    f = np.where(t >= 0.1, 9.5 + 0.01 * t, 0.0)  # creeps up, stays below the band
    m = step_metrics(t, f, 10.0, 0.1)
    assert not m.oscillates
    assert m.steady_state_error_pct == pytest.approx(100 * (9.5 + 0.01 * 15 - 10) / 10, abs=0.1)
    assert m.settling_time == math.inf


def test_band_alternations():
    assert band_alternations([0, 1, 1, -1, 0, 1, -1], 0.5) == 3
    assert band_alternations([0.1, -0.1, 0.2], 0.5) == 0


def test_butterworth_dc_gain_and_cutoff():
    t = np.arange(0, 30, T)
    np.testing.assert_allclose(butterworth(np.full(t.size, 3.0), T)[-10:], 3.0)
    fc = 2.0
    y = butterworth(np.sin(2 * np.pi * fc * t), T, fc)
    amp = np.abs(y[t > 10]).max()
    assert amp == pytest.approx(1 / math.sqrt(2), rel=0.03)  # -3 dB at the cut-off (bilinear)
    noise = np.random.default_rng(0).standard_normal(t.size)
    assert butterworth(noise, T, fc).std() < 0.25  # white noise, 62.5 Hz Nyquist


def ladder(size, holds=8, hold=3.0, base=5.0, noise=0.0, shortfall=0.0, seed=0):
    t = np.arange(0, 3.0 + holds * hold, T)
    windows = [(3.0 + k * hold, 3.0 + (k + 1) * hold, base + (size if k % 2 else 0.0)) for k in range(holds)]
    f = np.full(t.size, base)
    for a, b, level in windows:
        sel = (t >= a) & (t < b)
        f[sel] = base + (level - base) * (1 - shortfall)
    f = f + noise * np.random.default_rng(seed).standard_normal(t.size)
    return t, f, windows


def test_ladder_perfect_tracking_is_resolved():
    t, f, w = ladder(0.1)
    r = ladder_result(t, f, w, 0.1, T)
    assert r.tracked and r.distinguishable and r.resolved
    assert r.tracking_rms_pct < 1.0
    np.testing.assert_allclose(r.commanded, [0.1, -0.1] * 3 + [0.1])


def test_ladder_shortfall_and_noise():
    t, f, w = ladder(1.0, shortfall=0.3)  # tracks 70 % of the step: not within 20 %
    r = ladder_result(t, f, w, 1.0, T)
    assert not r.tracked and r.tracking_rms_pct == pytest.approx(30.0, abs=1.0)
    t, f, w = ladder(0.05, noise=2.0)  # a 0.05 N step under 2 N white noise (filtered to ~0.4 N)
    r = ladder_result(t, f, w, 0.05, T)
    assert not r.distinguishable
    t, f, w = ladder(2.0, noise=2.0)
    assert ladder_result(t, f, w, 2.0, T).resolved


def test_resolution_needs_a_decade_above():
    def fake(size, ok):
        t, f, w = ladder(size, shortfall=0.0 if ok else 0.5)
        return ladder_result(t, f, w, size, T)

    # 0.1 passes but 0.5 fails within its decade: not 0.1; 1 passes with 2, 5, 10; 100 diverged (None)
    results = [(100.0, None), fake(50, False), fake(10, True), fake(5, True), fake(2, True), fake(1, True),
               fake(0.5, False), fake(0.2, True), fake(0.1, True)]
    assert resolution(results) == 1
    # a diverged size inside the decade is left out (large-signal limit), a failed one is not
    assert resolution([(20.0, None), fake(10, True), fake(5, True), fake(2, True)]) == 2
    assert resolution([fake(20, False), fake(10, True), fake(5, True), fake(2, True)]) == math.inf
    assert resolution([fake(10, False), fake(5, False)]) == math.inf
    assert resolution([fake(100, True), fake(50, False)]) == 100  # nothing larger in the ladder
