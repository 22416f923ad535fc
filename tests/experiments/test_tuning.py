"""The tuning procedure on a small budget: the found limit is really unstable, 75 % of it is stable;
the YAML it writes is a valid params file for the joint_controller node."""
import subprocess
import sys

import numpy as np
import pytest
import yaml

from experiments import twin as harness
from joint_controllers.config import joint_configs, offline_values
from experiments.tuning import EXPERIMENTS, Candidate, Tuning, make_setup, sweep, trial, write

DURATION = 3.0  # s of test motion per trial (the committed tuning uses the experiment's 6 s)


@pytest.fixture(scope="module")
def setup():
    return make_setup(EXPERIMENTS["table2_1"])


@pytest.fixture(scope="module")
def torque_sweep(setup):
    return sweep(setup, Candidate("torque", "pd", "k_int"), budget=7, duration=DURATION)


def test_small_budget_sweep_finds_a_real_limit(setup, torque_sweep):
    sw = torque_sweep
    assert len(sw.trials) == 8, "budget + 1 verification trial"
    gains = [t.gain for t in sw.trials[:-1]]
    assert gains[:5] == pytest.approx([1.25, 5.0, 20.0, 80.0, 320.0]), "x4 from K_int T = 0.01"
    assert sw.limit == min(t.gain for t in sw.trials[:-1] if t.verdict == "unstable")
    assert sw.tuned == pytest.approx(0.75 * sw.limit) and sw.verified
    # re-run independently: the limit is unstable, 75 % of it stable
    at_limit = trial(setup, Candidate("torque", "pd", "k_int"), sw.limit, DURATION)
    assert at_limit.verdict == "unstable", at_limit
    at_tuned = trial(setup, Candidate("torque", "pd", "k_int"), sw.tuned, DURATION)
    assert at_tuned.verdict == "stable", at_tuned
    assert at_tuned.at_limit == 0.0 and at_tuned.max_error_deg < 0.1


def test_written_yaml_is_a_node_params_file(setup, torque_sweep, tmp_path):
    out, record = write(Tuning(setup, [torque_sweep], 7, "pytest"), tmp_path / "puma550_test.yaml")
    values, model = offline_values(str(out))
    configs = joint_configs(values, model)
    assert configs[0].law == "torque" and configs[0].gains.k_int == pytest.approx(torque_sweep.tuned, rel=1e-5)
    o = setup.outer[0]
    assert configs[0].gains.kp == pytest.approx(o.kp, rel=1e-5) and configs[0].gains.kd == pytest.approx(o.kd, rel=1e-5)
    assert values["trajectory.type"] == "triangle" and values["trajectory.joints"] == ["joint_1"]
    rec = yaml.safe_load(record.read_text())
    assert [t["verdict"] for t in rec["sweeps"][0]["trials"]] == [t.verdict for t in torque_sweep.trials]
    assert "# Sweep record" in out.read_text()
    # rcl's own params-file parser accepts it
    import rclpy
    ctx = rclpy.Context()
    rclpy.init(context=ctx, args=["x", "--ros-args", "--params-file", str(out)])
    rclpy.shutdown(context=ctx)


def test_cli_runs_with_a_progress_line(tmp_path):
    out = tmp_path / "cli.yaml"
    p = subprocess.run([sys.executable, "-m", "experiments.tuning", "--robot", "puma550", "--joint", "joint_1",
                        "--budget", "2", "--duration", "0.4", "--out", str(out)], capture_output=True, text=True,
                       timeout=120)
    assert "[tuning] pid/ki trial 1/2" in p.stdout and "[tuning] wrote" in p.stdout, p.stdout + p.stderr
    assert out.exists() and out.with_name("cli.sweep.yaml").exists()


def test_twin_estimate_is_eq_2_10_tare_and_exact_for_joint_1(setup):
    """The twin's torque estimate is ft_estimator's tare mode with remove_gravity (what the DDS runs
    use): for joint 1 (no proximal moving body) it is the transmitted torque minus the tare's gravity."""
    est = harness.tare_estimator(setup.model)
    assert est.config.mode == "tare" and est.config.remove_gravity
    sim = setup.sim
    s = sim.reset(setup.q0)
    est.update(0.0, s.position, s.wrench)
    for k in range(50):
        s = sim.advance(setup.model.gravity_torque(s.position) + [12 * np.sin(0.2 * k), 0, 0, 0, 0])
    g0 = setup.model.gravity_torque(setup.q0)
    tau = est.output(est.update(s.time, s.position, s.wrench))
    assert tau[0] == pytest.approx(s.transmitted[0] - g0[0], rel=1e-8, abs=1e-9)
