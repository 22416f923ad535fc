"""Inertial parameter identification (thesis 4.3): the acceleration-free filtered regression exact
on synthetic data, then the thesis set-up on the simulator (slow), friction on vs off, and the
conventional identification from actuator torques for comparison."""
import numpy as np
import pytest

from ident_helpers import inertial_data, model_of
from identification.data import Dataset, DataError
from identification.excitation import random_excitation
from experiments.ident_thesis import normalized_errors, thesis_setup
from identification.inertial import identify_inertial, validate_inertial
from identification.lsq import RankDeficientError


def _synthetic(model, traj, duration=20.0, T=0.008, offset=None):
    """Point samples of the exact base wrench along an analytic trajectory (Pinocchio RNEA)."""
    t = np.arange(0.0, duration, T)
    q, qd, qdd = traj(t)
    W = np.array([model.base_wrench(a, b, c) for a, b, c in zip(q, qd, qdd)])
    S = np.array([model.base_wrench(a, 0 * b, 0 * c) for a, b, c in zip(q, qd, qdd)])
    if offset is not None:
        W, S = W + offset, S + offset
    return Dataset(t, model.joint_names, q, W, qd, source="synthetic"), S


def _puma_traj(model, seed=1):
    moving, fixed, lo, hi = thesis_setup(model)
    return random_excitation(model, moving, fixed, amplitude=1.2, period=5.0, harmonics=4, seed=seed)


def test_filtered_regression_is_exact_on_smooth_data(puma):
    """Thesis set-up geometry, exact wrench point samples at 8 ms, velocities from positions: the
    12 grouped parameters within 1e-3 (static pass) and the 18 with gravity and offsets (the
    residue is the discretisation of the derivative, about (w T)^2 / 12)."""
    traj = _puma_traj(puma)
    offset = np.array([2.0, -1.0, 5.0, 0.3, -0.2, 0.1])
    ds, static = _synthetic(puma, traj, offset=offset)
    r = identify_inertial(puma, ds, static, sampling="point")
    assert r.base.size == 12
    assert normalized_errors(r.values, r.truth()).max() < 1e-3
    r2 = identify_inertial(puma, ds, None, sampling="point")
    assert r2.base.size == 18
    truth = r2.truth(offset=offset)
    assert np.abs(r2.values - truth).max() < 1e-3 * np.abs(truth).max()
    # validation on another trajectory: the filtered wrench predicted to 0.1 %
    vds, vstatic = _synthetic(puma, _puma_traj(puma, seed=2), offset=offset)
    v = validate_inertial(r, vds, vstatic)
    assert max(v["relative_rms_error"].values()) < 1e-3


def test_every_joint_moving_on_a_skewed_arm():
    """testarm (skewed axes, off-axis masses), all joints moving, gravity and offsets in the regression."""
    model = model_of("testarm")
    n = model.nq
    traj = random_excitation(model, np.ones(n, bool), np.zeros(n), amplitude=1.0, period=6.0, harmonics=4, seed=3)
    ds, _ = _synthetic(model, traj, duration=30.0)
    r = identify_inertial(model, ds, None, sampling="point")
    truth = r.truth()
    assert np.abs(r.values - truth).max() < 2e-4 * np.abs(truth).max()
    for c in r.realisation["consistency"].values():
        assert c["mass_positive"] and c["inertia_positive_definite"] and c["triangle_inequalities"]


def test_streaming_is_chunk_invariant(puma):
    ds, static = _synthetic(puma, _puma_traj(puma), duration=8.0)
    a = identify_inertial(puma, ds, static, chunk=10000, realise_links=False)
    b = identify_inertial(puma, ds, static, chunk=97, realise_links=False)
    assert np.abs(a.values - b.values).max() < 1e-9 * np.abs(a.values).max()


def test_errors(puma):
    ds, static = _synthetic(puma, _puma_traj(puma), duration=4.0)
    bad = ds.select(np.r_[0:200, 260:len(ds)])
    with pytest.raises(DataError, match="irregular sampling"):
        identify_inertial(puma, bad, None)
    with pytest.raises(DataError, match="static pass has"):
        identify_inertial(puma, ds, static[:10])
    # joint 1 at constant speed only: momentum constant, its inertia invisible -> rank deficient
    t = np.arange(0, 4, 0.008)
    q = np.zeros((len(t), 5))
    q[:, 0] = 0.5 * t
    still = Dataset(t, puma.joint_names, q, np.zeros((len(t), 6)))
    with pytest.raises(RankDeficientError, match="determine only"):
        identify_inertial(puma, still, np.zeros((len(t), 6)))
    res = identify_inertial(puma, still, np.zeros((len(t), 6)), solver="ridge", realise_links=False)
    assert np.all(np.isfinite(res.values))


