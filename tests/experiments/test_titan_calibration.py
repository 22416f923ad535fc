"""The Titan II calibration (experiments.titan_calibration): its measures, its cost, and that the committed
calibrated configuration is the fit's chosen point (the fit itself is slow: `python -m experiments.titan_calibration`;
the calibrated PI against the thesis is asserted over the offline twin in test_targets_offline.py)."""
import math

import numpy as np
import pytest
import yaml

from arm_sim.config import offline_config
from experiments import titan_calibration as cal
from experiments.paths import config_root


def test_time_to_track_is_the_first_return_within_one_count():
    t = np.arange(0.0, 10.0, 0.007)
    e = np.where(t < 1.0, 0.05, 0.0)  # within two counts: tracking from the start
    assert cal.time_to_track(t, e) == 0.0
    e = np.where(t < 6.0, 0.5 * np.sin(np.pi * t / 6.0) + 0.1, 0.05)  # the start-up lag made up at 6 s
    assert cal.time_to_track(t, e) == pytest.approx(6.0, abs=0.007)
    assert cal.time_to_track(t, np.full(t.size, 0.3)) == math.inf


def test_cost_weights_the_time_and_counts_a_never_tracking_run():
    m = dict(cal.THESIS_PI)
    assert cal.cost(cal.residuals(m)) == 0.0
    m["rms_1.5"] *= 1.1
    assert cal.cost(cal.residuals(m)) == pytest.approx(0.01)
    m = dict(cal.THESIS_PI, t_track=12.0)  # +100 % at half weight
    assert cal.cost(cal.residuals(m)) == pytest.approx(0.25)
    m = dict(cal.THESIS_PI, t_track=math.inf)
    assert cal.cost(cal.residuals(m)) == pytest.approx(cal.TIME_WEIGHT**2)


@pytest.mark.parametrize("record_file, sim", [(cal.FIT_RECORD, cal.OUT_SIM), (cal.VALVE_RECORD, cal.VALVE_SIM)])
def test_committed_calibration_is_the_fits_choice(record_file, sim):
    """Both calibrations: the first fit (config/titan2_calibrated.yaml) and the valve fit, whose points carry the
    pressure-flow damping B_v (config/titan2_calibrated_valve.yaml)."""
    record = yaml.safe_load((config_root() / record_file).read_text())
    points = record["points"]
    chosen = min(points, key=lambda k: points[k]["cost"])
    assert record["chosen"] == chosen
    p = points[chosen]
    # the base-sensor rows are not in the fit: only the PI measures have residuals
    assert set(p["residuals"]) == set(cal.THESIS_PI)
    cfg, model = offline_config(str(config_root() / sim))
    b = p.get("valve_damping", 0.0)
    expected = cal.overrides(p["friction_scale"], p["time_constant"], b)
    j3 = model.joint_names.index("joint_3")
    f3 = cfg.friction[j3]
    assert [f3.coulomb, f3.viscous, f3.stribeck1, f3.v1, f3.stribeck2, f3.v2] == \
        pytest.approx(expected["friction.joint_3.values"], rel=1e-6)
    assert cfg.valve.time_constant.tolist() == pytest.approx(expected["valve.time_constant"])
    assert cfg.valve.dead_band.tolist() == pytest.approx(expected["valve.dead_band"], rel=1e-6)
    assert cfg.valve.flow_pressure_damping.tolist() == (expected["valve.flow_pressure_damping"] if b else [0.0] * 6)
    assert cfg.valve.preload
    assert np.degrees(cfg.encoder_resolution) == pytest.approx(0.087, rel=1e-6)  # thesis ch. 2.5.1
    # the stand-in stays as it was
    old, _ = offline_config(str(config_root() / cal.BASE_SIM))
    assert old.friction[j3].coulomb == 60.0 and not old.valve.preload and not old.valve.damped


def test_valve_fit_starts_from_the_first_fits_record():
    """titan_calibration --valve reads the first fit's B_v = 0 points from its record (not re-run): the record's
    measures come back with B_v 0 and the same cost as recorded."""
    known = cal.record_points(config_root() / cal.FIT_RECORD)
    record = yaml.safe_load((config_root() / cal.FIT_RECORD).read_text())
    assert set(known) == set(record["points"])
    for key, p in known.items():
        assert p["valve_damping"] == 0.0
        assert cal.cost(cal.residuals(cal.pi_measures(p))) == pytest.approx(record["points"][key]["cost"], rel=1e-4)
    assert cal.overrides(0.22, 0.03) == {k: v for k, v in cal.overrides(0.22, 0.03, 1500.0).items()
                                         if k != "valve.flow_pressure_damping"}
