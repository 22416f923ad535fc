"""`basesense experiment` over DDS (three node processes in lockstep, its own ROS_DOMAIN_ID) gives the
metrics of its offline twin (tests/support/twin.py): the lockstep loop is deterministic, so the DDS run
and the offline run of the same plan agree bit for bit. This is what lets
tests/experiments/test_targets_offline.py speak for the DDS experiments.

Two cases: the headline puma-fine-triangle (all three controllers), and the Titan path with the most
parts: titan-payload's torque_pd_payload_accepted (hydraulic valve, 7 ms, the payload, the 10 s hold left
out of the measures, the estimator's re-tare at 5 s, the estimated payload accepted by ft_estimator and
joint_controller as payload.* parameters). What could differ: the DDS graph runs the real
ft_estimator node (the twin its tare form, the same A(q)(w - w_tare) in another order of operations),
the floating point of params written to YAML and read back, and the trajectory time (the twin uses
the node's nanosecond stamps). A lost or duplicated sample, a wrong gains section or an override the
twin does not apply would show as a difference far above the tolerance."""
import os
import subprocess
import sys

import pytest

from experiments import results
from experiments.paths import config_root
from experiments.twin_catalog import offline
from support.shared_runs import Run

ROOT = config_root()

pytestmark = pytest.mark.slow

REL = 1e-6  # relative tolerance on each metric (measured: bit-identical, 0.0, in both cases)
CASES = [("puma-fine-triangle", None, {"pd", "pid", "torque"}),
         ("titan-payload", "torque_pd_payload_accepted", {"torque_pd_payload_accepted"})]


@pytest.mark.parametrize("name,controller,expected", CASES, ids=[c[0] for c in CASES])
def test_dds_experiment_equals_its_offline_twin(tmp_path, shared_runs, name, controller, expected):
    env = dict(os.environ, ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST", BASESENSE_ROOT=str(ROOT))
    only = ["--controller", controller] if controller else []
    r = subprocess.run([sys.executable, "-m", "basesense.cli", "experiment", name, *only, "--out", str(tmp_path)],
                       capture_output=True, text=True, timeout=900, env=env, cwd=ROOT)
    assert r.returncode == 0, r.stderr[-3000:]
    (run,) = list(tmp_path.glob(f"{name}-*"))
    doc = results.load(run / "results.json")
    assert set(doc["controllers"]) == expected
    # the twins are runs of tests/experiments/test_targets_offline.py too: made once per session
    twins = shared_runs.run_all({ctrl: Run(offline, (name, ctrl)) for ctrl in doc["controllers"]})
    worst = 0.0
    for ctrl, entry in doc["controllers"].items():
        twin = twins[ctrl]
        if isinstance(twin, Exception):
            raise twin
        assert entry["samples"] == twin["samples"], (ctrl, entry["samples"], twin["samples"])
        for metric in ("rms_error", "max_error"):
            dds = entry["metrics"][metric]["value"]
            rel = abs(dds - twin[metric]) / abs(twin[metric])
            worst = max(worst, rel)
            assert rel <= REL, f"{ctrl} {metric}: DDS {dds:.6g} vs offline {twin[metric]:.6g} ({rel:.2e} rel)"
    print(f"\n{name}: DDS vs offline twin, worst relative difference {worst:.2e}")
    if name == "puma-fine-triangle":  # the comparisons follow from the metrics
        pid_over = doc["comparisons"]["pid_over_torque_rms"]["value"]
        m = doc["controllers"]
        assert pid_over == pytest.approx(m["pid"]["metrics"]["rms_error"]["value"]
                                         / m["torque"]["metrics"]["rms_error"]["value"], rel=1e-9)
