"""Offline bounds of the thesis experiments (no DDS), from the committed gains files and seeds.

Each run is the offline twin of ``basesense experiment <name>`` (tests/support/twin.py): the
catalog's plan, read back with the nodes' own parameter code and run in lockstep by
experiments.twin; tests/basesense/test_experiment_twin.py shows that the DDS experiment
gives the same numbers, so these bounds speak for the DDS runs.

Where the thesis' target is met offline the target is asserted; where it is not, the measured value
is asserted within a margin (so a regression fails) and the comment says the shortfall and why.
The sensor noise is off in config/<robot>.yaml, so the seed does not change these runs: a second
seed would repeat them bit for bit (protocol item 4 cannot be shown offline with noise off).

The Titan comparisons have a third controller beside the thesis' two, ``torque_pd``: the same
base-sensor torque loop with the shared PD outer loop instead of the thesis' P, its K_int tuned by
the same automated procedure (experiments.tuning, node section joint_controller_torque_pd of
the gains file). The thesis' "P + base sensor" is kept as it is and reported with its shortfall.

Durations (s of sim time): every catalog duration, except the Titan circle (a third of the
361 s circle, the tuning's own 120 s test motion: the full circle takes ~2.5 min per controller).
The runs go through a pool of 2 processes (this machine has 2 cores), made once per session and shared
with the other tests that need one of them (support/shared_runs.py).
"""
from __future__ import annotations

import time

import pytest

from experiments.twin_catalog import offline
from support.shared_runs import Run

pytestmark = pytest.mark.slow

TITAN_CIRCLE_S = 120.0
TITAN = ("pi", "torque", "torque_pd")


# (experiment, controller, duration, gains file, sim overrides); the longest first
RUNS = {
    **{("titan-circle", c): ("titan-circle", c, TITAN_CIRCLE_S, None, None) for c in TITAN},
    **{("table2_1_1ms", c): ("puma-fine-triangle", c, None, "config/controllers/puma550_table2_1_1ms.yaml",
                             {"control_period": 0.001}) for c in ("pd", "pid", "torque")},
    **{("titan-payload", c): ("titan-payload", c, None, None, None)
       for c in (*TITAN, *(f"{c}_payload" for c in TITAN), *(f"{c}_payload_accepted" for c in TITAN))},
    **{("titan-triangle-1.5", c): ("titan-triangle-1.5", c, None, None, None) for c in TITAN},
    **{("titan-triangle-0.5", c): ("titan-triangle-0.5", c, None, None, None) for c in TITAN},
    **{("puma-fine-triangle", c): ("puma-fine-triangle", c, None, None, None) for c in ("pd", "pid", "torque")},
    **{("puma-circle", c): ("puma-circle", c, None, None, None) for c in ("pid", "torque")},
    **{("puma-torque-tracking", c): ("puma-torque-tracking", c, None, None, None) for c in ("feedforward", "torque")},
}


@pytest.fixture(scope="module")
def measured(shared_runs):
    """Every run of RUNS (or the exception it raised), shared with the other tests of the session that
    need one of them (tests/basesense/test_experiment_twin.py: support/shared_runs.py)."""
    t0 = time.time()
    results = shared_runs.run_all({key: Run(offline, args) for key, args in RUNS.items()})
    print(f"\noffline runs: {time.time() - t0:.0f} s wall")
    for key, m in results.items():
        if isinstance(m, Exception):
            print(f"  {key}: {m!r}")
        else:
            print(f"  {key}: " + ", ".join(f"{k} {v:.5g}" for k, v in m.items()))
    return results


def get(measured, experiment_name: str, controller: str) -> dict:
    m = measured[(experiment_name, controller)]
    if isinstance(m, Exception):
        raise m
    return m


def within(value: float, measured_value: float, margin: float = 0.25) -> bool:
    """``value`` within ±margin (relative) of the value measured when the bound was set."""
    return abs(value - measured_value) <= margin * abs(measured_value)


