"""The live identification node: start-up errors with the reason (fast), the graph file (fast), and the
acceptance run (slow): arm_sim (lockstep, PUMA 550, noise and encoder quantization off) +
joint_controller (Table 2.1 PD gains, trajectory.type setpoint) + identification (mode mass, 12 stops)
as separate processes; the written base parameters against the URDF truth mapped through the file's
own grouping coefficients, and the progress messages."""
from __future__ import annotations

import math
import subprocess
import time
from pathlib import Path

import numpy as np
import pytest
import yaml

ROOT = Path(__file__).resolve().parents[2]
STOPS = 12


def _executable() -> str:
    from ament_index_python.packages import get_package_prefix

    return str(Path(get_package_prefix("identification")) / "lib" / "identification" / "identification")


def _run_node(args, tmp_path, timeout=60):
    from basesense.ros_env import reserve_domain_id, ros_child_env

    with reserve_domain_id() as domain:
        return subprocess.run([_executable(), "--ros-args", *args], env=ros_child_env(domain.domain_id),
                              cwd=tmp_path, capture_output=True, text=True, timeout=timeout, check=False)


@pytest.mark.parametrize("args, reason", [
    (["-p", "mass.stops:=4"], "mass.stops = 4: too few poses: 4 stops for 12 base parameters"),
    (["-p", "mass.joints:=[joint_1, joint_9, joint_3]"], "mass.joints: unknown joint(s) ['joint_9']"),
    (["-p", "mass.lower:=[-5.5, -0.6, -1.5]"], "mass.lower[0] = -5.5 rad (-315.13 deg) for joint_1 is outside "
                                               "its URDF limits"),
    (["-p", "mode:=inertial", "-p", "inertial.held_joints:=[joint_3, joint_1]", "-p",
      "inertial.held_positions:=[0.0, 0.0]"], "joint(s) ['joint_1'] are in both inertial.joints and"),
])
def test_start_up_errors_name_the_problem(args, reason, tmp_path):
    """Before anything moves: status 2 and the reason (the library's own message for too few stops)."""
    proc = _run_node(["--params-file", str(ROOT / "config/identification.yaml"), *args], tmp_path)
    assert proc.returncode == 2, proc.stdout + proc.stderr
    assert reason in proc.stderr, proc.stderr


def test_graph_file_loads():
    from basesense.graph import Graph

    graph = Graph.load(ROOT / "config/identify_mass.graph.yaml")
    assert [n.name for n in graph.nodes] == ["arm_sim", "joint_controller", "identification"]
    ctl = graph.node("joint_controller")
    assert ctl.parameters["trajectory.type"] == "setpoint" and ctl.parameters["controller.joint_1"] == "pd"
    ident = graph.node("identification")
    assert ident.parameters["mode"] == "mass" and ident.parameters["start_service"] == "/arm_sim/start"
    assert graph.node("arm_sim").parameters["autostart"] is False
    for node in graph.nodes:
        assert all(p.is_file() for p in node.params_files), node.params_files
        assert Path(node.command()[0]).is_file()


def grouped_truth(doc: dict, model) -> np.ndarray:
    """The URDF's standard parameters (sensor offset 0) through the file's own coefficients."""
    from identification.parameters import ParameterSpace

    space = ParameterSpace.from_model(model, "mass", offsets=True)
    true = dict(zip(space.names, space.true_vector(model)))
    return np.array([sum(c * true[name] for name, c in p["coefficients"].items()) for p in doc["base_parameters"]])


