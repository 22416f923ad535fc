"""basesense experiment / report: results schema, metrics, and one short end-to-end run over DDS."""
import json
import re
import signal
import subprocess
import sys

import matplotlib.image
import numpy as np
import pytest
import yaml

from experiments import metrics
from experiments import results
from experiments.plan import merge
from experiments.catalog import CATALOG
from experiments.series import read
from support.dds import pid_gone


def _doc():
    return {"schema": results.SCHEMA, "experiment": "x", "description": "d", "robot": "puma550", "seed": 1,
            "code_version": "abc", "started": "2026-12-13T00:00:00+00:00", "wall_time_s": 1.0, "parameters": {},
            "controllers": {"pd": {"metrics": {"rms_error": {"value": 0.1, "unit": "deg"}}, "samples": 10,
                                   "bag": "bags/pd", "params_files": []}},
            "thesis": {}, "comparisons": {"r": {"value": 2.0, "unit": "ratio"}}, "plots": []}


def test_results_schema_accepts_a_valid_document_and_names_each_problem():
    assert results.validate(_doc()) == []
    bad = _doc()
    del bad["seed"]
    bad["controllers"]["pd"]["metrics"]["rms_error"] = {"value": float("nan"), "unit": "deg"}
    bad["controllers"]["pd"]["samples"] = "ten"
    problems = results.validate(bad)
    assert "seed: missing" in problems
    assert any("rms_error.value must be a finite number" in p for p in problems)
    assert any("controllers.pd.samples: expected int" in p for p in problems)
    with pytest.raises(ValueError, match="does not match its schema"):
        results.write(bad, __import__("pathlib").Path("/nonexistent/results.json"))


def test_metrics_by_hand():
    m = metrics.tracking(np.radians([1.0, 1.0, 1.0, 1.0]), np.radians([1.0, 2.0, 1.0, 0.0]))
    assert m["rms_error"] == {"value": pytest.approx(np.sqrt(0.5)), "unit": "deg"}
    assert m["max_error"]["value"] == pytest.approx(1.0)
    angles = np.linspace(0, 2 * np.pi, 9)[:-1]
    pts = np.c_[np.cos(angles), np.sin(angles), np.zeros(8)] * 0.011
    r = metrics.radial(pts, np.zeros(3), 0.010, np.array([0, 0, 1.0]))
    assert r["radial_rms_error"]["value"] == pytest.approx(1.0) and r["radial_max_error"]["unit"] == "mm"
    assert metrics.ratio({"value": 3.0, "unit": "deg"}, {"value": 1.5, "unit": "deg"})["value"] == 2.0
    assert metrics.improvement({"value": 1.0, "unit": "deg"}, {"value": 0.23, "unit": "deg"})["value"] == \
        pytest.approx(77.0)
    with pytest.raises(ValueError, match="cannot compare"):
        metrics.ratio({"value": 1.0, "unit": "deg"}, {"value": 1.0, "unit": "mm"})


def test_circle_fit_finds_the_centre_of_an_arc():
    """A third of a tilted 15 mm circle (the Titan circle's first 120 s): the fit's centre, normal and
    the radial error of the arc itself (0) are exact; the points' mean, the old centre, lies
    r sin(60 deg) / (pi / 3) = 12.4 mm from the centre and gave the arc a radial "error" of its own."""
    r, c = 0.015, np.array([0.9, -0.2, 1.1])
    u, v = np.array([1.0, 0.0, 0.0]), np.array([0.0, np.cos(0.4), np.sin(0.4)])
    a = np.linspace(0.3, 0.3 + 2 * np.pi / 3, 500)
    arc = c + r * (np.outer(np.cos(a), u) + np.outer(np.sin(a), v))
    centre, normal, basis = metrics.circle_fit(arc)
    assert np.allclose(centre, c, atol=1e-12)
    assert abs(abs(normal @ np.cross(u, v)) - 1) < 1e-12 and np.allclose(basis @ normal, 0, atol=1e-12)
    assert metrics.radial(arc, centre, r, normal)["radial_max_error"]["value"] < 1e-9
    off = np.linalg.norm(arc.mean(axis=0) - c)
    assert off == pytest.approx(r * np.sin(np.pi / 3) / (np.pi / 3), rel=1e-3)
    assert metrics.radial(arc, arc.mean(axis=0), r, normal)["radial_max_error"]["value"] > 1.0  # mm
    full = c + r * (np.outer(np.cos(a * 3), u) + np.outer(np.sin(a * 3), v))  # the whole circle
    assert np.allclose(metrics.circle_fit(full)[0], c, atol=1e-12)


def test_parameter_merge_addresses_nested_names():
    base = {"gains": {"joint_1": {"kp": 1.0, "kd": 2.0}}, "robot": "puma550"}
    out = merge(base, {"gains.joint_1.kp": 5.0, "controller.joint_1": "pid"})
    assert out == {"gains": {"joint_1": {"kp": 5.0, "kd": 2.0}}, "robot": "puma550",
                   "controller": {"joint_1": "pid"}}
    assert base["gains"]["joint_1"]["kp"] == 1.0


