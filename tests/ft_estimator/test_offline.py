"""``basesense estimate``: CSV in -> CSV out reproduces the library, a rosbag2 (written here with
rosbags, version 9) works the same, and the error messages name the problem."""
import csv
import math

import numpy as np
import pytest
from rosbags.rosbag2 import Writer
from rosbags.typesys import Stores, get_typestore

from arm_sim.config import offline_config
from arm_sim.simulator import ArmSimulator
from basesense.estimate import WRENCH_COLUMNS, main
from ft_estimator import EstimatorConfig, TorqueEstimator, load_parameters

CONFIG = "config/puma550.yaml"
NS = 1_000_000_000


@pytest.fixture(scope="module")
def run():
    """120 samples of the PUMA moving under a sinusoidal command (friction, quantized encoders)."""
    cfg, model = offline_config(CONFIG, **{"sensor.noise_sigma": [0.2, 0.2, 0.2, 0.02, 0.02, 0.02],
                                           "sensor.offset": [1.0, -2.0, 3.0, 0.5, -0.5, 0.2]})
    sim = ArmSimulator(cfg)
    q0 = cfg.initial_positions
    samples = [sim.sample]
    for k in range(119):
        cmd = model.gravity_torque(q0) + 300 * (q0 - samples[-1].position) + np.array(
            [15 * math.sin(0.1 * k), 30 * math.sin(0.07 * k), 10 * math.cos(0.05 * k), 0, 0])
        samples.append(sim.advance(cmd))
    sim.close()
    return model, samples


def _write_csv(path, model, samples, extra=True):
    names = model.joint_names
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        header = ["time"] + [f"{j}.position" for j in names] + [f"{j}.velocity" for j in names] + WRENCH_COLUMNS
        w.writerow(header + (["comment"] if extra else []))
        for s in samples:
            w.writerow([repr(float(s.time))] + [repr(float(x)) for x in s.position] + [repr(float(x)) for x in s.velocity]
                       + [repr(float(x)) for x in s.wrench] + (["ignored"] if extra else []))


