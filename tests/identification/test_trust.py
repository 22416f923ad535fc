"""Identification you can trust: the written file reproduces what it reports (round trip, checked
with an independent Pinocchio model built from the file), physically consistent links by
construction (the SDP of Wensing, Kim and Slotine 2017), standard deviations true to the noise
(Monte Carlo), outliers, stop detection and sampling defaults that fit the data, loud warnings and
``--strict``."""
from __future__ import annotations

import numpy as np
import pytest
import yaml

from arm_description import urdf_path
from experiments.ident_thesis import thesis_setup
from ident_helpers import model_of, oracle_model, oracle_wrench, synthetic_motion
from identification.excitation import random_excitation
from identification.pipeline import InertialOptions, MassOptions, Outputs, StrictError, identify_inertial_data

NOISE = [0.5, 0.5, 0.5, 0.05, 0.05, 0.05]  # N, N·m: the thesis' sensor (the issue's noisy case)


def _all_joints(model, seed, period=6.0):
    n = model.nq
    return random_excitation(model, np.ones(n, bool), np.zeros(n), amplitude=1.0, period=period, harmonics=4,
                             seed=seed)


def _oracle_base_parameters(result, doc, robot):
    """phi from the independent model of the written file (Pinocchio's bodies: the free flyer carries
    the pedestal, then one body per arm joint), the offset from its sensor block, through K."""
    pm = oracle_model(str(urdf_path(robot)), doc["links"])
    space = result.base.space
    phi = np.concatenate([pm.inertias[j].toDynamicParameters()[:space.per_body] for j in range(1, pm.njoints)])
    if space.offsets:
        phi = np.concatenate([phi, np.asarray(doc["sensor"]["offset"], float)])
    return result.base.K @ phi


def test_link_inertia_about_the_com_whatever_the_mass():
    """The issue's minimal case: m = -2, h = (-0.4, 0, 0), I_o = 1: about the COM iyy = izz = 1.08
    (it was written as 1.0, the value about the origin); and the inverse gives the 10 back."""
    from identification.parameters import consistency, link_parameters, to_link_inertial

    p = np.array([-2, -0.4, 0, 0, 1, 0, 1, 0, 0, 1.0])
    m, c, inertia = to_link_inertial(p)
    assert m == -2 and np.allclose(c, [0.2, 0, 0]) and np.allclose(inertia, [1, 0, 0, 1.08, 0, 1.08], atol=1e-15)
    assert np.abs(link_parameters(m, c, inertia) - p).max() < 1e-15
    assert not consistency(p)["mass_positive"]


@pytest.mark.parametrize("robot", ["puma550", "titan2", "testarm"])
@pytest.mark.parametrize("case", ["clean", "noisy", "zoh"])
def test_the_written_file_reproduces_its_base_parameters(robot, case, tmp_path):
    """Clean / noisy point samples, and zoh sampling, every joint moving: the links and offset the
    file holds give the base parameters it reports within 1e-9 relative, by the product's own check
    and by an independent Pinocchio model built from the file."""
    model = model_of(robot)
    ds, _ = synthetic_motion(model, _all_joints(model, seed=3), 12.0, noise=NOISE if case == "noisy" else None,
                             seed=4, offset=[1.0, -2.0, 3.0, 0.2, -0.1, 0.05])
    out = tmp_path / "p.yaml"
    r = identify_inertial_data(model, ds, Outputs(out), InertialOptions(sampling="zoh" if case == "zoh" else None,
                                                                        noise=NOISE if case == "noisy" else "auto"))
    doc = yaml.safe_load(out.read_text())
    reported = np.array([p["value"] for p in doc["base_parameters"]])
    assert np.array_equal(reported, r.values)
    assert doc["round_trip"]["max_relative_mismatch"] < 1e-9
    oracle = _oracle_base_parameters(r, doc, robot)
    assert np.abs(oracle - reported).max() <= 1e-9 * np.abs(reported).max()
    assert all(c["mass_positive"] and c["inertia_positive_definite"] and c["triangle_inequalities"]
               for c in doc["consistency"].values())


@pytest.fixture(scope="module")
def noisy_puma():
    """60 s of the PUMA with every joint moving, 0.5 N / 0.05 N·m noise; a fresh 20 s trajectory."""
    model = model_of("puma550")
    ds, _ = synthetic_motion(model, _all_joints(model, seed=3), 60.0, noise=NOISE, seed=1)
    vtraj = _all_joints(model, seed=11, period=7.0)
    t = np.arange(0.0, 20.0, 0.008)
    q, qd, qdd = vtraj(t)
    truth = np.array([model.base_wrench(a, b, c) for a, b, c in zip(q, qd, qdd)])
    static = np.array([model.base_wrench(a, 0 * b, 0 * c) for a, b, c in zip(q, qd, qdd)])
    return model, ds, (q, qd, qdd, truth, truth - static)