# ---------------------------------------------------------------- PUMA, thesis Table 2.1
# Thesis (simulation): PD 0.0483 / PID 0.0193 / base sensor 0.0013 deg RMS: 14.8x PID, 37x PD.
MEASURED_8MS = {"pd": 0.05776, "pid": 0.01680, "torque": 0.004273}  # deg RMS, committed gains
MEASURED_1MS = {"pd": 0.05776, "pid": 0.01648, "torque": 0.001783}


def test_puma_table_2_1_8ms(measured):
    pd, pid, tq = (get(measured, "puma-fine-triangle", c)["rms_error"] for c in ("pd", "pid", "torque"))
    # SHORTFALL: at 8 ms the torque loop reaches 0.0043 deg RMS (target 0.0013), 3.9x PID (14.8x) and
    # 13.5x PD (37x). Its K_int is limited to 156 (75 % of 207: above that the torque loop rings up to
    # the 97.6 N·m effort limit, one-period delay at 8 ms), and PID, tuned to 75 % of the gain where it
    # starts hunting (Ki 7.5e4), is better than the thesis' PID (0.0168 vs 0.0193 deg).
    assert within(tq, MEASURED_8MS["torque"], 0.2) and within(pid, MEASURED_8MS["pid"], 0.2)
    assert within(pd, MEASURED_8MS["pd"], 0.1)
    assert pid / tq > 3.3 and pd / tq > 11.0 and pid < pd
    assert get(measured, "puma-fine-triangle", "torque")["max_error"] < 0.0137  # measured 0.0114


def test_puma_table_2_1_1ms(measured):
    pd, pid, tq = (get(measured, "table2_1_1ms", c)["rms_error"] for c in ("pd", "pid", "torque"))
    # SHORTFALL: with the torque loop (and PID) at 1 ms and the outer loop kept at its 8 ms design, the
    # base sensor reaches 0.00178 deg RMS (target 0.0013) = 9.2x PID (14.8x) and 32x PD (37x): K_int is
    # 960 (75 % of 1280, where the loop rings to the effort limit); PID is as good as at 8 ms (0.0165).
    assert within(tq, MEASURED_1MS["torque"], 0.2) and within(pid, MEASURED_1MS["pid"], 0.2)
    assert within(pd, MEASURED_1MS["pd"], 0.1)
    assert pid / tq > 7.5 and pd / tq > 27.0
    assert get(measured, "table2_1_1ms", "torque")["max_error"] < 0.0078  # measured 0.0065, thesis 0.0062


# ---------------------------------------------------------------- PUMA, thesis Fig 2.8 and Fig 2.13 (no tables)
def test_puma_torque_tracking(measured):
    ff, tq = (get(measured, "puma-torque-tracking", c) for c in ("feedforward", "torque"))
    # Fig 2.8: the 5 N·m peak is below the 6.8 N·m static friction, so feed-forward alone never moves
    # the joint (the whole wave is lost in friction, RMS = the wave's own 2.89 N·m); the base-sensor
    # loop tracks it (measured 0.161 N·m RMS, 18x better) and the joint moves: met
    assert ff["travel_rad"] < 1e-6 and ff["rms_torque_error"] == pytest.approx(5.0 / 3**0.5, rel=0.01)
    assert tq["travel_rad"] > 1.0
    assert within(tq["rms_torque_error"], 0.1605, 0.2) and ff["rms_torque_error"] / tq["rms_torque_error"] > 12.0


def test_puma_circle(measured):
    pid, tq = (get(measured, "puma-circle", c) for c in ("pid", "torque"))
    # Fig 2.13 (no numbers): PID squares the 2 mm circle at the velocity reversals, the base-sensor loop
    # does not: radial RMS 0.254 mm (PID) vs 0.112 mm, 2.3x: met
    assert within(pid["radial_rms_error"], 0.2537, 0.2) and within(tq["radial_rms_error"], 0.1125, 0.2)
    assert pid["radial_rms_error"] / tq["radial_rms_error"] > 1.8
    assert tq["radial_max_error"] < pid["radial_max_error"]