def _read_out(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    return rows[0], np.array([[float(x) for x in r] for r in rows[1:]])


def _close(data, expected, rel=1e-9):
    """The vectorised path (ft_estimator.batch) equals the per-sample library to rounding, per joint."""
    expected = np.asarray(expected)
    scale = np.maximum(np.abs(expected).max(axis=0), 1e-12)
    return bool(np.all(np.abs(data - expected) <= rel * scale))


def _library(model, samples, **config):
    est = TorqueEstimator(model, EstimatorConfig(**config))
    return np.array([est.output(est.update(s.time - samples[0].time, s.position, s.wrench)) for s in samples])


@pytest.mark.parametrize("mode", ["static", "tare", "dynamic"])
@pytest.mark.parametrize("per_sample", [False, True])
def test_csv_in_csv_out_reproduces_the_library(tmp_path, run, mode, per_sample, capsys):
    """Default: vectorised (ft_estimator.batch), equal to the per-sample library to rounding;
    --per-sample: the node's own loop, bit-identical (repr round trip)."""
    model, samples = run
    src, out = tmp_path / "samples.csv", tmp_path / "torques.csv"
    _write_csv(src, model, samples)
    args = ["--urdf", "puma550", "--input", str(src), "--output", str(out), "--mode", mode]
    assert main(args + (["--per-sample"] if per_sample else [])) == 0
    header, data = _read_out(out)
    assert header == ["time"] + [f"{j}.effort" for j in model.joint_names]
    assert np.array_equal(data[:, 0], [s.time for s in samples])
    expected = _library(model, samples, mode=mode)
    if per_sample:
        assert np.array_equal(data[:, 1:], expected)
    else:
        assert _close(data[:, 1:], expected)
    assert "120 samples" in capsys.readouterr().err


def test_csv_options_joints_params_and_remove_gravity(tmp_path, run):
    model, samples = run
    src, out = tmp_path / "samples.csv", tmp_path / "torques.csv"
    _write_csv(src, model, samples, extra=False)
    params = tmp_path / "identified.yaml"
    params.write_text("sensor:\n  offset: [1.0, -2.0, 3.0, 0.5, -0.5, 0.2]\n"
                      "links:\n  link_1: {mass: 12.5, com: [0.002, 0.03, 0.55], inertia: [0.2, 0, 0, 0.2, 0, 0.34]}\n")
    args = ["--urdf", "src/arm_description/urdf/puma550.urdf", "--input", str(src), "--output", str(out),
            "--joints", "joint_3,joint_2", "--params", str(params), "--remove-gravity", "--mode", "dynamic"]
    assert main(args) == 0
    header, data = _read_out(out)
    assert header == ["time", "joint_3.effort", "joint_2.effort"]
    est = TorqueEstimator(type(model)(model.urdf_xml), EstimatorConfig(mode="dynamic", remove_gravity=True,
                                                                       joints=("joint_3", "joint_2")),
                          parameters=load_parameters(params))
    expected = [est.output(est.update(s.time, s.position, s.wrench)) for s in samples]
    assert _close(data[:, 1:], expected)  # vectorised path (dynamic, svf)


def test_bag_in_csv_out(tmp_path, run):
    """A rosbag2 directory with joint_states and base_wrench (stamps as the sim publishes them, plus an
    extra joint in joint_states and one NaN wrench, which is skipped)."""
    model, samples = run
    ts = get_typestore(Stores.ROS2_JAZZY)
    JointState, WrenchStamped = ts.types["sensor_msgs/msg/JointState"], ts.types["geometry_msgs/msg/WrenchStamped"]
    Header, Time = ts.types["std_msgs/msg/Header"], ts.types["builtin_interfaces/msg/Time"]
    Wrench, Vector3 = ts.types["geometry_msgs/msg/Wrench"], ts.types["geometry_msgs/msg/Vector3"]
    bag = tmp_path / "run.bag_dir"
    names = model.joint_names + ["gripper"]
    nan_at = 50
    with Writer(bag, version=9) as writer:
        c_js = writer.add_connection("/joint_states", JointState.__msgtype__, typestore=ts)
        c_w = writer.add_connection("/base_wrench", WrenchStamped.__msgtype__, typestore=ts)
        for k, s in enumerate(samples):
            ns = int(round(s.time * 1e9)) + 5 * NS
            stamp = Time(sec=ns // NS, nanosec=ns % NS)
            js = JointState(header=Header(stamp=stamp, frame_id=""), name=names,
                            position=np.r_[s.position, 0.01], velocity=np.r_[s.velocity, 0.0], effort=np.zeros(6))
            w = s.wrench if k != nan_at else np.r_[math.nan, s.wrench[1:]]
            ws = WrenchStamped(header=Header(stamp=stamp, frame_id="base_ft_sensor"),
                               wrench=Wrench(force=Vector3(x=w[0], y=w[1], z=w[2]),
                                             torque=Vector3(x=w[3], y=w[4], z=w[5])))
            writer.write(c_js, ns, ts.serialize_cdr(js, JointState.__msgtype__))
            writer.write(c_w, ns + 1000, ts.serialize_cdr(ws, WrenchStamped.__msgtype__))
    out = tmp_path / "torques.csv"
    assert main(["--urdf", "puma550", "--input", str(bag), "--output", str(out), "--mode", "dynamic"]) == 0
    _, data = _read_out(out)
    kept = [s for k, s in enumerate(samples) if k != nan_at]
    assert len(data) == len(kept)
    assert np.allclose(data[:, 0], [s.time + 5 for s in kept], atol=1e-9)
    est = TorqueEstimator(model, EstimatorConfig(mode="dynamic"))
    expected = [est.output(est.update(round((s.time - samples[0].time) * 1e9) * 1e-9, s.position, s.wrench))
                for s in kept]
    # the batch path's contract (ft_estimator.batch): the per-sample estimate within 1e-9 relative; its
    # vectorised sums round differently by CPU (1e-11 relative on an AVX-512 machine)
    assert np.allclose(data[:, 1:], expected, rtol=1e-9, atol=1e-9)
    # a topic that is not in the bag
    code = main(["--urdf", "puma550", "--input", str(bag), "--output", str(out), "--wrench-topic", "/ft"])
    assert code == 1


def _error(tmp_path, capsys, text, args=()):
    src, out = tmp_path / "bad.csv", tmp_path / "out.csv"
    src.write_text(text)
    assert main(["--urdf", "puma550", "--input", str(src), "--output", str(out), *args]) == 1
    return capsys.readouterr().err


def test_error_messages(tmp_path, capsys):
    cols = ["time"] + [f"joint_{i}.position" for i in range(1, 6)] + WRENCH_COLUMNS
    good = ",".join(["0.0"] + ["0.1"] * 5 + ["1.0"] * 6)
    head = ",".join(cols)
    err = _error(tmp_path, capsys, ",".join(c for c in cols if c != "joint_3.position") + "\n")
    assert "basesense estimate: error:" in err and "missing column 'joint_3.position'" in err
    err = _error(tmp_path, capsys, head.replace("force.y,", "") + "\n")
    assert "missing column 'force.y'" in err
    err = _error(tmp_path, capsys, f"{head}\n{good}\n" + good.replace("0.0,", "0.008,", 1).replace("1.0", "abc", 1) + "\n")
    assert "line 3, column 'force.x': 'abc' is not a number" in err
    err = _error(tmp_path, capsys, f"{head}\n" + good.replace("0.1", "nan", 1) + "\n")
    assert "line 2, column 'joint_1.position': 'nan' is not a finite number" in err
    err = _error(tmp_path, capsys, f"{head},elbow.position\n{good},0\n")
    assert "column 'elbow.position': unknown joint 'elbow'" in err
    err = _error(tmp_path, capsys, f"{head}\n{good}\n{good}\n")
    assert "line 3, column 'time': 0.0 is not after the previous row's 0.0" in err
    err = _error(tmp_path, capsys, f"{head}\n{good}\n", ["--joints", "joint_1,wrist"])
    assert "unknown joints ['wrist']" in err
    err = _error(tmp_path, capsys, f"{head}\n{good}\n", ["--params", str(tmp_path / "none.yaml")])
    assert "parameter file not found" in err
    assert main(["--urdf", "robot9", "--input", "x.csv", "--output", "y.csv"]) == 1
    assert "unknown robot 'robot9'" in capsys.readouterr().err
    assert main(["--urdf", "puma550", "--input", str(tmp_path / "nothing"), "--output", "y.csv"]) == 1
    assert "does not exist" in capsys.readouterr().err


def test_implausible_samples_come_out_as_nan_and_are_counted(tmp_path, run, capsys):
    """Two samples out of range (Fz -1e7 N, Mz 1e6 N·m), as ft_estimator's plausibility checks reject
    them: NaN rows, counted on stderr, and not fed to the estimator (the other rows are the library
    fed the plausible samples only, the tare included); --no-plausibility uses every sample."""
    model, samples = run
    bad = {0: (2, -1e7), 60: (5, 1e6)}
    faulty = []
    for k, s in enumerate(samples):
        w = s.wrench.copy()
        if k in bad:
            w[bad[k][0]] = bad[k][1]
        faulty.append(type(s)(**{**s.__dict__, "wrench": w}))
    src, out = tmp_path / "samples.csv", tmp_path / "torques.csv"
    _write_csv(src, model, faulty)
    assert main(["--urdf", "puma550", "--input", str(src), "--output", str(out), "--mode", "tare"]) == 0
    err = capsys.readouterr().err
    assert "2 of 120 samples implausible (first: sample 0: range check: force.z = -1e+07 N beyond its limit" in err
    assert "120 samples, 2 implausible (NaN)" in err
    _, data = _read_out(out)
    assert np.isnan(data[[0, 60], 1:]).all() and not np.isnan(np.delete(data, [0, 60], axis=0)).any()
    good = [s for k, s in enumerate(faulty) if k not in bad]
    est = TorqueEstimator(model, EstimatorConfig(mode="tare"))
    expected = [est.output(est.update(s.time - samples[0].time, s.position, s.wrench)) for s in good]
    assert _close(np.delete(data, [0, 60], axis=0)[:, 1:], expected)
    assert main(["--urdf", "puma550", "--input", str(src), "--output", str(out), "--mode", "tare",
                 "--no-plausibility"]) == 0
    _, data = _read_out(out)
    assert not np.isnan(data).any() and "samples implausible" not in capsys.readouterr().err
    assert np.abs(data[1:, 1:]).max() > 1e5  # the bad first sample is then the tare
