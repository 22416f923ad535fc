"""ft_estimator.plausibility's frozen-reading check: the repeat probability of a quantised noisy axis
against a seeded Monte Carlo of such a sensor, the derived N and its false-alarm claim, a stuck reading
caught N - 1 samples after it froze, and the configuration (parameters, validation, reset)."""
import math

import numpy as np
import pytest

from arm_description import urdf_path
from arm_description.model import ArmModel
from ft_estimator.plausibility import (Plausibility, PlausibilityConfig, frozen_samples, plausibility_config,
                                       plausibility_params, repeat_probability)

DT = 0.008


@pytest.fixture(scope="module")
def puma():
    return ArmModel.from_urdf(urdf_path("puma550"))


def _rest(model):
    q = np.array([-3.1416, 0.0, -1.5708, 0.0, 0.0])
    z = np.zeros(model.nq)
    return q, model.base_wrench(q, z, z)


def _moving(q, k):
    """The joint positions of sample k of a slow motion (an encoder count of 1e-4 rad per sample on
    joint 1): a run of identical readings over it is a frozen sensor, not an arm at rest."""
    return q + np.array([1e-4 * k, 0.0, 0.0, 0.0, 0.0])


def _sensor(rng, truth, resolution, sigma, n):
    """n readings of a quantised sensor: the true wrench plus Gaussian noise, rounded to counts."""
    raw = truth + rng.standard_normal((n, 6)) * sigma
    return np.round(raw / resolution) * resolution


@pytest.mark.parametrize("ratio", [0.5, 1.0, 2.0, 4.0])
def test_repeat_probability_is_that_of_a_quantised_noisy_reading(ratio):
    rng = np.random.default_rng(5)
    r, sigma = 1.0, 1.0 / ratio  # ratio = counts per sigma
    n = 400_000
    a = np.round(rng.standard_normal(n) * sigma / r)  # noise centred on a count: the worst case
    b = np.round(rng.standard_normal(n) * sigma / r)
    p = repeat_probability(r, sigma)
    assert np.mean(a == b) == pytest.approx(p, abs=4 * math.sqrt(p * (1 - p) / n))
    # any other position of the noise between two counts repeats less often
    off = rng.uniform(-0.5, 0.5)
    c = np.round(rng.standard_normal(n) * sigma / r + off)
    d = np.round(rng.standard_normal(n) * sigma / r + off)
    assert np.mean(c == d) <= p + 4 * math.sqrt(p / n)


def test_repeat_probability_limits():
    assert repeat_probability(1.0, 0.0) == 1.0  # no noise: a reading at rest always repeats
    assert repeat_probability(0.0, 1.0) == 0.0  # a continuous noisy reading never does
    assert repeat_probability(1.0, 100.0) == pytest.approx(1.0 / (200.0 * math.sqrt(math.pi)), rel=1e-3)


def test_derived_n_meets_the_false_alarm_probability_and_grows_as_the_noise_falls():
    one = [1.0] * 6
    assert frozen_samples(one, one, 1e-9) == 4
    for sigma in (2.0, 1.0, 0.5, 0.3):
        n = frozen_samples(one, [sigma] * 6, 1e-9)
        p6 = repeat_probability(1.0, sigma) ** 6
        assert p6 ** (n - 1) <= 1e-9 < p6 ** (n - 2)  # the smallest N that meets it
    assert frozen_samples(one, [0.5] * 6) > frozen_samples(one, one) > frozen_samples(one, [2.0] * 6) >= 2
    assert frozen_samples(one, [0.0] * 6) == 0  # noise-free: no N is enough, the check is off
    assert frozen_samples([0.0] * 6, one) == 2  # continuous readings: one exact repeat is already a fault


def test_all_six_axes_repeat_as_often_as_the_product_says():
    rng = np.random.default_rng(6)
    n = 1_000_000
    sigma = np.array([1.0, 1.0, 1.0, 0.6, 0.6, 0.6])  # 1 and 1/0.6 counts of noise
    x = np.round(rng.standard_normal((n, 6)) * sigma)
    y = np.round(rng.standard_normal((n, 6)) * sigma)
    p = math.prod(repeat_probability(1.0, s) for s in sigma)
    seen = int(np.all(x == y, axis=1).sum())
    assert seen == pytest.approx(p * n, abs=5 * math.sqrt(p * n))


def test_default_is_four_samples_from_a_16_bit_count_of_the_rated_range(puma):
    check = Plausibility(puma)
    assert check.frozen_samples == 4
    assert np.allclose(check.resolution, check.range / 2 ** 16) and np.allclose(check.noise, check.resolution)


def test_a_live_sensor_at_rest_is_never_frozen_and_a_stuck_one_is_caught_n_minus_1_samples_after(puma):
    q, w = _rest(puma)
    check = Plausibility(puma)
    r = check.resolution
    rng = np.random.default_rng(7)
    live = _sensor(rng, w, r, r, 3_000)  # one count of noise on every axis: the default's assumption
    for k, x in enumerate(live):
        assert check.update(k * DT, q, x).ok, k
    # the reading freezes at the last live value: sample k repeats it for the (k - k0 + 2)-th time
    k0 = len(live)
    held = live[-1]
    verdicts = [check.update((k0 + i) * DT, _moving(q, i), held) for i in range(6)]
    n = check.frozen_samples
    assert [v.ok for v in verdicts] == [True] * (n - 2) + [False] * (6 - n + 2)
    failed = verdicts[n - 2].failed
    assert (failed.check, failed.axis, failed.value, failed.limit) == ("frozen", "all axes", n, n - 1)
    assert "frozen check" in failed.message and "samples" in failed.message
    # the first reading that moves again is plausible (its rate measured from the last plausible one)
    assert check.update((k0 + 6) * DT, _moving(q, 6), held + r).ok


