"""``basesense launch`` and the LaunchedGraph API, end to end over DDS; the nodes end with the launcher
even when it is SIGKILLed (also the graph of ``basesense experiment``)."""

from __future__ import annotations

import os
import re
import signal
import threading
import time
from pathlib import Path

import pytest
import yaml

from basesense.graph import Graph
from basesense.launch import LaunchedGraph, LaunchError
from basesense.ros_env import RosSession

ROOT = Path(__file__).resolve().parents[2]


def pid_alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    return True

TWO_NODES = """
env: {RCUTILS_COLORIZED_OUTPUT: "0"}
nodes:
  - {package: bs_fixture, executable: talker, name: talker, parameters: {gain: 2.5}}
  - {package: bs_fixture, executable: listener, name: listener}
"""


def _graph_file(tmp_path) -> str:
    path = tmp_path / "graph.yaml"
    path.write_text(TWO_NODES)
    return str(path)


def _node_pids(run_dir) -> dict[str, int]:
    data = yaml.safe_load((run_dir / "processes.yaml").read_text())
    return {name: node["pid"] for name, node in data["nodes"].items()}


@pytest.mark.slow
def test_launch_comes_up_and_sigint_leaves_no_process(tmp_path, ros_env, processes, wait_for):
    run_dir = tmp_path / "run"
    launcher = processes.basesense("launch", _graph_file(tmp_path), "--run-dir", str(run_dir),
                                   "--domain-id", str(ros_env.domain_id), name="launch")
    wait_for(lambda: "all 2 nodes are up" in launcher.log.read_text(), 60, what="graph up")
    pids = _node_pids(run_dir)
    for pid in pids.values():
        processes.watch(pid)
        assert pid_alive(pid)
    with RosSession("test", ros_env.domain_id) as session:
        assert session.wait_for_nodes(["/talker", "/listener"], 20) == []

    assert processes.stop(launcher, signal.SIGINT) == 0
    for name, pid in pids.items():
        with pytest.raises(ProcessLookupError):
            os.kill(pid, 0)
    out = launcher.log.read_text()
    assert f"ROS_DOMAIN_ID={ros_env.domain_id}" in out
    assert "[talker] [INFO]" in out and "talker up, gain 2.500" in out  # prefixed output
    assert "SIGINT received; stopping the graph" in out
    assert "talker up, gain 2.500" in (run_dir / "talker.log").read_text()  # per-node log
    assert yaml.safe_load((run_dir / "processes.yaml").read_text())["nodes"]["talker"][
        "returncode"] == 0


@pytest.mark.slow
def test_launch_sigterm_stops_everything(tmp_path, ros_env, processes, wait_for):
    run_dir = tmp_path / "run"
    launcher = processes.basesense("launch", _graph_file(tmp_path), "--run-dir", str(run_dir),
                                   "--domain-id", str(ros_env.domain_id), name="launch")
    wait_for(lambda: "all 2 nodes are up" in launcher.log.read_text(), 60, what="graph up")
    pids = _node_pids(run_dir)
    for pid in pids.values():
        processes.watch(pid)
    assert processes.stop(launcher, signal.SIGTERM) == 0
    assert not [pid for pid in pids.values() if pid_alive(pid)]
    assert "SIGTERM received" in launcher.log.read_text()


@pytest.mark.slow
def test_when_a_node_dies_the_launcher_stops_the_rest_and_names_it(tmp_path, ros_env, processes,
                                                                    cli, wait_for):
    # No --domain-id: the launcher picks and prints one.
    run_dir = tmp_path / "run"
    launcher = processes.basesense("launch", _graph_file(tmp_path), "--run-dir", str(run_dir),
                                   name="launch")
    wait_for(lambda: "all 2 nodes are up" in launcher.log.read_text(), 60, what="graph up")
    for pid in _node_pids(run_dir).values():
        processes.watch(pid)
    out = launcher.log.read_text()
    domain = int(re.search(r"ROS_DOMAIN_ID=(\d+)", out).group(1))
    assert 1 <= domain <= 101
    # Make the listener exit with code 3 on its next message.
    result = cli("param", "set", "/listener", "exit_after", "1", "--domain-id", str(domain),
                 "--timeout", "20")
    assert result.returncode == 0, result.stderr
    assert launcher.wait(60) == 1
    out = launcher.log.read_text()
    assert "node '/listener' (pid" in out and "exited (exit code 3); stopping the graph" in out
    assert "basesense launch: error: node '/listener' failed (exit code 3)" in out
    assert not [pid for pid in _node_pids(run_dir).values() if pid_alive(pid)]
    assert yaml.safe_load((run_dir / "processes.yaml").read_text())["nodes"]["listener"][
        "returncode"] == 3