def _prediction_error(doc, fresh):
    """RMS error of the file's prediction (independent model) per axis / the motion-induced range."""
    q, qd, qdd, truth, motion = fresh
    pm = oracle_model(str(urdf_path("puma550")), doc["links"])
    predicted = oracle_wrench(pm, q, qd, qdd) + np.asarray(doc["sensor"]["offset"], float)
    span = motion.max(axis=0) - motion.min(axis=0)
    return np.sqrt(((predicted - truth) ** 2).mean(axis=0)) / span


@pytest.mark.slow
def test_consistent_fit_on_noisy_data_writes_physical_links_that_predict(noisy_puma, tmp_path):
    """The issue's noisy case: the unconstrained links are not physical (negative masses) and say so;
    the default consistent fit writes physical links (checked here from their mass, COM and inertia)
    that predict a fresh trajectory within 1 % of each axis' motion-induced range (independent
    Pinocchio model of the file), at a loss against the least squares that the noise explains."""
    from scipy.stats import chi2

    from identification.consistent import pseudo_inertia
    from identification.parameters import link_parameters

    model, ds, fresh = noisy_puma
    lsq = identify_inertial_data(model, ds, Outputs(tmp_path / "lsq.yaml"), InertialOptions(fit="lsq", noise=NOISE))
    assert any("is not a physical body" in w for w in lsq.warnings)
    out = tmp_path / "c.yaml"
    r = identify_inertial_data(model, ds, Outputs(out), InertialOptions(noise=NOISE))
    doc = yaml.safe_load(out.read_text())
    for name, e in doc["links"].items():
        J = pseudo_inertia(link_parameters(e["mass"], e["com"], e["inertia"]))
        assert e["mass"] > 0 and np.linalg.eigvalsh(J).min() > 0, name
    err = _prediction_error(doc, fresh)
    print(f"\nconsistent fit: delta chi2 {r.fit['delta_chi2']:.3g}; prediction error / range {np.round(100 * err, 3)} %")
    assert err.max() < 0.01
    assert doc["fit"]["constraints_active"] and 0 < r.fit["delta_chi2"] < chi2.ppf(0.999, len(r.values))
    assert not r.warnings, r.warnings
    assert doc["round_trip"]["max_relative_mismatch"] < 1e-9


@pytest.mark.slow
def test_the_urdf_prior_pulls_by_its_weight(noisy_puma, tmp_path):
    """prior_weight: 0 leaves the fit to the data; a huge weight gives the URDF's own values back."""
    model, ds, _ = noisy_puma
    short = ds.select(slice(0, 2500))
    free = identify_inertial_data(model, short, Outputs(tmp_path / "a.yaml"), InertialOptions(noise=NOISE))
    tied = identify_inertial_data(model, short, Outputs(tmp_path / "b.yaml"), InertialOptions(noise=NOISE,
                                                                                                prior_weight=1e9))
    truth = free.truth()
    assert np.abs(tied.values - truth).max() < 0.1 * np.abs(free.values - truth).max()
    assert "URDF prior weight 1e+09" in tied.fit["method"]


def test_std_true_to_the_noise_monte_carlo():
    """100 noise seeds (the thesis set-up, 10 s): the spread of each estimate matches its reported
    standard deviation within 30 % (the noise through the filters); the residual-based std does not."""
    model = model_of("puma550")
    moving, fixed, _, _ = thesis_setup(model)
    traj = random_excitation(model, moving, fixed, amplitude=1.2, period=5.0, harmonics=4, seed=1)
    clean, truth = synthetic_motion(model, traj, 10.0)
    from identification.inertial import identify_inertial

    base = identify_inertial(model, clean, None, realise_links=False).base
    sigma = np.asarray(NOISE)
    estimates, reported = [], []
    for seed in range(100):
        ds = clean.select(slice(None))
        ds.wrench = truth + np.random.default_rng(100 + seed).normal(0.0, 1.0, truth.shape) * sigma
        r = identify_inertial(model, ds, None, noise=NOISE, realise_links=False, base=base)
        estimates.append(r.values)
        reported.append(r.std)
    ratio = np.array(estimates).std(axis=0, ddof=1) / np.array(reported).mean(axis=0)
    print(f"\nspread / reported std over 100 seeds: {np.round(ratio, 3)}")
    assert np.all((ratio > 0.7) & (ratio < 1.3)), ratio


