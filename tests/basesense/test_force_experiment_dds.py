"""``basesense experiment force-step`` end to end over DDS (lockstep, own domain, nodes ended by pid
by the launcher): results.json, plots and bag, the metrics equal to the offline library's for the
same law (lockstep is deterministic, and the force_controller node runs the offline bench's
sequence), the issue-6 targets, and the report (the run is 10 s of the experiment's 20: marked
partial, without the thesis' numbers beside it)."""
import subprocess
import sys

import matplotlib.image
import pytest

from experiments import results
from experiments.series import read
from experiments import force_bench as fx
from experiments import force_tuning
from experiments.force_report import GAINS_FILE

DURATION = 10.0  # s of force task after the 1 s tare (the experiment's --duration; default 20 s)
LAWS = ("pole", "explicit")
COMPARED = ("overshoot_pct", "rise_time", "steady_state_error_pct", "alternations", "peak_to_peak", "final_mean")


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    out = tmp_path_factory.mktemp("force_step")
    args = [sys.executable, "-m", "basesense.cli", "experiment", "force-step", "--duration", str(DURATION),
            "--out", str(out)]
    for law in LAWS:
        args += ["--controller", law]
    r = subprocess.run(args, capture_output=True, text=True, timeout=1800)
    assert r.returncode == 0, r.stderr[-3000:]
    (folder,) = list(out.glob("force-step-*"))
    return folder


@pytest.mark.slow
def test_force_step_over_dds_equals_the_offline_library_and_meets_the_targets(run):
    doc = results.load(run / "results.json")
    gains = force_tuning.load(GAINS_FILE)
    assert doc["parameters"]["task_time_s"] == DURATION
    for law in LAWS:
        ctrl = doc["controllers"][law]
        assert ctrl["samples"] == round((1.0 + DURATION) / 0.008), "every control period: tare + task"
        assert doc["details"][law]["force_samples"] == round(DURATION / 0.008)
        assert doc["details"][law]["gains"] == gains[law]
        offline = fx.force_step(law, gains[law], duration=DURATION, estimate_tare="first")
        assert not offline["aborted"]
        dds = doc["details"][law]["metrics_true"]
        for key in COMPARED:
            assert dds[key] == pytest.approx(offline["metrics"][key], rel=1e-9, abs=1e-9), (law, key)
        assert dds["oscillates"] == offline["metrics"]["oscillates"]
        assert ctrl["metrics"]["stopped"]["value"] == 0.0
    pole = doc["controllers"]["pole"]["metrics"]
    assert pole["overshoot_pct"]["value"] < 10.0 and pole["oscillates"]["value"] == 0.0
    explicit = doc["controllers"]["explicit"]["metrics"]
    assert abs(explicit["steady_state_error_pct"]["value"]) < 1.0
    assert abs(explicit["steady_state_error_pct_measured"]["value"]) < 1.0


@pytest.mark.slow
def test_force_step_run_folder_has_plots_bag_and_report(run):
    doc = results.load(run / "results.json")
    assert doc["plots"] == [f"force_{law}.png" for law in LAWS]
    for plot in doc["plots"]:
        assert matplotlib.image.imread(run / plot).shape[0] > 100
    series = read(run / doc["controllers"]["pole"]["bag"], ["force_state", "sim/contact_force", "effort_command"])
    assert len(series["force_state"].time) >= round((DURATION + 1.0) / 0.008)
    report = subprocess.run([sys.executable, "-m", "basesense.cli", "report", str(run)], capture_output=True,
                            text=True, check=True).stdout
    assert doc["partial"].startswith(f"shortened with --duration to {DURATION:g} s of the experiment's 20 s")
    assert "## force-step (partial run)" in report and "| pole |" in report and "(thesis 1.54)" not in report