def test_catalog_lists_every_experiment_of_the_issue():
    names = set(CATALOG)
    assert {"puma-torque-tracking", "puma-fine-triangle", "puma-circle", "titan-triangle-1.5",
            "titan-triangle-0.5", "titan-circle", "titan-payload"} <= names
    out = subprocess.run([sys.executable, "-m", "basesense.cli", "experiment", "--list"], capture_output=True,
                         text=True, check=True).stdout
    listed = [line.split()[0] for line in out.strip().splitlines()]
    # the catalog's DDS experiments, then the two offline ones the command runs itself
    assert listed == [*CATALOG, "contact-detection", "fault-campaign"] and "Table 2.1" in out


def test_experiment_errors_name_what_exists(tmp_path):
    r = subprocess.run([sys.executable, "-m", "basesense.cli", "experiment", "puma-fine", "--out", str(tmp_path)],
                       capture_output=True, text=True)
    assert r.returncode == 1 and "unknown experiment 'puma-fine'" in r.stderr and "puma-fine-triangle" in r.stderr
    r = subprocess.run([sys.executable, "-m", "basesense.cli", "experiment", "puma-fine-triangle", "--robot",
                        "titan2", "--out", str(tmp_path)], capture_output=True, text=True)
    assert r.returncode == 1 and "set up for puma550" in r.stderr and "titan-triangle-1.5" in r.stderr