@pytest.mark.slow
def test_mass_std_true_to_the_noise_and_the_noise_measured_at_rest():
    """Mass stops with noise: the within-stop scatter measures the noise per axis, and the spread of
    the estimates over 60 seeds matches the reported std within 30 %."""
    from experiments.ident_sim import make_sim, rest_stops
    from identification.mass import find_stops, identify_mass, stop_noise, thesis_poses

    model = model_of("puma550")
    poses, _ = thesis_poses(model, 30)
    sim, cfg, _ = make_sim(None, robot="puma550", **{"sensor.noise_sigma": [0.0] * 6, "encoder_resolution": [0.0] * 5})
    clean = rest_stops(sim, poses, 20)
    sim.close()
    estimates, reported, noise = [], [], []
    for seed in range(60):
        ds = clean.select(slice(None))
        ds.wrench = ds.wrench + np.random.default_rng(seed).normal(0.0, 1.0, ds.wrench.shape) * np.asarray(NOISE)
        stops = find_stops(ds)
        noise.append(stop_noise(stops))
        r = identify_mass(model, stops, realise_links=False)
        estimates.append(r.values)
        reported.append(r.std)
    assert len(stops) == 30 and np.allclose(np.mean(noise, axis=0), NOISE, rtol=0.05)
    ratio = np.array(estimates).std(axis=0, ddof=1) / np.array(reported).mean(axis=0)
    assert np.all((ratio > 0.7) & (ratio < 1.3)), ratio


def test_robust_fit_sheds_bumped_stops():
    """Three stops bumped by 5 N·m (a knock during averaging): least squares is pulled off by many
    standard deviations, the Huber fit stays within the noise."""
    from experiments.ident_sim import make_sim, rest_stops
    from identification.mass import find_stops, identify_mass, thesis_poses

    model = model_of("puma550")
    poses, _ = thesis_poses(model, 40)
    sim, cfg, _ = make_sim(None, robot="puma550", **{"sensor.noise_sigma": NOISE, "seed": 2,
                                                      "encoder_resolution": [0.0] * 5})
    ds = rest_stops(sim, poses, 20)
    sim.close()
    stops = find_stops(ds)
    stops.wrench[[5, 17, 30], 3] += 5.0
    plain = identify_mass(model, stops, fit="lsq")
    robust = identify_mass(model, stops, fit="lsq", robust="huber")
    truth = plain.truth()
    z_plain, z_robust = (np.abs(r.values - truth) / r.std for r in (plain, robust))
    assert z_plain.max() > 10 and z_robust.max() < 4, (z_plain.max(), z_robust.max())
    assert "3 of 40 below full weight" in robust.method["robust"] or "of 40 below full weight" in robust.method["robust"]


def test_inertial_noise_measured_at_rest_in_the_data():
    """A 5 s rest before the motion: 'auto' measures the noise there (within 15 %: the robust
    estimate from 625 samples scatters by about 4.5 %) and uses it."""
    from identification.data import Dataset
    from identification.inertial import raw_noise

    model = model_of("puma550")
    moving, fixed, _, _ = thesis_setup(model)
    traj = random_excitation(model, moving, fixed, amplitude=1.0, period=5.0, harmonics=4, seed=1)
    ds, _ = synthetic_motion(model, traj, 10.0, noise=NOISE, seed=5)
    rest_t = np.arange(-5.0, 0.0, 0.008)
    q0 = np.repeat(ds.position[:1], len(rest_t), axis=0)
    w0 = model.base_wrench(q0[0], 0 * q0[0], 0 * q0[0]) + np.random.default_rng(6).normal(0, 1, (len(rest_t), 6)) * NOISE
    both = Dataset(np.concatenate([rest_t, ds.time]), ds.joint_names, np.vstack([q0, ds.position]),
                   np.vstack([w0, ds.wrench]))
    sigma = raw_noise(both, "auto")
    assert sigma is not None and np.allclose(sigma, NOISE, rtol=0.15)
    assert raw_noise(ds, "auto") is None
    with pytest.raises(Exception, match="no stretch with the arm at rest"):
        raw_noise(ds, "rest")


@pytest.mark.slow
def test_default_sampling_fits_point_sampled_data(noisy_puma, tmp_path):
    """Point samples of the wrench (what a ROS driver gives): the default sampling predicts a fresh
    trajectory within 0.1 % of the motion range; the old default zoh misses by far more."""
    model, ds, fresh = noisy_puma
    clean, _ = synthetic_motion(model, _all_joints(model, seed=3), 20.0)
    errors = {}
    for sampling in (None, "zoh"):
        out = tmp_path / f"{sampling}.yaml"
        identify_inertial_data(model, clean, Outputs(out), InertialOptions(sampling=sampling))
        errors[sampling] = _prediction_error(yaml.safe_load(out.read_text()), fresh).max()
    print(f"\nprediction error / range: default {100 * errors[None]:.3g} %, zoh {100 * errors['zoh']:.3g} %")
    assert errors[None] < 1e-3 and errors["zoh"] > 10 * errors[None]


