"""``basesense identify mass|inertial`` on CSVs and bags written here: the same numbers as the
library, the YAML the estimator loads, plots, reports and clear errors."""
import numpy as np
import pytest
import yaml

from ident_helpers import inertial_data
from identification.data import read_csv, write_bag, write_csv
from identification.mass import find_stops, identify_mass, thesis_poses
from experiments.ident_sim import make_sim, rest_stops


@pytest.fixture(scope="module")
def mass_data():
    sim, cfg, model = make_sim(None, robot="puma550", **{"sensor.noise_sigma": [0, 0, 0, 0.5, 0.5, 0.5], "seed": 5})
    poses, _ = thesis_poses(model, 50)
    ds = rest_stops(sim, poses, 40)
    vposes, _ = thesis_poses(model, 30, seed=9)
    vds = rest_stops(sim, vposes, 40)
    sim.close()
    return model, ds, vds


def _values(doc):
    return np.array([p["value"] for p in doc["base_parameters"]])


def test_identify_mass_csv_and_bag(tmp_path, mass_data, capsys):
    from basesense.identify import main

    model, ds, vds = mass_data
    write_csv(tmp_path / "mass.csv", ds, extra={"unrelated.column": np.zeros(len(ds))})
    write_csv(tmp_path / "val.csv", vds)
    write_bag(tmp_path / "mass_bag", ds)
    lib = identify_mass(model, find_stops(read_csv(tmp_path / "mass.csv", model.joint_names)))
    out, png, md = tmp_path / "p.yaml", tmp_path / "p.png", tmp_path / "p.md"
    assert main(["mass", "--urdf", "puma550", "--input", str(tmp_path / "mass.csv"), "--output", str(out),
                 "--plot", str(png), "--validate", str(tmp_path / "val.csv"), "--report", str(md)]) == 0
    doc = yaml.safe_load(out.read_text())
    assert np.abs(_values(doc) - lib.values).max() <= 1e-9 * np.abs(lib.values).max()
    assert [p["expression"] for p in doc["base_parameters"]] == lib.expressions
    assert doc["data"]["stops"] == 50 and doc["data"]["samples"] == 50 * 40
    assert doc["condition_number"] == pytest.approx(lib.lsq.condition_number)
    assert len(doc["sensor"]["offset"]) == 6 and len(doc["sensor"]["calibration_matrix"]) == 36
    assert set(doc["links"]) == {"base_ft_sensor", "link_1", "link_2", "link_3", "link_4", "link_5"}
    for entry in doc["links"].values():
        assert set(entry) == {"mass", "com", "inertia"} and len(entry["com"]) == 3 and len(entry["inertia"]) == 6
    assert doc["validation"]["rms_error"]["mx"] < 0.2
    assert png.stat().st_size > 10000 and "Physical consistency" in md.read_text()
    assert "Grouped parameters suffice for" in out.read_text().split("kind:")[0]
    text = capsys.readouterr().out
    assert "validation (validation data)" in text
    # the bag gives the same
    out2 = tmp_path / "bag.yaml"
    assert main(["mass", "--urdf", "puma550", "--input", str(tmp_path / "mass_bag"), "--output", str(out2)]) == 0
    assert np.abs(_values(yaml.safe_load(out2.read_text())) - lib.values).max() <= 1e-9 * np.abs(lib.values).max()


def test_identify_mass_applies_a_calibration(tmp_path, mass_data):
    """Readings through a coupling matrix and offset, corrected by --calibration: same result."""
    from basesense.identify import main

    model, ds, _ = mass_data
    rng = np.random.default_rng(3)
    S = np.eye(6) + rng.normal(0, 0.02, (6, 6))
    o = rng.normal(0, 5, 6)
    raw = ds.select(slice(None))
    raw.wrench = ds.wrench @ S.T + o
    write_csv(tmp_path / "raw.csv", raw)
    write_csv(tmp_path / "clean.csv", ds)
    (tmp_path / "cal.yaml").write_text(yaml.safe_dump({"sensor": {
        "offset": o.tolist(), "calibration_matrix": np.linalg.inv(S).ravel().tolist()}}))
    a, b = tmp_path / "a.yaml", tmp_path / "b.yaml"
    assert main(["mass", "--urdf", "puma550", "--input", str(tmp_path / "raw.csv"), "--output", str(a),
                 "--calibration", str(tmp_path / "cal.yaml")]) == 0
    assert main(["mass", "--urdf", "puma550", "--input", str(tmp_path / "clean.csv"), "--output", str(b)]) == 0
    da, db = yaml.safe_load(a.read_text()), yaml.safe_load(b.read_text())
    assert np.abs(_values(da) - _values(db)).max() < 1e-8
    C = np.array(da["sensor"]["calibration_matrix"]).reshape(6, 6)
    assert np.abs(C - np.linalg.inv(S)).max() < 1e-12