# ------------------------------------------------------------------------------ simulator (slow)
def _write_report(name, text):
    """Measured numbers for the record: runs/identification/<name> (runs/ is not versioned)."""
    import os
    from pathlib import Path

    out = Path(os.environ.get("BASESENSE_ROOT", ".")) / "runs" / "identification"
    out.mkdir(parents=True, exist_ok=True)
    (out / name).write_text(text)


def _report_line(label, errs):
    return f"{label:34s} max {100 * errs.max():6.2f} %  " + " ".join(f"{100 * e:5.2f}" for e in errs)


@pytest.mark.slow
def test_thesis_setup_on_the_simulator():
    """PUMA joints 1-2 moving, joint 3 at -142.1 deg, 8 ms, quantized encoders, velocities by
    differencing, eq 2.12 friction, sensor noise 0.5 N / N·m behind a 30 Hz anti-aliasing filter:
    the 12 grouped parameters within 2 % (or 0.5 % of the largest), the validation trajectory's
    filtered wrench within 5 % RMS on every axis."""
    data = inertial_data(friction=True)
    model = data["model"]
    r = identify_inertial(model, data["ds"], data["static"], sampling="sensor", sensor_bandwidth=30.0)
    assert r.base.size == 12
    err = normalized_errors(r.values, r.truth())
    v = validate_inertial(r, data["vds"], data["vstatic"])
    print("\n" + _report_line("base sensor, static pass", err))
    print("validation RMS error / RMS measured:", {k: round(100 * x, 2) for k, x in v["relative_rms_error"].items()})
    print("excitation:", {k: data["traj_info"][k] for k in ("condition_number_scaled", "velocity_ratio", "torque_ratio")})
    print(r.table(r.truth()))
    _write_report("thesis_inertial.md", "# Thesis inertial set-up on the simulator\n\n```\n" + _report_line(
        "base sensor, static pass", err) + "\nvalidation RMS error / RMS measured (%): " +
        str({k: round(100 * x, 2) for k, x in v["relative_rms_error"].items()}) + "\n\n" +
        r.table(r.truth()) + "\n```\n")
    from identification.plots import plot_inertial_validation, plot_trajectory
    from pathlib import Path
    import os

    out = Path(os.environ.get("BASESENSE_ROOT", ".")) / "runs" / "identification"
    plot_inertial_validation(v, out / "fig4_9_validation.png")
    plot_trajectory(data["ds"].time, data["ds"].position[:, :2], model.joint_names[:2], out / "fig4_5_excitation.png",
                    "Excitation trajectory (Figs 4.5-4.6)")
    assert err.max() < 0.02
    assert max(v["relative_rms_error"].values()) < 0.05
    for link, c in r.realisation["consistency"].items():
        print(link, c)
        assert c["mass_positive"] and c["inertia_positive_definite"] and c["triangle_inequalities"]
    # gravity and offsets in the regression instead of the static pass
    r2 = identify_inertial(model, data["ds"], None, sampling="sensor", sensor_bandwidth=30.0, realise_links=False)
    idx = [r2.names.index(n) for n in r.names]
    err2 = normalized_errors(r2.values[idx], r2.truth()[idx])
    print(_report_line("base sensor, gravity regressed", err2))
    assert err2.max() < 0.02


@pytest.mark.slow
def test_friction_does_not_matter_but_does_for_actuator_torques():
    """Eq 2.12 friction on vs off: base-sensor parameters agree within 1 %; the conventional
    identification from actuator torques on the same data is at least 10 times worse with friction."""
    from identification.conventional import identify_from_torque

    rows = {}
    for friction in (False, True):
        data = inertial_data(friction=friction)
        model = data["model"]
        r = identify_inertial(model, data["ds"], data["static"], sampling="sensor", sensor_bandwidth=30.0,
                              realise_links=False)
        c = identify_from_torque(model, data["ds"])
        cf = identify_from_torque(model, data["ds"], friction=True)
        ecf = normalized_errors(cf["values"], cf["truth"])
        rows[friction] = {"base": r, "err": normalized_errors(r.values, r.truth()),
                          "conv": normalized_errors(c["values"], c["truth"]), "conv_f": ecf[np.isfinite(ecf)]}
    on, off = rows[True], rows[False]
    agree = normalized_errors(on["base"].values, off["base"].values)
    lines = ["", "friction off vs on (normalized errors, %):",
             _report_line("base sensor, friction off", off["err"]),
             _report_line("base sensor, friction on", on["err"]),
             _report_line("base sensor, on vs off", agree),
             _report_line("actuator torque, friction off", off["conv"]),
             _report_line("actuator torque, friction on", on["conv"]),
             _report_line("torque + Coulomb/viscous model, on", on["conv_f"])]
    print("\n".join(lines))
    _write_report("friction_report.md", "# Friction does not matter (thesis 4.4)\n\n```\n" + "\n".join(lines) + "\n```\n")
    assert agree.max() < 0.01
    assert on["conv"].max() > 10 * on["err"].max()
