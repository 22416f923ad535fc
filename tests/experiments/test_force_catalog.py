"""The force experiments' plans and analysis without DDS: the params they give the nodes are valid
for the nodes' own parameter specs and describe the offline bench's set-up; the resolution analysis
on synthetic staircases (tracked, stuck, diverged)."""
import numpy as np
import pytest

from force_control.contact import DEFAULT_SIGMA

from arm_description import urdf_path
from arm_description.model import ArmModel
from experiments.paths import config_root
from experiments.catalog import CATALOG
from experiments.force_catalog import ForceExperiment
from force_control import config as fc
from experiments import force_bench as fx
from experiments import force_measures as fm


def test_force_experiments_are_registered():
    for name in ("force-step", "force-resolution", "force-noise"):
        assert isinstance(CATALOG[name], ForceExperiment)
    assert CATALOG["force-step"].controllers == ["integral", "damping", "pole", "explicit"]
    assert CATALOG["force-noise"].noise_sigma == DEFAULT_SIGMA


@pytest.mark.parametrize("name", ["force-step", "force-resolution", "force-noise"])
def test_plans_give_valid_node_parameters_for_the_bench_set_up(name):
    exp = CATALOG[name]
    model = ArmModel.from_urdf(urdf_path("puma550"))
    specs = {p.name: p for p in fc.base_params() + fc.robot_params(model)}
    bench_geo = fx.geometry(model, fx.ForceSetup())
    for law in exp.controllers:
        plan = exp.plan(law, "puma550", 1, config_root())
        ctrl = plan.params["force_controller"]
        for key, value in ctrl.items():
            assert key in specs, key
            assert type(value) is type(specs[key].default) or (isinstance(value, list)
                                                                and isinstance(specs[key].default, list)), key
            assert specs[key].validate(value) is None, (key, value, specs[key].validate(value))
        assert ctrl["law"] == law and ctrl["hold.positions"] == list(fx.THESIS_Q0)
        assert np.allclose(ctrl["task.direction"], bench_geo.direction)
        sim = plan.params["arm_sim"]
        assert sim["mode"] == "lockstep" and sim["surface"]["enabled"] is True
        assert np.allclose(sim["surface"]["normal"], bench_geo.normal)
        assert sim["sensor"]["noise_sigma"] == list(exp.noise_sigma)
        assert plan.params["ft_estimator"] == {"robot": "puma550", "mode": "tare", "remove_gravity": True}
        assert plan.duration == pytest.approx(fx.TARE_TIME + exp.task_time())


def _staircase_series(exp, signal):
    exp._period = 0.008
    sched = exp.staircase()
    t = np.arange(int(round(sched.duration / 0.008))) * 0.008
    f_des = np.array([sched(x) for x in t])
    f = signal(t, f_des)
    return sched, {"t": t, "f_true": f, "f_meas": f.copy(), "f_des": f_des, "command": np.zeros_like(t),
                   "stopped": np.zeros(t.size, dtype=bool)}


def test_resolution_analysis_tracked_stuck_and_diverged():
    exp = CATALOG["force-resolution"]
    rng = np.random.default_rng(3)
    # tracks every step with 0.02 N noise: the smallest size is resolved
    _, s = _staircase_series(exp, lambda t, f: f + rng.normal(0, 0.02, t.size))
    m, d = exp._resolution(s, fm, 100.0)
    assert m["resolution"]["value"] == exp.sizes[0] and m["diverged_sizes"]["value"] == 0
    # tracks only steps of 2 N and more (smaller ones stuck at the base): resolution 2 N
    _, s = _staircase_series(exp, lambda t, f: np.where(f - 5.0 >= 2.0 - 1e-9, f, np.minimum(f, 5.0))
                             + rng.normal(0, 0.02, t.size))
    m, _ = exp._resolution(s, fm, 100.0)
    assert m["resolution"]["value"] == 2.0
    # never moves: no size resolved (null, not a number)
    _, s = _staircase_series(exp, lambda t, f: np.full(t.size, 5.0))
    m, _ = exp._resolution(s, fm, 100.0)
    assert m["resolution"]["value"] is None
    assert m["resolution_bound"]["value"] == max(exp.sizes), "coarser than the largest size tried"
    # a safety stop during the 1 N ladder: 1 N diverged, the larger sizes never ran and are not resolved
    sched, s = _staircase_series(exp, lambda t, f: f + rng.normal(0, 0.02, t.size))
    i = exp.sizes.index(1.0)
    s["stopped"][s["t"] >= sched.windows(i)[2][0]] = True
    m, d = exp._resolution(s, fm, 100.0)
    assert m["diverged_sizes"]["value"] == 1 and m["not_run_sizes"]["value"] == len(exp.sizes) - i - 1
    assert d["ladders"]["1.0"]["true"] == "diverged"
    assert m["resolution"]["value"] == 0.05, "its decade (0.05, 0.5] ran and was tracked"
    # a stop during the 0.2 N ladder: 0.5 N never ran, so neither 0.05 nor 0.1 has its decade measured
    sched, s = _staircase_series(exp, lambda t, f: f + rng.normal(0, 0.02, t.size))
    s["stopped"][s["t"] >= sched.windows(exp.sizes.index(0.2))[1][0]] = True
    m, _ = exp._resolution(s, fm, 100.0)
    assert m["resolution"]["value"] is None