@pytest.mark.slow
def test_strict_and_loud_warnings(noisy_puma, tmp_path, capsys):
    """Unphysical links (the unconstrained fit on noisy data): a warning on stderr and in the file,
    exit 0; with --strict exit 1 after writing the file. The default consistent fit: no warning."""
    from basesense.identify import main
    from identification.data import write_csv

    model, ds, _ = noisy_puma
    path = tmp_path / "noisy.csv"
    write_csv(path, ds.select(slice(0, 5000)))
    args = ["inertial", "--urdf", "puma550", "--input", str(path), "--noise", "0.5,0.5,0.5,0.05,0.05,0.05",
            "--no-progress"]
    assert main(args + ["--output", str(tmp_path / "a.yaml"), "--fit", "lsq"]) == 0
    err = capsys.readouterr().err
    assert "warning: links.link_3 is not a physical body" in err
    assert any("not a physical body" in w for w in yaml.safe_load((tmp_path / "a.yaml").read_text())["warnings"])
    assert main(args + ["--output", str(tmp_path / "b.yaml"), "--fit", "lsq", "--strict"]) == 1
    assert "warning(s) (strict" in capsys.readouterr().err and (tmp_path / "b.yaml").is_file()
    assert main(args + ["--output", str(tmp_path / "c.yaml"), "--strict"]) == 0
    assert "warning:" not in capsys.readouterr().err


def test_strict_in_the_pipeline_and_an_undetermined_parameter(tmp_path):
    """A parameter whose std exceeds its value (a joint barely moving): the warning names it, and
    strict raises after writing."""
    from experiments.ident_sim import make_sim, rest_stops
    from identification.mass import find_stops, thesis_poses
    from identification.pipeline import identify_mass_stops

    model = model_of("puma550")
    poses, _ = thesis_poses(model, 12)
    poses[:, 2] = poses[0, 2] + np.linspace(0, 0.01, len(poses))  # joint 3 hardly moves
    sim, cfg, _ = make_sim(None, robot="puma550", **{"sensor.noise_sigma": [2.0] * 3 + [0.5] * 3, "seed": 3})
    stops = find_stops(rest_stops(sim, poses, 10))
    sim.close()
    with pytest.raises(StrictError) as err:
        identify_mass_stops(model, stops, Outputs(tmp_path / "m.yaml"), MassOptions(strict=True))
    assert "is not determined by the data" in str(err.value) and (tmp_path / "m.yaml").is_file()


def test_labelled_stops_are_the_nodes_stops(tmp_path):
    """A CSV with the node's 'stop' column: identify mass with default flags uses exactly those
    samples (here a settling transient before each window, which rest detection would keep too)."""
    from basesense.identify import main
    from identification.data import Dataset, write_csv
    from identification.mass import identify_mass, labelled_stops, thesis_poses
    from identification.parameters import ParameterSpace
    from identification.regressor import WrenchRegressor

    model = model_of("puma550")
    poses, _ = thesis_poses(model, 15)
    space = ParameterSpace.from_model(model, "mass")
    W = WrenchRegressor(model, space).gravity_regressor(poses) @ space.true_vector(model)
    rng = np.random.default_rng(0)
    rows, label = [], []
    for k, (q, w) in enumerate(zip(poses, W)):
        for i in range(60):
            rows.append((q, w + rng.normal(0, 0.05, 6) + (3.0 if i < 20 else 0.0)))  # a transient, then the window
            label.append(k if i >= 20 else -1)
    ds = Dataset(np.arange(len(rows)) * 0.008, model.joint_names, np.array([r[0] for r in rows]),
                 np.array([r[1] for r in rows]))
    ds.extra["stop"] = np.array(label, float)
    write_csv(tmp_path / "node.csv", ds, extra=ds.extra)
    out = tmp_path / "m.yaml"
    assert main(["mass", "--urdf", "puma550", "--input", str(tmp_path / "node.csv"), "--output", str(out)]) == 0
    doc = yaml.safe_load(out.read_text())
    lib = identify_mass(model, labelled_stops(ds))
    assert doc["data"]["stops"] == 15 and doc["data"]["samples"] == 15 * 40
    assert np.abs(np.array([p["value"] for p in doc["base_parameters"]]) - lib.values).max() < 1e-9