def test_at_rest_a_run_of_identical_readings_waits_for_the_first_motion(puma):
    """A noise-free (simulated) sensor under an arm at exact rest reads bit-identical: not frozen while
    the encoders stand still; the first sample they change on rejects a run already N long."""
    q, w = _rest(puma)
    check = Plausibility(puma)
    assert all(check.update(k * DT, q, w).ok for k in range(500)), "an arm at exact rest, noise-free"
    at_rest = check.check(500 * DT, q, w).verdicts[-1]
    assert at_rest.check == "frozen" and at_rest.value == 501 and at_rest.ok
    moved = check.update(500 * DT, _moving(q, 1), w)
    assert not moved.ok and moved.failed.check == "frozen" and moved.failed.value == 501
    assert check.update(501 * DT, _moving(q, 2), w + check.resolution).ok, "it reads again"
    # a run that begins while moving counts from its first sample, whatever the joints do after
    fresh = Plausibility(puma)
    x = w + fresh.resolution
    assert fresh.update(0.0, _moving(q, 1), w).ok and fresh.update(DT, _moving(q, 2), x).ok
    assert [fresh.update((2 + i) * DT, q, x).ok for i in range(4)] == [True, True, False, False]


def test_a_sensor_quieter_than_declared_needs_its_noise_declared(puma):
    q, w = _rest(puma)
    base = Plausibility(puma)
    r = base.resolution
    rng = np.random.default_rng(8)
    quiet = _sensor(rng, w, r, 0.3 * r, 3_000)  # 0.3 counts of noise: all six repeat on a third of the samples
    # at the default N (4) such a sensor raises false alarms once the arm moves ...
    rejected = sum(not base.update(k * DT, _moving(q, k), x).ok for k, x in enumerate(quiet))
    assert rejected > 0
    # ... declared, the derived N is large enough for the stated probability: none
    noise = tuple(0.3 * r)
    declared = Plausibility(puma, PlausibilityConfig(noise=noise))
    assert declared.frozen_samples == frozen_samples(r, 0.3 * r)
    assert declared.frozen_samples > 4
    assert all(declared.update(k * DT, _moving(q, k), x).ok for k, x in enumerate(quiet))


def test_observe_counts_every_sample_plausible_or_not_and_reset_forgets(puma):
    q, w = _rest(puma)
    check = Plausibility(puma, PlausibilityConfig(frozen_samples=3))
    assert check.update(0.0, _moving(q, 0), w).ok and check.update(DT, _moving(q, 1), w).ok  # 2 identical: below 3
    bad = w + np.array([0, 0, -1e7, 0, 0, 0])  # out of range, repeated: rejected by range, counted as frozen
    check.update(2 * DT, _moving(q, 2), bad)
    check.update(3 * DT, _moving(q, 3), bad)
    failed = [v.check for v in check.check(4 * DT, _moving(q, 4), bad).verdicts if not v.ok]
    assert failed[0] == "range" and failed[-1] == "frozen"
    check.observe(np.full(6, np.nan))  # not a reading: neither breaks nor extends the run
    assert not check.check(4 * DT, _moving(q, 4), bad).ok
    check.reset()  # a clock jump: the count starts again
    assert check.update(0.0, _moving(q, 0), w).ok and check.update(DT, _moving(q, 1), w).ok
    assert not check.update(2 * DT, _moving(q, 2), w).ok


def test_frozen_configuration_switches_and_validation(puma):
    q, w = _rest(puma)
    off = Plausibility(puma, PlausibilityConfig(frozen=False))
    assert off.frozen_samples == 0
    assert all(off.update(k * DT, q, w).ok for k in range(20))
    assert all(v.check != "frozen" for v in off.check(1.0, q, w).verdicts)
    assert Plausibility(puma, PlausibilityConfig(frozen_samples=50)).frozen_samples == 50
    finer = Plausibility(puma, PlausibilityConfig(resolution=(0.01,) * 3 + (0,) * 3, noise=(0.1,) * 6))
    assert np.allclose(finer.resolution[:3], 0.01) and np.allclose(finer.resolution[3:], finer.range[3:] / 2 ** 16)
    assert finer.frozen_samples == frozen_samples(finer.resolution, finer.noise)
    for cfg, reason in [({"frozen_samples": 1}, "frozen_samples"), ({"frozen_samples": -2}, "frozen_samples"),
                        ({"false_alarm": 0.0}, "false_alarm"), ({"false_alarm": 1.0}, "false_alarm"),
                        ({"noise": (1.0,) * 5}, "noise needs 6"), ({"resolution": (-1.0,) * 6}, "resolution")]:
        with pytest.raises(ValueError, match=reason):
            PlausibilityConfig(**cfg).validate()


def test_node_parameters_give_the_configuration(puma):
    values = {p.name: p.default for p in plausibility_params(puma)}
    cfg = plausibility_config(values)
    assert (cfg.frozen, cfg.frozen_samples, cfg.resolution, cfg.noise, cfg.false_alarm) == (
        True, 0, None, None, 1e-9)
    values.update({"plausibility.frozen.samples": 9, "plausibility.frozen.noise.moment": [0.05] * 3,
                   "plausibility.frozen.resolution.force": [0.02, 0.0, 0.0], "plausibility.frozen_check": False})
    cfg = plausibility_config(values)
    assert (cfg.frozen, cfg.frozen_samples) == (False, 9)
    assert cfg.noise == (0.0, 0.0, 0.0, 0.05, 0.05, 0.05) and cfg.resolution == (0.02, 0, 0, 0, 0, 0)