@pytest.mark.slow
def test_launched_graph_api(tmp_path, ros_env):
    graph = Graph.load(_graph_file(tmp_path))
    with LaunchedGraph(graph, run_dir=tmp_path / "run", domain_id=ros_env.domain_id) as launched:
        assert launched.domain_id == ros_env.domain_id
        assert launched.env["ROS_DOMAIN_ID"] == str(ros_env.domain_id)
        pids = launched.pids
        assert set(pids) == {"talker", "listener"}
        launched.check()
        with RosSession("test", launched.domain_id) as session:
            assert session.wait_for_nodes(["/talker", "/listener"], 20) == []
        os.kill(pids["talker"], signal.SIGKILL)
        dead = launched.wait(timeout=20)
        assert dead is not None and dead.name == "talker"
        with pytest.raises(LaunchError, match=r"node '/talker' exited \(killed by SIGKILL") as err:
            launched.check()
        assert err.value.node == "talker" and err.value.returncode == -signal.SIGKILL
    assert launched.returncodes["listener"] == 0
    assert not [pid for pid in pids.values() if pid_alive(pid)]


@pytest.mark.slow
def test_node_not_discoverable_in_time_is_named_and_stopped(tmp_path, ros_env):
    graph = Graph.from_dict({"nodes": [
        {"package": "bs_fixture", "executable": "talker"},
        {"package": "bs_fixture", "executable": "sleeper"},  # never joins the ROS graph
    ]})
    launched = LaunchedGraph(graph, run_dir=tmp_path / "run", domain_id=ros_env.domain_id,
                             ready_timeout=8.0, stop_timeouts=(1.0, 3.0, 2.0))
    with pytest.raises(LaunchError) as err:
        launched.start()
    assert "node(s) /sleeper did not appear in the ROS graph" in str(err.value)
    assert "within 8 s" in str(err.value) and "sleeper.log" in str(err.value)
    assert not [pid for pid in launched.pids.values() if pid_alive(pid)]
    # the sleeper ignores SIGINT: it took SIGTERM
    assert launched.returncodes["sleeper"] == -signal.SIGTERM
    assert "sleeper ignoring SIGINT" in (tmp_path / "run" / "sleeper.log").read_text()


# ------------------------------------------------------------------ the launcher killed
ORPHAN_BOUND = 1.0  # s: no node may be left this long after its launcher was SIGKILLed


def _sigkill_leaves_no_node(launcher, pids: dict[str, int], bound: float = ORPHAN_BOUND) -> dict[str, float]:
    """SIGKILL ``launcher`` (a Popen), then poll ``pids`` (a zombie counts as gone) and fail for any
    still there ``bound`` s after the kill; the seconds until each was gone."""
    from support.dds import pid_gone

    os.kill(launcher.pid, signal.SIGKILL)
    killed_at = time.monotonic()
    assert launcher.wait(5) == -signal.SIGKILL
    gone: dict[str, float] = {}
    while len(gone) < len(pids) and time.monotonic() < killed_at + bound:
        for name, pid in pids.items():
            if name not in gone and pid_gone(pid):
                gone[name] = time.monotonic() - killed_at
        time.sleep(0.01)
    left = {name: pid for name, pid in pids.items() if name not in gone and not pid_gone(pid)}
    for pid in left.values():  # not to leave them behind: the failure is reported below
        os.kill(pid, signal.SIGKILL)
    assert not left, f"still running {bound:g} s after the launcher's SIGKILL: {left}"
    print("gone after the launcher's SIGKILL (s):", {n: round(t, 3) for n, t in gone.items()})
    return gone


