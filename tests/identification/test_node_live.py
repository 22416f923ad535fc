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


# ------------------------------------------------------------------------------ offline pieces
def test_quintic_moves_and_their_duration():
    from identification.node import move_duration, quintic

    q0, q1 = np.array([0.0, 1.0]), np.array([0.5, 0.0])
    D = move_duration(q1 - q0, max_speed=0.5, max_acceleration=2.0, min_time=0.1)
    assert D == pytest.approx(1.875 * 1.0 / 0.5)  # the speed limit binds for 1 rad
    t = np.linspace(0, D, 2001)
    q = np.array([quintic(q0, q1, D, x)[0] for x in t])
    v = np.array([quintic(q0, q1, D, x)[1] for x in t])
    assert np.allclose(q[0], q0) and np.allclose(q[-1], q1) and np.allclose(v[[0, -1]], 0)
    assert np.abs(v).max() <= 0.5 + 1e-9 and np.abs(np.diff(v, axis=0) / np.diff(t)[:, None]).max() <= 2.0 + 1e-3
    assert np.allclose(np.gradient(q, t, axis=0)[5:-5], v[5:-5], atol=1e-5), "velocity = d/dt position"
    assert move_duration(np.zeros(2), 0.5, 2.0, 0.7) == 0.7
    assert move_duration(np.array([0.01]), 10.0, 2.0, 0.0) == pytest.approx(math.sqrt(5.7735 * 0.01 / 2.0))


def test_program_runs_segments_on_sample_time():
    from identification.node import NS, Program, Sample, Segment

    T = 0.008
    a, b = np.zeros(2), np.array([0.1, -0.2])
    prog = Program([Segment("move", 0.4, a, b, label="move"), Segment("hold", 0.2, b, tag=("settle", 0)),
                    Segment("hold", 0.1, b, tag=("stop", 0), label="avg")])
    assert prog.total == pytest.approx(0.7)
    out, percents = [], []
    for k in range(200):
        sample = Sample(int(round((5.0 + k * T) * NS)), np.zeros(2), None, np.zeros(6))
        d = prog.step(sample, T)
        if d is None:
            break
        out.append(d)
        percents.append(prog.percent(sample.stamp))
    done = [(seg.tag, len(samples)) for seg, samples in prog.completed]
    assert done == [((), 50), (("settle", 0), 25), (("stop", 0), 13)]
    assert prog.done and k == 88
    assert np.allclose(out[0][0], a) and np.allclose(out[1][0], quintic_at(a, b, 0.4, T)), "the program's time"
    assert np.allclose(out[60][0], b) and not out[60][1].any()
    assert percents == sorted(percents) and percents[-1] > 95


def test_settling_waits_for_the_moving_joints_to_be_still():
    """rest_gate: settle_time first, then rest_time below rest_speed on the gated joints only (the
    wrist, not gated, may chatter); a settling segment with it ends early or times out."""
    from identification.node import NS, Program, Sample, Segment, rest_gate

    T = 0.008
    gate = rest_gate([0], settle_time=0.2, rest_time=0.1, rest_speed=1e-4)

    def samples(speed_of_joint_0, n, t0=0.0):
        return [Sample(int(round((t0 + k * T) * NS)), np.zeros(2), np.array([speed_of_joint_0(k), 0.01]),
                       np.zeros(6)) for k in range(n)]

    assert not gate(samples(lambda k: 0.0, 20)), "settle_time not over"
    assert gate(samples(lambda k: 0.0, 27)), "still for 0.2 s; the wrist (not gated) moves"
    assert not gate(samples(lambda k: 1e-3 if k > 20 else 0.0, 40)), "joint 0 still creeping"
    assert gate(samples(lambda k: 1e-3 if k < 20 else 0.0, 40)), "still over the last 0.1 s"
    assert not gate(samples(lambda k: 1e-3 if k < 29 else 0.0, 40))
    assert not gate(samples(lambda k: 0.0, 27), 0.08) and gate(samples(lambda k: 0.0, 37), 0.08), \
        "the arm follows the program 0.08 s later: settle_time counts from then"
    prog = Program([Segment("hold", 5.0, np.zeros(2), tag=("settle", 0), until=gate, expected=0.2),
                    Segment("hold", 0.05, np.zeros(2), tag=("stop", 0))])
    assert prog.total == pytest.approx(0.25)
    for s in samples(lambda k: 1e-3 if k < 50 else 0.0, 200):
        if prog.step(s, T) is None:
            break
    (settle, a), (_, b) = prog.completed
    assert len(a) == 50 + 13 and not settle.timed_out and len(b) == 7
    prog = Program([Segment("hold", 0.3, np.zeros(2), until=gate, expected=0.2)])
    for s in samples(lambda k: 1e-3, 100):
        if prog.step(s, 2 * T) is None:
            break
    assert prog.completed[0][0].timed_out and len(prog.completed[0][1]) == 40, "limit: duration + lead"


