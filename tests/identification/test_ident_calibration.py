"""F/T sensor calibration (thesis Appendix B) on a simulated rig: the row-wise method (B.10)
within 1 % under noise and imperfect loads, compared with the standard method (B.4)."""
import numpy as np
import pytest
import yaml

from experiments.calibration_rig import CalibrationRig, random_coupling, simulate_calibration
from identification.calibration import (CalibrationError, calibrate_b10, calibrate_standard, frobenius_error,
                                        read_loads_csv, write_loads_csv)

OFFSET = np.array([3.0, -2.0, 540.0, 5.0, -4.0, 0.3])  # e.g. the arm bolted on


def _rig_data(seed, rig=None, noise=0.5):
    S = random_coupling(np.random.default_rng(100 + seed))
    return S, simulate_calibration(S, OFFSET, [noise] * 6, seed=seed, rig=rig)


@pytest.mark.parametrize("seed", [0, 1])
def test_b10_recovers_the_calibration_matrix(seed):
    """Noise 0.5 N / N·m (100 readings per record), cable misalignment 0.3 deg, attachment points
    off by 0.5 mm, lever 0.5 mm, sensor tilted 0.05 deg: C within 1 % (Frobenius, relative)."""
    S, records = _rig_data(seed)
    C_true = np.linalg.inv(S)
    b10 = calibrate_b10(records)
    std_nominal = calibrate_standard(records)
    std_pure = calibrate_standard(records, use_nominal=False)
    e10, e4n, e4p = (frobenius_error(c.C, C_true) for c in (b10, std_nominal, std_pure))
    print(f"\nseed {seed}: ||C - C_true||_F / ||C_true||_F: B.10 {100 * e10:.3f} %, "
          f"B.4 with nominal load components {100 * e4n:.3f} %, B.4 with pure-load assumption {100 * e4p:.2f} %")
    assert e10 < 0.01
    assert np.abs(b10.offset - OFFSET).max() < 0.05 * np.abs(OFFSET).max()
    assert e4p > 10 * e10  # the standard method's pure-load assumption fails with real loads


def test_b10_is_exact_for_a_perfect_rig():
    S, records = _rig_data(0, rig=CalibrationRig(misalignment=0, point_error=0, lever_error=0, tilt=(0, 0)), noise=0.0)
    cal = calibrate_b10(records)
    assert frobenius_error(cal.C, np.linalg.inv(S)) < 1e-10
    assert np.abs(cal.offset - OFFSET).max() < 1e-8
    reading = S @ np.array([10, -5, 30, 2, 1, -3.0]) + OFFSET
    assert np.abs(cal.apply(reading) - [10, -5, 30, 2, 1, -3.0]).max() < 1e-8


def test_misalignment_sensitivity_table():
    """Measured, for the report: both methods degrade linearly with the cable misalignment."""
    lines = []
    for deg in (0.0, 0.3, 1.0):
        S, records = _rig_data(0, rig=CalibrationRig(misalignment=np.radians(deg)))
        C = np.linalg.inv(S)
        lines.append(f"misalignment {deg:.1f} deg: B.10 {100 * frobenius_error(calibrate_b10(records).C, C):.3f} %, "
                     f"B.4 nominal {100 * frobenius_error(calibrate_standard(records).C, C):.3f} %")
    print("\n" + "\n".join(lines))


def test_calibrate_command(tmp_path, capsys):
    from basesense.calibrate import main

    S, records = _rig_data(0)
    csv = tmp_path / "loads.csv"
    write_loads_csv(csv, records)
    (tmp_path / "true.yaml").write_text(yaml.safe_dump({"calibration_matrix": np.linalg.inv(S).ravel().tolist()}))
    out = tmp_path / "cal.yaml"
    assert main(["--input", str(csv), "--output", str(out), "--standard",
                 "--true-matrix", str(tmp_path / "true.yaml")]) == 0
    doc = yaml.safe_load(out.read_text())
    C = np.array(doc["sensor"]["calibration_matrix"]).reshape(6, 6)
    lib = calibrate_b10(read_loads_csv(csv))
    assert np.abs(C - lib.C).max() < 1e-12
    assert np.allclose(doc["sensor"]["offset"], lib.offset)
    assert doc["error_against_true"]["B.10"] < 0.01
    text = capsys.readouterr().out
    assert "B.4 vs B.10" in text and "relative Frobenius error against the true C" in text
    # errors: a missing column, an axis without cross loads
    bad = tmp_path / "bad.csv"
    bad.write_text("axis,load,reading.fx\nfx,1,2\n")
    assert main(["--input", str(bad), "--output", str(out)]) == 1
    assert "header: missing column 'reading.fy'" in capsys.readouterr().err
    only_primary = [r for r in records if r.kind != "cross"]
    with pytest.raises(CalibrationError, match="ill-conditioned"):
        calibrate_b10(only_primary)