ARM_GRAPH = """
env: {RCUTILS_COLORIZED_OUTPUT: "0"}
nodes:
  - {package: arm_sim, executable: arm_sim, name: arm_sim, params_files: [%(root)s/config/puma550.yaml],
     parameters: {mode: realtime}}
  - {package: ft_estimator, executable: ft_estimator, name: ft_estimator,
     params_files: [%(root)s/config/ft_estimator.yaml]}
  - {package: joint_controllers, executable: joint_controller, name: joint_controller,
     params_files: [%(root)s/config/controllers/puma550_table2_1.yaml]}
  - {package: bs_fixture, executable: talker, name: talker}
"""


@pytest.mark.slow
def test_sigkill_of_the_launcher_leaves_no_node_after_one_second(tmp_path, ros_env, processes, wait_for):
    """The issue's case: arm_sim (realtime), ft_estimator and joint_controller under `basesense launch`,
    plus a plain rclpy node (the fixture talker: only the kernel's PR_SET_PDEATHSIG ends it). After
    SIGKILL of the launcher every node is gone within 1 s, checked by pid."""
    graph = tmp_path / "arm.graph.yaml"
    graph.write_text(ARM_GRAPH % {"root": ROOT})
    run_dir = tmp_path / "run"
    launcher = processes.basesense("launch", str(graph), "--run-dir", str(run_dir),
                                   "--domain-id", str(ros_env.domain_id), name="launch")
    wait_for(lambda: "all 4 nodes are up" in launcher.log.read_text(), 90, what="graph up")
    pids = _node_pids(run_dir)
    assert all(pid_alive(pid) for pid in pids.values())
    _sigkill_leaves_no_node(launcher, pids)


@pytest.mark.slow
def test_sigkill_of_basesense_experiment_leaves_no_node_after_one_second(tmp_path, processes, wait_for):
    """The same for the graph of `basesense experiment` (lockstep, started by the experiment process)."""
    proc = processes.basesense("experiment", "puma-fine-triangle", "--controller", "pd", "--duration", "60",
                               "--out", str(tmp_path), name="experiment")

    def sim_time():  # the progress line: "[pd] sim   1.23 / 60.00 s"
        return max(map(float, re.findall(r"\[pd\] sim +([0-9.]+) /", proc.log.read_text())), default=0.0)

    wait_for(lambda: sim_time() > 0.5, 120, what="the loop to run for 0.5 s of sim time")
    (run,) = list(tmp_path.glob("puma-fine-triangle-*"))
    pids = _node_pids(run / "logs" / "pd")
    assert set(pids) == {"arm_sim", "ft_estimator", "joint_controller"}
    _sigkill_leaves_no_node(proc, pids)


@pytest.mark.slow
def test_nodes_started_from_a_short_lived_thread_outlive_it(tmp_path, ros_env):
    """PR_SET_PDEATHSIG fires when the forking thread exits: the launcher forks from a thread of its own,
    so a graph started from a worker thread that has ended keeps running."""
    graph = Graph.load(_graph_file(tmp_path))
    launched = LaunchedGraph(graph, run_dir=tmp_path / "run", domain_id=ros_env.domain_id)
    worker = threading.Thread(target=launched.start)
    worker.start()
    worker.join(90)
    try:
        assert launched.pids and not worker.is_alive()
        with RosSession("test", launched.domain_id) as session:
            assert session.wait_for_nodes(["/talker", "/listener"], 20) == []
            session.spin_for(1.0)
        launched.check()  # raises if a node died
    finally:
        launched.stop()
    assert launched.returncodes == {"talker": 0, "listener": 0}


COMPOSED = """
env: {RCUTILS_COLORIZED_OUTPUT: "0"}
nodes:
  - {package: arm_sim, executable: arm_sim, name: arm_sim, params_files: [%(root)s/config/puma550.yaml],
     parameters: {autostart: false}, process: loop}
  - {package: ft_estimator, executable: ft_estimator, name: ft_estimator, process: loop,
     parameters: {robot: puma550, mode: tare}}
  - {package: joint_controllers, executable: joint_controller, name: joint_controller}
"""


