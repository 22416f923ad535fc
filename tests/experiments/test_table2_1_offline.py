"""Thesis Table 2.1 offline (no DDS): PUMA joint 1, 0.10 deg triangle at 0.08 deg/s under PD, PID and the
PD + base-sensor torque loop with the committed tuned gains, at 8 ms and at 1 ms (outer loop kept at
its 8 ms design, integral gains re-tuned at 1 ms). Prints RMS / max error; the same numbers as
``python -m experiments.tuning --evaluate config/controllers/puma550_table2_1{,_1ms}.yaml``."""
import pytest

from experiments.tuning import evaluate, format_results

pytestmark = pytest.mark.slow


@pytest.mark.parametrize("path,period", [("config/controllers/puma550_table2_1.yaml", 0.008),
                                         ("config/controllers/puma550_table2_1_1ms.yaml", 0.001)])
def test_table_2_1(path, period, capsys):
    results = {r.law: r for r in evaluate(path)}
    with capsys.disabled():
        print("\n" + format_results(list(results.values()), period))
    pd, pid, torque = results["pd"], results["pid"], results["torque"]
    # The torque loop is far better than both baselines; PID is no worse than PD. Measured with the
    # committed gains (structural-oscillation tuning): 8 ms PD 0.0578, PID 0.0168, torque 0.00427 deg
    # (3.9x, 13.5x); 1 ms PD 0.0578, PID 0.0165, torque 0.00178 (9.2x, 32x). The thesis' 14.8x / 37x
    # are not reached: the tuned PID is close to the thesis' own PID (0.0193) while the torque loop
    # stays above 0.0013 deg (see the issue 5 note). These bounds catch regressions.
    assert torque.rms_deg < pid.rms_deg / 3.5 and torque.rms_deg < pd.rms_deg / 12
    assert pid.rms_deg <= pd.rms_deg * 1.01
    assert torque.max_deg < 0.02