# ---------------------------------------------------------------- Titan II, thesis Tables 2.3-2.5, Fig 2.23
# SHORTFALL common to every Titan comparison of the thesis' controller: on this simulated Titan the
# "P + base sensor" loop is linearly unstable once the torque loop has removed the friction -- a P
# outer loop on the frictionless joint (J_eff 18.9 kg m^2, Kp 1492 N·m/rad) behind the 30 ms
# servo-valve lag and the 7 ms delay has a phase margin of -22 deg -- so it hunts at ~1 Hz for any
# K_int above ~6 1/s, and 75 % of that limit (K_int 4.5) leaves most of the 95 N·m seal friction in
# place: the joint sticks and slips by ~2 deg like PI's. PI in turn hunts above Ki ~ 5800. Both end at
# ~0.8 deg RMS, no improvement (thesis: 77 % and 54 %). The thesis' controller is kept as it is.
# torque_pd, the same torque loop with the shared PD outer loop (the damping the P loop lacks), is
# tuned by the same sweep (K_int limit 153.8, tuned 115.3: above it the command saturates) and meets
# the triangle targets: 90 % (1.5 deg) and 93 % (0.5 deg) better than PI.
MEASURED_TITAN = {  # deg RMS, committed gains (offline twins: bit-identical to the DDS runs)
    "titan-triangle-1.5": {"pi": 0.7923, "torque": 0.8071, "torque_pd": 0.07458},
    "titan-triangle-0.5": {"pi": 0.9155, "torque": 0.9321, "torque_pd": 0.05966},
    # measured over the 20 s of motion after the 10 s hold (measure_from); re-tared at 5 s (retare_after)
    "titan-payload": {"pi": 0.7498, "torque": 0.6809, "torque_pd": 0.03828,
                      "pi_payload": 1.382, "torque_payload": 0.9642, "torque_pd_payload": 0.1828},
}


# titan-payload with the payload estimated from the base wrench at rest (experiment payload-estimation:
# 21.410002 kg, COM within 0.2 mm of tool0's origin; config/payloads/titan2.yaml) and accepted into the
# controller's gravity feed-forward (payload.* parameters), everything else as the *_payload runs
MEASURED_TITAN_ACCEPTED = {"pi_payload_accepted": 1.200, "torque_payload_accepted": 0.7093,
                           "torque_pd_payload_accepted": 0.07246}


MEASURED_TITAN_CIRCLE = {"pi": 11.80, "torque": 14.63, "torque_pd": 3.360}  # mm radial RMS, first 120 s


def improvement(pi: float, torque: float) -> float:
    return 100.0 * (1.0 - torque / pi)


@pytest.mark.parametrize("name,target", [("titan-triangle-1.5", 77.0), ("titan-triangle-0.5", 54.0)])
def test_titan_triangle(measured, name, target):
    pi, tq, pd = (get(measured, name, c)["rms_error"] for c in TITAN)
    for c, v in zip(TITAN, (pi, tq, pd)):
        assert within(v, MEASURED_TITAN[name][c], 0.2), (c, v)
    # SHORTFALL (P + base sensor, see above): improvement about -2 % instead of >= target
    assert improvement(pi, tq) > -15.0, f"{improvement(pi, tq):.1f} % (thesis target {target} %)"
    # torque_pd: the target is met (measured 90.6 % and 93.5 %)
    assert improvement(pi, pd) >= target, f"torque_pd {improvement(pi, pd):.1f} % (target {target} %)"