def test_identify_errors(tmp_path, mass_data, capsys):
    from basesense.identify import main

    model, ds, _ = mass_data
    path = tmp_path / "m.csv"
    write_csv(path, ds)
    text = path.read_text().replace("joint_3.position", "joint_three.position", 1)
    (tmp_path / "bad.csv").write_text(text)
    args = ["--urdf", "puma550", "--output", str(tmp_path / "o.yaml")]
    assert main(["mass", "--input", str(tmp_path / "bad.csv")] + args) == 1
    assert "column 'joint_three.position': unknown joint 'joint_three'" in capsys.readouterr().err
    (tmp_path / "short.csv").write_text(path.read_text().replace("joint_3.position", "joint_3.pos", 1))
    assert main(["mass", "--input", str(tmp_path / "short.csv")] + args) == 1
    assert "missing column 'joint_3.position'" in capsys.readouterr().err
    few = ds.select(slice(0, 3 * 40))
    write_csv(tmp_path / "few.csv", few)
    assert main(["mass", "--input", str(tmp_path / "few.csv")] + args) == 1
    assert "too few poses: 3 stops" in capsys.readouterr().err
    assert main(["mass", "--input", str(tmp_path / "nothere.csv")] + args) == 1
    assert "nothere.csv: no such samples CSV" in capsys.readouterr().err
    assert main(["mass", "--input", str(path), "--urdf", "nosuchrobot", "--output", str(tmp_path / "o.yaml")]) == 1
    assert "unknown robot" in capsys.readouterr().err
    assert main(["mass", "--input", str(path), "--axes", "mx,foo"] + args) == 1
    assert "unknown axes" in capsys.readouterr().err


def test_identify_inertial_csv_and_bag(tmp_path, puma, capsys):
    """Synthetic smooth data (point sampling): CSV + static CSV, and a bag, through the command."""
    from basesense.identify import main
    from identification.data import Dataset
    from identification.excitation import random_excitation
    from experiments.ident_thesis import thesis_setup
    from identification.inertial import identify_inertial

    moving, fixed, lo, hi = thesis_setup(puma)
    traj = random_excitation(puma, moving, fixed, amplitude=1.2, period=5.0, harmonics=4, seed=1)
    t = np.arange(0.0, 10.0, 0.008)
    q, qd, qdd = traj(t)
    W = np.array([puma.base_wrench(a, b, c) for a, b, c in zip(q, qd, qdd)])
    S = np.array([puma.base_wrench(a, 0 * b, 0 * c) for a, b, c in zip(q, qd, qdd)])
    ds = Dataset(t, puma.joint_names, q, W)
    st = Dataset(t, puma.joint_names, q, S)
    write_csv(tmp_path / "dyn.csv", ds)
    write_csv(tmp_path / "static.csv", st)
    write_bag(tmp_path / "dyn_bag", ds)
    write_bag(tmp_path / "static_bag", st)
    lib = identify_inertial(puma, read_csv(tmp_path / "dyn.csv", puma.joint_names),
                            read_csv(tmp_path / "static.csv", puma.joint_names), sampling="point")
    for dyn, static in (("dyn.csv", "static.csv"), ("dyn_bag", "static_bag")):
        out = tmp_path / f"{dyn}.yaml"
        assert main(["inertial", "--urdf", "puma550", "--input", str(tmp_path / dyn), "--static",
                     str(tmp_path / static), "--output", str(out), "--sampling", "point",
                     "--plot", str(tmp_path / "i.png")]) == 0
        doc = yaml.safe_load(out.read_text())
        assert np.abs(_values(doc) - lib.values).max() <= 1e-9 * np.abs(lib.values).max()
        assert doc["method"]["structure"] == "dynamic" and len(doc["base_parameters"]) == 12
        assert doc["data"]["fixed_joints"]["joint_3"] == pytest.approx(np.radians(-142.1))
    err = capsys.readouterr().err
    assert "identify inertial:" in err and "samples (100%)" in err
    # too few samples for the parameters
    write_csv(tmp_path / "short.csv", ds.select(slice(0, 5)))
    assert main(["inertial", "--urdf", "puma550", "--input", str(tmp_path / "short.csv"),
                 "--output", str(tmp_path / "s.yaml")]) == 1