@pytest.mark.slow
def test_short_experiment_run_writes_a_valid_run_folder(tmp_path):
    r = subprocess.run([sys.executable, "-m", "basesense.cli", "experiment", "puma-fine-triangle",
                        "--controller", "torque", "--duration", "2.0", "--seed", "3", "--out", str(tmp_path)],
                       capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr[-3000:]
    assert "[torque] sim" in r.stderr  # the progress line
    (run,) = list(tmp_path.glob("puma-fine-triangle-*"))
    doc = results.load(run / "results.json")
    assert doc["seed"] == 3 and doc["robot"] == "puma550"
    torque = doc["controllers"]["torque"]
    assert torque["metrics"]["rms_error"]["unit"] == "deg" and torque["metrics"]["rms_error"]["value"] < 0.05
    assert torque["samples"] >= 240  # 2 s at 8 ms
    for plot in doc["plots"]:
        image = matplotlib.image.imread(run / plot)
        assert image.shape[0] > 100 and image.shape[1] > 100
    for f in torque["params_files"]:
        assert (run / f).is_file()
    series = read(run / torque["bag"])
    for topic in ("joint_states", "base_wrench", "estimated_joint_torque", "effort_command", "controller_state"):
        assert len(series[topic].time) >= 240
    report = subprocess.run([sys.executable, "-m", "basesense.cli", "report", str(run)], capture_output=True,
                            text=True, check=True).stdout
    # 2 s of the experiment's 80: marked partial, the thesis' numbers (0.0013 deg) not beside it
    assert doc["partial"].startswith("shortened with --duration to 2 s of the experiment's")
    assert "| torque |" in report and "(partial run)" in report and "(thesis 0." not in report
    assert "![tracking_joint_1.png]" in report
    assert json.loads((run / "results.json").read_text())["schema"] == "experiments.results/1"


@pytest.mark.slow
def test_ctrl_c_stops_the_graph_and_closes_the_bag(tmp_path, processes, wait_for):
    """SIGINT during a run: exit 1 with the reason and the bag's path, every node ended (by the pids
    the launcher recorded), and the bag so far readable with every loop topic in it."""
    proc = processes.basesense("experiment", "puma-fine-triangle", "--controller", "pd", "--duration", "60",
                               "--out", str(tmp_path), name="experiment")

    def sim_time():  # the progress line: "[pd] sim   1.23 / 60.00 s"
        return max(map(float, re.findall(r"\[pd\] sim +([0-9.]+) /", proc.log.read_text())), default=0.0)

    wait_for(lambda: sim_time() > 1.0, 120, what="the loop to run for 1 s of sim time")
    (run,) = list(tmp_path.glob("puma-fine-triangle-*"))
    nodes = yaml.safe_load((run / "logs" / "pd" / "processes.yaml").read_text())["nodes"]
    pids = [n["pid"] for n in nodes.values()]
    for pid in pids:
        processes.watch(pid)
    assert processes.stop(proc, signal.SIGINT, timeout=60) == 1
    out = proc.log.read_text()
    assert "pd: interrupted at sim time" in out and "the bag so far closed" in out, out[-2000:]
    assert "Traceback" not in out, out[-3000:]
    assert all(pid_gone(pid) for pid in pids)
    status = json.loads((run / "status.json").read_text())  # what `basesense report` names it by
    assert status["status"] == "interrupted" and status["reason"].startswith("pd: interrupted at sim time")
    series = read(run / "bags" / "pd")
    for topic in ("joint_states", "base_wrench", "effort_command", "controller_state"):
        assert len(series[topic].time) > 100, topic


def test_bad_arguments_leave_no_run_folder(tmp_path):
    """Everything checkable is checked before the run folder exists: nothing is left behind."""
    for args, message in ((["puma-fine-triangle", "--controller", "nosuch"],
                           "experiment puma-fine-triangle has no controller ['nosuch']; it has ['pd', 'pid', 'torque']"),
                          (["force-resolution", "--duration", "0.5"], "holds no ladder"),
                          (["puma-fine-triangle", "--duration", "-1"], "--duration must be > 0 s, got -1.0")):
        r = subprocess.run([sys.executable, "-m", "basesense.cli", "experiment", *args, "--out", str(tmp_path)],
                           capture_output=True, text=True)
        assert r.returncode == 1 and message in r.stderr and "Traceback" not in r.stderr, r.stderr
        assert list(tmp_path.iterdir()) == [], args


def test_a_run_that_fails_before_its_first_output_removes_its_folder(tmp_path, monkeypatch):
    from basesense import experiment
    from basesense.ros_env import CommandError

    def fails(plan, run_dir, topics=None):
        raise CommandError(f"{plan.controller}: the graph did not come up")

    monkeypatch.setattr(experiment, "run_checked", fails)
    with pytest.raises(CommandError, match="pd: the graph did not come up"):
        experiment.run_experiment("puma-fine-triangle", None, ["pd"], 1, tmp_path)
    assert list(tmp_path.iterdir()) == []

    def fails_later(plan, run_dir, topics=None):
        (run_dir / "bags" / plan.controller).mkdir(parents=True)
        (run_dir / "bags" / plan.controller / "metadata.yaml").write_text("x")
        raise CommandError(f"{plan.controller}: interrupted at sim time 1.00 s")

    monkeypatch.setattr(experiment, "run_checked", fails_later)
    with pytest.raises(CommandError):
        experiment.run_experiment("puma-fine-triangle", None, ["pd"], 1, tmp_path)
    (run,) = tmp_path.iterdir()  # what it wrote is kept, with the reason it ended
    assert json.loads((run / "status.json").read_text()) == {
        "status": "failed", "reason": "pd: interrupted at sim time 1.00 s"}


def _run_folder(root, name, doc):
    run = root / name
    run.mkdir()
    (run / "results.json").write_text(json.dumps(doc))
    return run


def test_report_marks_a_partial_run_and_leaves_the_thesis_out(tmp_path):
    from basesense.report import newest_runs, report

    doc = _doc()
    doc.update(experiment="puma-fine-triangle", thesis={"source": "Table 2.1",
               "controllers": {"pd": {"rms_error": 0.048}}, "comparisons": {"r": 37.0}})
    complete = report([_run_folder(tmp_path, "a-20261201-000000", dict(doc, partial=None))], None)
    assert "(thesis 0.048)" in complete and "| r | 2 ratio | 37 |" in complete and "partial" not in complete

    reason = "shortened with --duration to 2 s of the experiment's 80 s: not comparable with the thesis"
    text = report([_run_folder(tmp_path, "b-20261201-000000", dict(doc, partial=reason))], None)
    assert "## puma-fine-triangle (partial run)" in text
    assert f"**Partial run**: {reason}." in text
    assert "thesis 0.048" not in text and "37" not in text and "| r | 2 ratio |" in text

    # a results.json written before `partial` existed: judged by its duration against the catalog's
    old = dict(doc, parameters={"duration_s": 2.0})
    text = report([_run_folder(tmp_path, "c-20261201-000000", old)], None)
    assert "(partial run)" in text and f"ran 2 s of the experiment's {CATALOG['puma-fine-triangle'].duration:g} s" in text
    assert "thesis 0.048" not in text

    # a newer run that ended without results is named, not reported
    root = tmp_path / "runs"
    root.mkdir()
    _run_folder(root, "puma-fine-triangle-20261201-000000", dict(doc, partial=None))
    unfinished = root / "puma-fine-triangle-20261202-000000"
    unfinished.mkdir()
    (unfinished / "status.json").write_text(json.dumps({"status": "interrupted", "reason": "pd: interrupted at "
                                                         "sim time 3.00 s"}))
    text = report(newest_runs(root), None)
    assert ("A newer run `puma-fine-triangle-20261202-000000` has no results (interrupted: pd: interrupted at "
            "sim time 3.00 s); not reported.") in text


def test_results_schema_checks_partial():
    assert results.validate(dict(_doc(), partial="shortened")) == []
    assert results.validate(dict(_doc(), partial=None)) == []
    assert results.validate(dict(_doc(), partial=3)) == [
        "partial: expected null or the reason (a non-empty string), got 3"]