def live_run(tmp_path, identification: dict, timeout: float = 600.0) -> dict:
    """arm_sim (lockstep, PUMA 550, sensor noise and encoder quantization off, waiting for
    /arm_sim/start) + joint_controller (Table 2.1 PD gains, trajectory.type setpoint) + identification
    (``identification`` parameters over config/identification.yaml), one process each; waits until the
    identification node exits. Returns exit codes, its log, the ~/progress statuses and timings."""
    from diagnostic_msgs.msg import DiagnosticArray
    from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy

    from basesense.graph import Graph
    from basesense.launch import LaunchedGraph
    from basesense.ros_env import RosSession

    graph = Graph.from_dict({
        "env": {"RCUTILS_COLORIZED_OUTPUT": "0"},
        "nodes": [
            {"package": "arm_sim", "executable": "arm_sim", "name": "arm_sim",
             "params_files": ["puma550.yaml"],
             "parameters": {"autostart": False, "encoder_resolution": [0.0] * 5,
                            "sensor": {"noise_sigma": [0.0] * 6}}},
            {"package": "joint_controllers", "executable": "joint_controller", "name": "joint_controller",
             "params_files": ["controllers/puma550_table2_1.yaml"],
             "parameters": {"controller": {"joint_1": "pd"},
                            "trajectory": {"type": "setpoint", "setpoint": {"wait": True}}}},
            {"package": "identification", "executable": "identification", "name": "identification",
             "params_files": ["identification.yaml"],
             "parameters": {"start_service": "/arm_sim/start", **identification}},
        ]}, base_dir=ROOT / "config")
    progress: list = []
    qos = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL)
    t0 = time.monotonic()
    with LaunchedGraph(graph, run_dir=tmp_path / "logs") as launched:
        t_up = time.monotonic() - t0
        ident = launched.processes["identification"]
        with RosSession("test_live", launched.domain_id) as session:
            session.node.create_subscription(DiagnosticArray, "/identification/progress",
                                             lambda msg: progress.append(msg.status[0]), qos)
            # lockstep: the run's wall time is the machine's load (64 s at CI load, above 100 s at load 19)
            finished = session.spin_until(lambda: not all(p.alive() for p in launched.processes.values()), timeout)
        t_run = time.monotonic() - t0 - t_up
        others = {n: p.alive() for n, p in launched.processes.items() if n != "identification"}
    codes = launched.returncodes
    log = ident.log_path.read_text()
    assert finished, f"the identification did not finish within {timeout:g} s of wall time:\n{log[-3000:]}"
    assert codes["identification"] == 0, log
    assert all(others.values()), f"a node died: {others}; codes {codes}"
    assert codes["arm_sim"] == 0 and codes["joint_controller"] == 0, codes
    return {"log": log, "progress": progress, "t_up": t_up, "t_run": t_run,
            "values": [dict((kv.key, kv.value) for kv in s.values) for s in progress]}


