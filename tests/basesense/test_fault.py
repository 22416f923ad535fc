"""``basesense fault``: scenario files checked with one message naming file and key (never a traceback),
and ``fault kill`` finding a node of a launched graph by its launcher's processes.yaml, killing it by pid,
and refusing a pid that no longer runs the recorded command."""
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml

from basesense.cli import main

ROOT = Path(__file__).resolve().parents[2]


def _bad(tmp_path, text):
    path = tmp_path / "scenario.yaml"
    path.write_text(text)
    return path


def test_check_prints_the_timeline_of_every_shipped_scenario(capsys):
    files = sorted(str(p) for p in (ROOT / "config" / "faults").glob("*.yaml") if not p.name.endswith(".graph.yaml"))
    assert main(["fault", "check", *files]) == 0
    out = capsys.readouterr().out
    assert "offset-0: offset, +50 N·m on torque.z, from t = 2 s, for 1 s" in out
    assert "kill_node-0: kill_node, node ft_estimator, from t = 2 s, to the end" in out


@pytest.mark.parametrize("text, message", [
    ("faults: [{class: offset, onset: 1, duration: 1, axis: torque.w, size: 2}]",
     "faults[0].axis: 'torque.w' is not an axis; axes are force.x"),
    ("faults: [{class: offset, onset: 1, duration: 1, axis: torque.z}]", "faults[0]: class offset needs size"),
    ("seed: 1\nfaults:\n  - class: spike\n    onset: 1\n    axis: force.z\n    size: 1e7\n",
     "faults[0].size: expected a number, got '1e7' (YAML reads 1e7 as text: write 1.0e+7)"),
    ("faults: [{class: offset, onset: 1", "line 1, column 34: not valid YAML (expected ',' or '}'"),
])
@pytest.mark.parametrize("command", ["check", "run"])
def test_a_bad_scenario_is_one_message_naming_the_file_and_key(tmp_path, capsys, text, message, command):
    path = _bad(tmp_path, text)
    assert main(["fault", command, str(path)]) == 1
    err = capsys.readouterr().err
    assert err.startswith(f"basesense fault: error: {path}: ") and message in err
    assert len(err.strip().splitlines()) == 1


def test_a_missing_scenario_is_named(tmp_path, capsys):
    assert main(["fault", "check", str(tmp_path / "nope.yaml")]) == 1
    assert "scenario file" in capsys.readouterr().err


@pytest.fixture
def sleeper(tmp_path):
    """A process recorded in a launcher-style processes.yaml (name ``sleeper``), ended by pid."""
    command = [sys.executable, "-c", "import time; time.sleep(60)"]
    proc = subprocess.Popen(command)
    run_dir = tmp_path / "launch-x"
    run_dir.mkdir()
    doc = {"domain_id": 7, "graph": None, "nodes": {"sleeper": {"full_name": "/sleeper", "pid": proc.pid,
                                                                "returncode": None, "log": "x", "command": command}}}
    (run_dir / "processes.yaml").write_text(yaml.safe_dump(doc))
    yield proc, run_dir
    if proc.poll() is None:
        proc.kill()
    proc.wait(10)


def test_kill_sends_sigkill_to_the_named_node_of_the_graph(sleeper, capsys):
    proc, run_dir = sleeper
    assert main(["fault", "kill", "sleeper", "--run-dir", str(run_dir)]) == 0
    assert proc.wait(5) == -signal.SIGKILL
    assert f"killed /sleeper (pid {proc.pid})" in capsys.readouterr().out


def test_kill_finds_the_newest_graph_under_runs(sleeper, capsys, monkeypatch):
    proc, run_dir = sleeper
    monkeypatch.chdir(run_dir.parent.parent)
    (run_dir.parent.parent / "runs").mkdir()
    run_dir.rename(run_dir.parent.parent / "runs" / run_dir.name)
    assert main(["fault", "kill", "/sleeper"]) == 0
    assert proc.wait(5) == -signal.SIGKILL


def test_kill_refuses_a_pid_that_runs_another_command_now(sleeper, capsys):
    proc, run_dir = sleeper
    doc = yaml.safe_load((run_dir / "processes.yaml").read_text())
    doc["nodes"]["sleeper"]["command"] = ["/usr/bin/some_node", "--ros-args"]  # the pid was reused
    (run_dir / "processes.yaml").write_text(yaml.safe_dump(doc))
    assert main(["fault", "kill", "sleeper", "--run-dir", str(run_dir)]) == 1
    err = capsys.readouterr().err
    assert "no running node '/sleeper'" in err and "running nodes: none" in err
    time.sleep(0.2)
    assert proc.poll() is None


def test_kill_names_what_is_missing(tmp_path, capsys):
    assert main(["fault", "kill", "ft_estimator", "--run-dir", str(tmp_path)]) == 1
    assert "no processes.yaml" in capsys.readouterr().err
    (tmp_path / "processes.yaml").write_text("nodes: 3\n")
    assert main(["fault", "kill", "ft_estimator", "--run-dir", str(tmp_path)]) == 1
    assert "not a launcher's processes.yaml" in capsys.readouterr().err


def test_run_checks_the_nodes_to_kill_before_starting(tmp_path, sleeper, capsys):
    _, run_dir = sleeper
    path = _bad(tmp_path, "faults: [{class: kill_node, onset: 1, node: ft_estimator}]")
    assert main(["fault", "run", str(path), "--run-dir", str(run_dir)]) == 1
    err = capsys.readouterr().err
    assert "no running node '/ft_estimator'" in err and "/sleeper" in err