@pytest.mark.slow
def test_process_groups_and_compose_run_nodes_together_and_stop_cleanly(tmp_path, ros_env):
    """A ``process:`` group is one process holding its nodes, each under its own name and its own
    parameters; ``compose`` puts the rest in one more; both stop cleanly. (That a composed lockstep
    graph gives the same samples as three processes: tests/basesense/test_experiment_twin.py, whose
    experiments run composed.)"""
    from experiments.paths import config_root

    path = tmp_path / "graph.yaml"
    path.write_text(COMPOSED % {"root": config_root()})
    for compose, groups in ((False, {"loop": {"arm_sim", "ft_estimator"}, "joint_controller": {"joint_controller"}}),
                            (True, {"loop": {"arm_sim", "ft_estimator"}, "graph": {"joint_controller"}})):
        run = tmp_path / f"run-{compose}"
        with LaunchedGraph(Graph.load(path), run_dir=run, domain_id=ros_env.domain_id, compose=compose) as launched:
            pids = launched.pids
            assert {g: {n for n, p in launched.processes.items() if p.name == g} for g in groups} == groups
            assert pids["arm_sim"] == pids["ft_estimator"] != pids["joint_controller"]
            with RosSession("test", launched.domain_id) as session:
                assert session.wait_for_nodes(["/arm_sim", "/ft_estimator", "/joint_controller"], 20) == []
        assert set(launched.returncodes.values()) == {0}, launched.returncodes
        assert not [pid for pid in pids.values() if pid_alive(pid)]
        nodes = yaml.safe_load((run / "processes.yaml").read_text())["nodes"]
        assert nodes["arm_sim"]["process"] == nodes["ft_estimator"]["process"] == "loop"
        assert "arm_sim: puma550" in (run / "loop.log").read_text()


@pytest.mark.slow
def test_compose_refuses_a_node_that_runs_its_own_loop(tmp_path, ros_env):
    graph = Graph.from_dict({"nodes": [
        {"package": "arm_sim", "executable": "arm_sim", "parameters": {"mode": "free"}},
        {"package": "ft_estimator", "executable": "ft_estimator"}]})
    launched = LaunchedGraph(graph, run_dir=tmp_path / "run", domain_id=ros_env.domain_id, compose=True)
    with pytest.raises(LaunchError, match=r"process 'graph' \(nodes /arm_sim, /ft_estimator\) exited \(exit code 2\)"):
        launched.start()
    assert "mode 'free' runs its own loop" in (tmp_path / "run" / "graph.log").read_text()


@pytest.mark.slow
@pytest.mark.parametrize("compose", [False, True], ids=["own-process", "composed"])
def test_a_misspelt_parameter_in_a_graph_fails_the_launch_naming_node_and_nearest_name(
        tmp_path, ros_env, cli, compose):
    """rclpy would ignore ``mdoe`` and run the node on its default mode: the node refuses it at
    start-up and the launcher fails naming the node, the parameter and the nearest declared one."""
    path = tmp_path / "graph.yaml"
    path.write_text("nodes:\n  - {package: ft_estimator, executable: ft_estimator, parameters: {mdoe: tare}}\n")
    result = cli("launch", str(path), "--run-dir", str(tmp_path / "run"), "--domain-id",
                 str(ros_env.domain_id), *(["--compose"] if compose else []), timeout=120)
    assert result.returncode == 1, result.stdout + result.stderr
    assert "basesense launch: error: node '/ft_estimator'" in result.stderr, result.stderr
    # it may die before the graph came up (its log's tail is shown) or after (its errors are)
    assert re.search(r"(exited|failed) \(exit code 2\)", result.stderr), result.stderr
    assert "[ft_estimator]: unknown parameter 'mdoe' (did you mean 'mode'?)" in result.stderr
    assert "Traceback" not in result.stdout + result.stderr


def test_a_graph_naming_a_missing_params_file_fails_before_starting_anything(tmp_path, ros_env, cli):
    path = tmp_path / "graph.yaml"
    path.write_text("nodes:\n  - {package: bs_fixture, executable: talker, params_files: [talker.yaml]}\n")
    result = cli("launch", str(path), "--run-dir", str(tmp_path / "run"), "--domain-id", str(ros_env.domain_id))
    assert result.returncode == 1
    assert result.stderr == (f"basesense launch: error: {path}: nodes[0].params_files[0]: params file "
                             f"'{tmp_path.resolve() / 'talker.yaml'}' does not exist\n")
    assert not (tmp_path / "run").exists()