def quintic_at(q0, q1, D, t):
    from identification.node import quintic

    return quintic(q0, q1, D, t)[0]


def test_joint_box_checks(puma):
    from identification.node import SetupError, _joint_box, parse_axes

    values = {"mass.joints": ["joint_1", "joint_2"], "mass.held_joints": ["joint_4"],
              "mass.lower": [-1.0, -0.5], "mass.upper": [1.0, 0.5], "mass.held_positions": [0.2]}
    idx, lo, hi, held = _joint_box(puma, "mass", values)
    assert idx == [0, 1] and held == {3: 0.2} and np.allclose(lo, [-1, -0.5]) and np.allclose(hi, [1, 0.5])
    bad = [({"mass.upper": [1.0, 3.0]}, "mass.upper[1] = 3 rad (171.89 deg) for joint_2 is outside its URDF limits"),
           ({"mass.lower": [1.0, -0.5]}, "mass.lower[0] = 1 must be below mass.upper[0] = 1"),
           ({"mass.lower": [-1.0]}, "one value per mass.joints"),
           ({"mass.held_joints": ["wrist"]}, "mass.held_joints: unknown joint(s) ['wrist']"),
           ({"mass.joints": ["joint_1", "joint_1"]}, "names a joint twice"),
           ({"mass.held_positions": [5.0]}, "mass.held_positions[0] = 5 rad")]
    for change, reason in bad:
        with pytest.raises(SetupError) as err:
            _joint_box(puma, "mass", {**values, **change})
        assert reason in str(err.value)
    assert parse_axes("all") is None and parse_axes("moments") == ("mx", "my")
    assert parse_axes("MX, fz") == ("mx", "fz")
    with pytest.raises(SetupError, match="mass.axes"):
        parse_axes("mx,zz")


def test_stops_from_windows():
    from identification.node import NS, Sample, stops_from_windows

    rng = np.random.default_rng(0)
    windows = [[Sample(int((k + 0.008 * i) * NS), np.full(2, k) + 1e-6 * i, None, k + rng.normal(0, 0.1, 6))
                for i in range(20)] for k in range(3)]
    stops = stops_from_windows(windows, ["a", "b"], "test")
    assert len(stops) == 3 and np.all(stops.count == 20)
    assert np.allclose(stops.position[:, 0], [0, 1, 2], atol=1e-4)
    assert np.allclose(stops.wrench.mean(axis=1), [0, 1, 2], atol=0.1)
    assert np.all((stops.scatter > 0.03) & (stops.scatter < 0.2))
    assert np.allclose(stops.time[1], [1.0, 1.0 + 0.008 * 19])


def grouped_truth(doc: dict, model) -> np.ndarray:
    """The URDF's standard parameters (sensor offset 0) through the file's own coefficients."""
    from identification.parameters import ParameterSpace

    space = ParameterSpace.from_model(model, "mass", offsets=True)
    true = dict(zip(space.names, space.true_vector(model)))
    return np.array([sum(c * true[name] for name, c in p["coefficients"].items()) for p in doc["base_parameters"]])


def live_run(tmp_path, identification: dict, timeout: float = 100.0) -> dict:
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
            session.spin_until(lambda: not all(p.alive() for p in launched.processes.values()), timeout)
        t_run = time.monotonic() - t0 - t_up
        others = {n: p.alive() for n, p in launched.processes.items() if n != "identification"}
    codes = launched.returncodes
    log = ident.log_path.read_text()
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