def test_titan_payload(measured):
    m = {c: get(measured, "titan-payload", c)["rms_error"] for c in MEASURED_TITAN["titan-payload"]}
    for c, v in m.items():
        assert within(v, MEASURED_TITAN["titan-payload"][c], 0.2), (c, v)
    # PI's error grows with the payload (thesis Fig 2.23): met (measured 1.84x)
    assert m["pi_payload"] > 1.5 * m["pi"]
    # unloaded, torque_pd tracks the 1 deg sine 20x better than PI (the thesis' controller: 9 % better)
    assert improvement(m["pi"], m["torque_pd"]) > 85.0
    # with the payload both base-sensor loops beat PI (P + base sensor 30 %, torque_pd 87 %)
    assert improvement(m["pi_payload"], m["torque_payload"]) > 20.0
    assert improvement(m["pi_payload"], m["torque_pd_payload"]) > 80.0
    # SHORTFALL: the base-sensor loops' error still grows with the payload instead of staying within
    # 1.2x (P + base sensor 1.42x, torque_pd 4.8x). Without the re-tare at 5 s: about 3.6x and 50x:
    # the HELD joint 2 (PD, no integrator, the unloaded model's gravity feed-forward) sags 5.0 deg under
    # the payload, and the tare estimate taken at t = 0 (which assumes every joint stays near the tare
    # pose, ch. 2.2.3) read the gravity change of that sag (58.8 N·m on joint 3) as torque of joint 3's
    # loop, which settled at Kp e = 58.8 N·m: 2.26 deg off. What remains after the re-tare is joint 3
    # under 3x its unloaded inertia with gains tuned unloaded (not investigated further).
    assert m["torque_payload"] > 1.2 * m["torque"]  # the shortfall itself: remove when it is fixed
    assert m["torque_pd_payload"] > 1.2 * m["torque_pd"]  # likewise


def test_titan_circle(measured):
    m = {c: get(measured, "titan-circle", c)["radial_rms_error"] for c in TITAN}
    for c, v in m.items():
        assert within(v, MEASURED_TITAN_CIRCLE[c], 0.2), (c, v)
    # Table 2.5 read in mm: PI 3.033 / P + base sensor 0.776 mm radial RMS, 74 % better. First 120 s
    # of the 361 s circle, centre fitted to the arc (metrics.circle_fit; the full circle over DDS,
    # runs/titan-circle-20261217-164803: PI 12.62, P + base sensor 14.51, torque_pd 5.56 mm).
    # SHORTFALL: PI 11.8 mm, P + base sensor 14.6 mm (-24 %), torque_pd 3.36 mm (72 % over these 120 s;
    # 56 % over the full circle; target 74 %). Why: at 0.166 rev/min the joints creep (joint 2 and 3 reverse once or twice
    # per 6 min), and on the tuning's 120 s test motion every integral gain makes joint 2 stick-slip
    # back and forth >= 6 times in 60 s well before the loop itself would ring: the structural
    # oscillation criterion stops PI at Ki 940 (table2_3: 4336), P + base sensor at K_int 0.51 and
    # torque_pd at K_int 2.25 (table2_3: 115), so neither torque loop removes the seal friction here.
    assert improvement(m["pi"], m["torque_pd"]) > 60.0  # measured 71.5 %
    assert improvement(m["pi"], m["torque"]) > -35.0  # measured -24.0 %
    assert get(measured, "titan-circle", "torque_pd")["radial_max_error"] < \
        get(measured, "titan-circle", "pi")["radial_max_error"]  # 11.0 vs 31.8 mm


def test_titan_payload_accepted(measured):
    m = {c: get(measured, "titan-payload", c)["rms_error"]
         for c in (*TITAN, *(f"{c}_payload" for c in TITAN), *MEASURED_TITAN_ACCEPTED)}
    for c, v in MEASURED_TITAN_ACCEPTED.items():
        assert within(m[c], v, 0.2), (c, m[c])
    # the thesis' Fig 2.23 claim for P + base sensor: with the payload estimated and accepted the loaded
    # RMS is within 1.2x the unloaded run: met (measured 1.04x; 1.42x without the payload accepted)
    assert m["torque_payload_accepted"] <= 1.2 * m["torque"]
    # torque_pd: 4.8x -> 1.9x. SHORTFALL of 1.2x: the load triples joint 3's inertia (M33 18.9 -> 57.9
    # kg·m² at the start pose) and the PD outer loop and K_int were tuned on the unloaded arm; the
    # gravity feed-forward, what accepting the payload changes, is right (the same run with the true
    # payload: 0.0643 deg, 1.68x)
    assert m["torque_pd_payload_accepted"] < 0.5 * m["torque_pd_payload"]
    # PI gains too, less: 1.84x -> 1.60x (its integrator no longer has to take the load up)
    assert m["pi_payload_accepted"] < m["pi_payload"]