@pytest.mark.slow
def test_live_mass_identification(tmp_path):
    from arm_description import urdf_path
    from arm_description.model import ArmModel

    output = tmp_path / "out" / "mass.yaml"
    run = live_run(tmp_path, {"mode": "mass", "output": str(output), "settle_time": 0.5, "min_move_time": 0.8,
                              "max_speed": 1.0, "mass": {"stops": STOPS, "average_time": 0.25}})
    progress, log = run["progress"], run["log"]
    print(f"\nlive mass identification: graph up in {run['t_up']:.1f} s, run {run['t_run']:.1f} s (wall)")
    doc = yaml.safe_load(output.read_text())
    assert doc["kind"] == "mass" and doc["data"]["stops"] == STOPS
    assert doc["data"]["moving_joints"] == ["joint_1", "joint_2", "joint_3"]
    assert set(doc["data"]["fixed_joints"]) == {"joint_4", "joint_5"}
    model = ArmModel.from_urdf(urdf_path("puma550"))
    truth = grouped_truth(doc, model)
    values = np.array([p["value"] for p in doc["base_parameters"]])
    err = values - truth
    scale = np.abs(truth).max()  # the total mass, 55.45 kg
    for p, t, e in zip(doc["base_parameters"], truth, err):
        print(f"  {p['name']:<28} value {p['value']:>12.8g} truth {t:>12.8g} error {e:>10.3g}")
    print(f"  max |error| {np.abs(err).max():.3g} = {np.abs(err).max() / scale:.3g} of the largest; "
          f"condition number {doc['condition_number']:.4g}")
    # Noise off, encoders exact, the arm at rest (true stiction holds joints 1-3; the frictionless wrist
    # settles on its PD with exact gravity feed-forward): each averaged wrench is the static wrench of
    # the measured pose, so the fit is exact up to what is left of the wrist's settling motion
    assert np.all(np.abs(err) <= 1e-6 * scale + 1e-6 * np.abs(truth)), err
    assert doc["condition_number_scaled"] < 50
    assert output.with_suffix(".png").is_file() and output.with_suffix(".csv").is_file()
    assert doc["round_trip"]["max_relative_mismatch"] < 1e-9 and not doc.get("warnings"), doc.get("warnings")

    # basesense identify mass with default flags on the node's own CSV: the node's stops and parameters
    from basesense.identify import main

    again = tmp_path / "again.yaml"
    assert main(["mass", "--urdf", "puma550", "--input", str(output.with_suffix(".csv")), "--output", str(again)]) == 0
    cli = yaml.safe_load(again.read_text())
    assert cli["data"]["stops"] == STOPS and cli["data"]["samples"] == doc["data"]["samples"]
    assert [p["expression"] for p in cli["base_parameters"]] == [p["expression"] for p in doc["base_parameters"]]
    cli_values = np.array([p["value"] for p in cli["base_parameters"]])
    assert np.abs(cli_values - values).max() <= 1e-9 * scale, cli_values - values

    phases = run["values"]
    running = [p for p in phases if p["phase"] == "running"]
    assert running, [s.message for s in progress]
    assert {int(p["steps"]) for p in running} == {STOPS}
    assert sorted({int(p["step"]) for p in running}) == list(range(1, STOPS + 1)), "stop k of N, every k"
    percents = [float(p["percent"]) for p in running]
    assert percents == sorted(percents) and 0 <= percents[0] < 20 and percents[-1] > 80
    assert phases[-1]["phase"] == "done" and float(phases[-1]["percent"]) == 100.0
    assert "condition number" in progress[-1].message
    assert "done: 12 base parameters, condition number" in log and "stop 12/12" in log


@pytest.mark.slow
def test_live_inertial_identification(tmp_path):
    """Smoke test of mode inertial (not an accuracy benchmark: 10 s of data, a 40-evaluation excitation):
    the thesis' set-up (joints 1-2 move, 3-5 held), the run completes and the parameters are close."""
    from arm_description import urdf_path
    from arm_description.model import ArmModel
    from experiments.ident_thesis import normalized_errors
    from identification.parameters import ParameterSpace

    output = tmp_path / "out" / "inertial.yaml"
    run = live_run(tmp_path, {"mode": "inertial", "output": str(output), "settle_time": 0.5,
                              "inertial": {"periods": 2}, "excitation": {"max_evals": 40}})
    print(f"\nlive inertial identification: graph up in {run['t_up']:.1f} s, run {run['t_run']:.1f} s (wall)")
    doc = yaml.safe_load(output.read_text())
    assert doc["kind"] == "inertial" and doc["method"]["structure"] == "full"
    assert doc["data"]["moving_joints"] == ["joint_1", "joint_2"]
    assert doc["data"]["fixed_joints"]["joint_3"] == pytest.approx(-142.1 * math.pi / 180, abs=0.01)
    assert doc["data"]["duration"] == pytest.approx(10.0, abs=0.02)
    assert doc["method"]["excitation"]["period"] == pytest.approx(5.0)
    model = ArmModel.from_urdf(urdf_path("puma550"))
    space = ParameterSpace.from_model(model, "inertial", offsets=True)
    true = dict(zip(space.names, space.true_vector(model)))
    truth = np.array([sum(c * true[n] for n, c in p["coefficients"].items()) for p in doc["base_parameters"]])
    values = np.array([p["value"] for p in doc["base_parameters"]])
    err = normalized_errors(values, truth)
    print(f"  {len(values)} base parameters, condition number {doc['condition_number']:.4g}; normalized errors "
          f"max {err.max():.4f}; validation {doc['validation']['relative_rms_error']}")
    assert err.max() < 0.02
    assert max(doc["validation"]["relative_rms_error"].values()) < 0.05
    assert run["values"][-1]["phase"] == "done"
    assert any(v["phase"] == "running" and "excitation" in s.message for v, s in zip(run["values"], run["progress"]))