@pytest.mark.slow
def test_identify_inertial_command_on_simulator_data(tmp_path):
    """The thesis experiment's CSVs (encoder positions, base wrench) through the command: the same
    parameters as the library and the validation within 5 %."""
    from basesense.identify import main
    from identification.data import Dataset
    from identification.inertial import identify_inertial

    data = inertial_data(friction=True)
    ds, vds = data["ds"], data["vds"]
    write_csv(tmp_path / "id.csv", ds)
    write_csv(tmp_path / "id_static.csv", Dataset(ds.time, ds.joint_names, ds.position, data["static"]))
    write_csv(tmp_path / "val.csv", vds)
    write_csv(tmp_path / "val_static.csv", Dataset(vds.time, vds.joint_names, vds.position, data["vstatic"]))
    out = tmp_path / "inertial.yaml"
    assert main(["inertial", "--urdf", "puma550", "--input", str(tmp_path / "id.csv"),
                 "--static", str(tmp_path / "id_static.csv"), "--validate", str(tmp_path / "val.csv"),
                 "--validate-static", str(tmp_path / "val_static.csv"), "--sensor-bandwidth", "30",
                 "--output", str(out), "--plot", str(tmp_path / "fig49.png"), "--no-progress"]) == 0
    doc = yaml.safe_load(out.read_text())
    lib = identify_inertial(data["model"], ds, data["static"], sampling="sensor", sensor_bandwidth=30.0)
    assert np.abs(_values(doc) - lib.values).max() <= 1e-6 * np.abs(lib.values).max()
    assert max(doc["validation"]["relative_rms_error"].values()) < 0.05


def test_chain_identify_mass_then_static_estimator(tmp_path):
    """`basesense identify mass` on static poses of an arm that differs from its URDF (2 kg payload,
    sensor offset), then ft_estimator in static mode with the YAML: the static torques of joints
    1-3 on other poses within 1e-6 (noise off); the wrist (held during the experiment) is not."""
    from arm_description import urdf_path
    from arm_description.model import ArmModel
    from basesense.identify import main
    from ft_estimator import EstimatorConfig, TorqueEstimator, load_parameters

    offset = [2.0, -1.0, 25.0, 0.5, -0.3, 0.1]
    sim, cfg, model = make_sim(None, robot="puma550", **{"sensor.noise_sigma": [0.0] * 6, "sensor.offset": offset,
                                                        "encoder_resolution": [0.0] * 5,
                                                        "payload.mass": 2.0, "payload.attached": True})
    poses, _ = thesis_poses(model, 50)
    write_csv(tmp_path / "stops.csv", rest_stops(sim, poses, 5))
    out = tmp_path / "identified.yaml"
    assert main(["mass", "--urdf", "puma550", "--input", str(tmp_path / "stops.csv"), "--output", str(out)]) == 0
    est = TorqueEstimator(ArmModel.from_urdf(urdf_path("puma550")), EstimatorConfig(mode="static"),
                          parameters=load_parameters(out))
    truth = ArmModel.from_urdf(urdf_path("puma550"))
    truth.add_point_mass("payload", 2.0)
    rng = np.random.default_rng(8)
    wrist = 0.0
    for k in range(15):
        q = np.array([rng.uniform(-4.7, -1.6), rng.uniform(-0.6, 1.5), rng.uniform(-1.6, 0.0), 0.0, 0.0])
        sim.world.reset(q)
        reading = sim.world.step_static(q).base_wrench + np.array(offset)
        tau = est.output(est.update(0.008 * k, q, reading))
        expected = truth.gravity_torque(q)
        assert np.abs(tau[:3] - expected[:3]).max() <= 1e-6 * np.abs(expected[:3]).max()
        wrist = max(wrist, np.abs(tau[3:] - expected[3:]).max())
    assert wrist > 1e-3
    doc = yaml.safe_load(out.read_text())
    assert doc["determined"]["static_torque"]["joint_4"] is False
    sim.close()
