"""``basesense launch`` and the LaunchedGraph API, end to end over DDS."""

from __future__ import annotations

import os
import re
import signal

import pytest
import yaml

from basesense.graph import Graph
from basesense.launch import LaunchedGraph, LaunchError
from basesense.ros_env import RosSession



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
