"""Issue 14 acceptance of contact sensing on the offline twin (experiments.contact_twin): the arm's
true motion and the base sensor with the issue's noise (0.5 N, 0.05 N·m), the encoders quantized,
the estimator on IDENTIFIED parameters (``basesense identify inertial`` on the simulator's excitation
run with the same sensor noise, ``experiments.contact_ident``, the committed
``config/identified/<robot>_contact.yaml``) with its band fitted on another run (``contact_twin.rig``)."""
from __future__ import annotations

import numpy as np
import pytest

from contact_sensing.estimator import ContactConfig, ContactEstimator
from experiments import contact_twin as ct


def _statistics(robot, motion, seed, matched=None):
    r = ct.rig(robot)
    est = ContactEstimator(None, r.geometry, ContactConfig(reaction="none"))
    free = ct.residual_run(r, motion, seed, matched=matched)
    stats = np.array([est.step(motion.q[k], free[k]).statistic for k in range(ct.TARE, motion.t.size)])
    return stats, est.detector.threshold


@pytest.mark.slow
@pytest.mark.parametrize("robot", ["puma550", "titan2"])
def test_no_false_alarm_in_free_motion(robot):
    """Every position experiment's motion of the arm and a multi-joint motion at 60 deg/s: no detection."""
    motions = [m for m in ct.experiment_motions() if m.robot == robot] + [ct.fast_motion(robot, 60.0)]
    # every position experiment of the robot (PUMA 3, Titan 4 on the stand-in + 2 calibrated) and the fast one
    assert len(motions) == (4 if robot == "puma550" else 7) and len({m.name for m in motions}) == len(motions)
    assert motions[-1].max_speed_deg_s == pytest.approx(60.0, rel=0.01)
    worst = {}
    for seed, motion in enumerate(motions, start=100):
        stats, threshold = _statistics(robot, motion, seed)
        worst[motion.name] = round(float(stats.max() / threshold), 3)
    print(robot, worst)
    assert max(worst.values()) < 1.0, worst


@pytest.mark.parametrize("robot", ["puma550", "titan2"])
def test_no_false_alarm_at_an_abrupt_start(robot):
    """Every joint commanded from rest to 20 deg/s at once (a velocity step): the lag-matched residual
    stays below the threshold; the unmatched one (measured minus predicted from the lagging filtered
    derivatives) alarms on the same run, by far, which is the lag term the matched one removes."""
    motion = ct.abrupt_start(robot, 20.0)
    matched, threshold = _statistics(robot, motion, seed=5, matched=True)
    unmatched, _ = _statistics(robot, motion, seed=5, matched=False)
    print(robot, f"abrupt start: matched {matched.max() / threshold:.3f}, unmatched {unmatched.max() / threshold:.1f}")
    assert matched.max() < threshold
    assert unmatched.max() > 10.0 * threshold


@pytest.mark.parametrize("speed", [0.0, 5.0, 20.0])
def test_a_10N_contact_on_any_link_is_detected_within_3_periods(speed):
    """PUMA: 10 N at random points of every link, at rest and in multi-joint motions at 5 and 20 deg/s
    (faster than every position experiment, whose fastest joint moves at 0.18 deg/s)."""
    r = ct.rig("puma550")
    motion = ct.fast_motion("puma550", speed if speed else 1e-9)
    free = ct.residual_run(r, motion, seed=7)
    rng = np.random.default_rng(int(speed) + 1)
    latencies = {}
    for link in r.geometry.links:
        for _ in range(5):
            while True:
                contact, k0 = ct.random_contact(r.geometry, motion, rng, (10.0, 10.0))
                if contact.link == link:
                    break
            trial = ct.contact_trial(r, motion, free, contact, k0)
            assert not trial["false_alarm"]
            latencies.setdefault(link, []).append(trial["latency"])
    late = {link: lat for link, lat in latencies.items() if any(x is None or x > 3 for x in lat)}
    assert not late, latencies


def _isolation_trials(robot, motion, n, seed):
    r = ct.rig(robot)
    free = ct.residual_run(r, motion, seed)
    rng = np.random.default_rng(seed)
    return [ct.contact_trial(r, motion, free, *ct.random_contact(r.geometry, motion, rng, (10.0, 100.0)))
            for _ in range(n)]


@pytest.fixture(scope="module")
def puma_isolation():
    return _isolation_trials("puma550", ct.fast_motion("puma550", 20.0), 200, seed=21)


@pytest.mark.slow
def test_isolation_of_200_random_contacts(puma_isolation):
    """PUMA in a 20 deg/s multi-joint motion, 200 single contacts (random link, point on its collision
    geometry, direction, 10-100 N), judged 24 samples after the onset: the correct link for >= 95 %
    of the unambiguous ones, the point within 2 cm (median), ambiguous ones counted apart."""
    trials = puma_isolation
    assert all(t["latency"] is not None for t in trials)
    iso = [t["state"].isolation for t in trials]
    clear = [(t, i) for t, i in zip(trials, iso) if not i.ambiguous]
    ambiguous = [(t, i) for t, i in zip(trials, iso) if i.ambiguous]
    correct = np.mean([i.link == t["link"] for t, i in clear])
    errors = [np.linalg.norm(i.point - t["point"]) for t, i in clear if i.link == t["link"]]
    among = np.mean([t["link"] in [c.link for c in i.candidates] for t, i in ambiguous]) if ambiguous else 1.0
    summary = (f"{len(clear)} clear, {len(ambiguous)} ambiguous; correct {correct:.3f}; median point error "
               f"{np.median(errors) * 1e3:.1f} mm; true link among the ambiguous candidates {among:.3f}")
    assert len(clear) >= 150, summary
    assert correct >= 0.95, summary
    assert np.median(errors) <= 0.02, summary
    print(summary)  # how often the true link is among the ambiguous candidates is reported, not bounded


@pytest.mark.slow
def test_force_identification_within_5_percent_and_half_a_newton(puma_isolation):
    """The identified contact force against the true one, every one of the 200 contacts."""
    errors = np.array([np.linalg.norm(t["state"].isolation.force - t["force"]) for t in puma_isolation])
    bounds = np.array([0.05 * np.linalg.norm(t["force"]) + 0.5 for t in puma_isolation])
    assert np.all(errors <= bounds), f"worst error/bound {np.max(errors / bounds):.3f}"
