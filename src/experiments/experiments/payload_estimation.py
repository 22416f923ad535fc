"""Experiment ``payload-estimation`` (offline, no DDS): the payload estimate of :mod:`identification.payload`
on the simulator and on random loads, PUMA and Titan II, with sensor noise 0.5 N / 0.05 N·m, seeded.

Cases (each a "controller" entry of results.json, its errors as metrics):

- ``<robot>_rest``: the simulated arm (arm_sim's ArmSimulator, its sensor model with the noise) read at
  rest for 1 s at each of 6 poses, unloaded (the reference) then with the load attached (the
  simulator's payload: a point mass at the payload link, tool0's origin); :func:`estimate_static`.
- ``<robot>_rest_one_pose``: the same at the arm's initial pose only, for the same 6 s (2 COM components
  seen; the one along gravity is the prior's, so only the components normal to gravity are scored).
- ``<robot>_motion``: the loaded simulated arm following sums of sines on every joint by computed
  torque (:func:`experiments.ident_sim.track`, full physics, friction), 12 s; its own wrench from the
  URDF, the sensor offset from 1 s unloaded at rest; :func:`estimate_motion` from the encoder
  positions (velocities from ft_estimator's state-variable filter, positions and wrench filtered alike).
- ``<robot>_random_loads``: 20 random point-mass loads (0.2-1.5 times the load above, COM up to 10 cm
  off the flange) on the model, a random sensor offset, the noise: the worst error at rest (6 poses) and
  in motion (exact velocities).

Also :func:`titan_payload` writes the Titan II estimate (rest, 6 poses) that ``titan-payload``'s
``*_payload_accepted`` runs accept (``config/payloads/titan2.yaml``)::

    python -m experiments.payload_estimation --write-payload config/payloads/titan2.yaml
"""
from __future__ import annotations

import argparse
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

import numpy as np

from identification.payload import estimate_motion, estimate_static, sensor_offset, wrench_change

NOISE = [0.5, 0.5, 0.5, 0.05, 0.05, 0.05]
LOAD = {"puma550": 2.5, "titan2": 21.41}  # kg: a PUMA-class gripper load, the thesis' 210 N on the Titan
PARAMS = {"puma550": "config/puma550.yaml", "titan2": "config/titan2.yaml"}
POSES, REST_S, MOTION_S = 6, 1.0, 12.0
DESCRIPTION = ("Payload mass and COM (and inertia in motion) from the change of the base wrench, at rest and in "
               "motion, PUMA and Titan II, sensor noise 0.5 N / 0.05 N·m (issue 14: rest mass 1 %, COM 5 mm; "
               "motion mass 5 %)")


def _sim(robot: str, root: Path, seed: int):
    from experiments.ident_sim import make_sim

    return make_sim(str(root / PARAMS[robot]), **{"sensor.noise_sigma": NOISE, "seed": seed})


def poses(model, count: int, seed: int) -> np.ndarray:
    """``count`` seeded poses within 60 % of each joint's range about its middle."""
    rng = np.random.default_rng(seed)
    lo = np.array([j.lower for j in model.joints])
    hi = np.array([j.upper for j in model.joints])
    return (lo + hi) / 2 + 0.6 * (hi - lo) / 2 * rng.uniform(-1, 1, (count, model.nq))


def _rest_means(sim, Q: np.ndarray, seconds: float = REST_S) -> tuple[np.ndarray, np.ndarray]:
    """Encoder positions and mean readings at rest at each pose (``seconds`` of samples each)."""
    from experiments.ident_sim import rest_stops

    per = int(round(seconds / sim.config.control_period))
    ds = rest_stops(sim, Q, per)
    n = len(Q)
    return ds.position.reshape(n, per, -1)[:, 0], ds.wrench.reshape(n, per, 6).mean(axis=1)


def rest_estimate(robot: str, root: Path, seed: int, Q: np.ndarray, com_prior=(0.0, 0.0, 0.0),
                  seconds: float = REST_S):
    """(estimate, model) from the simulator at rest at the poses Q (``seconds`` each): unloaded, then loaded."""
    sim, cfg, model = _sim(robot, root, seed)
    q_ref, w_ref = _rest_means(sim, Q, seconds)
    sim.set_payload(LOAD[robot])
    q, w = _rest_means(sim, Q, seconds)
    return estimate_static(model, q, wrench_change(model, q, w, q_ref, w_ref), com_prior=com_prior), model


def _sines(model, seed: int):
    rng = np.random.default_rng(seed)
    q0 = poses(model, 1, seed)[0]
    amp, freq = rng.uniform(0.15, 0.3, model.nq), rng.uniform(0.15, 0.35, model.nq)
    phase = rng.uniform(0, 2 * np.pi, model.nq)

    def ref(t):  # starts at rest: the amplitude ramps in over the first 2 s
        t = np.asarray(t, float)[:, None]
        s, ds, dds = _ramp(t, 2.0)
        w = 2 * np.pi * freq
        x, dx, ddx = amp * np.sin(w * t + phase) - amp * np.sin(phase), amp * w * np.cos(w * t + phase), \
            -amp * w * w * np.sin(w * t + phase)
        return q0 + s * x, ds * x + s * dx, dds * x + 2 * ds * dx + s * ddx
    return ref


def _ramp(t, T):
    u = np.clip(t / T, 0.0, 1.0)
    s = u**3 * (10 - 15 * u + 6 * u * u)
    inside = (t > 0) & (t < T)
    ds = np.where(inside, 30 * u * u * (1 - u) ** 2 / T, 0.0)
    dds = np.where(inside, 60 * u * (1 - u) * (1 - 2 * u) / T**2, 0.0)
    return s, ds, dds


def motion_estimate(robot: str, root: Path, seed: int):
    """(estimate, peak joint speed rad/s) from the loaded simulated arm in motion."""
    from experiments.ident_sim import track

    sim, cfg, model = _sim(robot, root, seed)
    ref = _sines(model, seed + 100)
    q_rest = ref(np.array([0.0]))[0]
    q_ref, w_ref = _rest_means(sim, q_rest)
    offset = sensor_offset(model, q_ref, w_ref)
    sim.set_payload(LOAD[robot])
    ds = track(sim, model, ref, MOTION_S)
    est = estimate_motion(model, ds.time, ds.position, None, ds.wrench, offset=offset)
    return est, float(np.abs(ds.extra["true_velocity"]).max())


def random_loads(robot: str, count: int, seed: int) -> dict:
    """Worst errors over ``count`` random loads on the model (exact wrench + offset + seeded noise)."""
    from arm_description import urdf_path
    from arm_description.model import ArmModel

    rng = np.random.default_rng(seed)
    base = ArmModel.from_urdf(urdf_path(robot))
    Q = poses(base, POSES, seed)
    T = 0.008 if robot == "puma550" else 0.007
    t = np.arange(0.0, MOTION_S, T)
    ref = _sines(base, seed + 1)
    q, qd, qdd = ref(t)
    z = np.zeros(base.nq)
    noise = np.asarray(NOISE)
    per = int(round(REST_S / T))
    worst = {"mass": 0.0, "com": 0.0, "motion_mass": 0.0}
    for _ in range(count):
        heavy = ArmModel.from_urdf(urdf_path(robot))
        m = LOAD[robot] * rng.uniform(0.2, 1.5)
        com = rng.uniform(-0.1, 0.1, 3) + [0.0, 0.0, 0.05]
        heavy.set_payload(m, com, "tool0")
        offset = rng.normal(0, 5.0, 6) * [1, 1, 1, 0.1, 0.1, 0.1]

        def read(model, Qs, samples):
            W = np.array([model.base_wrench(x, z, z) for x in Qs]) + offset
            return W + rng.normal(0, 1, W.shape) * noise / np.sqrt(samples)
        dW = wrench_change(base, Q, read(heavy, Q, per), Q, read(base, Q, per))
        est = estimate_static(base, Q, dW)
        worst["mass"] = max(worst["mass"], abs(est.mass - m) / m)
        worst["com"] = max(worst["com"], float(np.linalg.norm(est.com - com)))
        W = np.array([heavy.base_wrench(a, b, c) for a, b, c in zip(q, qd, qdd)]) + offset
        W += rng.normal(0, 1, W.shape) * noise
        off = sensor_offset(base, q[:1], read(base, q[:1], per))
        mot = estimate_motion(base, t, q, qd, W, offset=off, sampling="point")
        worst["motion_mass"] = max(worst["motion_mass"], abs(mot.mass - m) / m)
    return worst


def _metric(value, unit):
    return {"value": float(value), "unit": unit}


def _case(metrics: dict, samples: int) -> dict:
    return {"metrics": metrics, "samples": int(samples), "bag": "", "params_files": []}


def _gravity_normal(model, q, err: np.ndarray) -> float:
    """|err| normal to gravity at pose q (err in tool0 axes)."""
    R = model.frame_placement(q, "tool0").rotation
    g = R.T @ (model.sensor_from_world().rotation @ model.gravity)
    g /= np.linalg.norm(g)
    return float(np.linalg.norm(err - (err @ g) * g))


def analyse(root: Path, seed: int, out: Path | None = None) -> dict:
    """results.json's experiment part (and the plot into ``out`` when given)."""
    controllers, truth = {}, np.zeros(3)  # the simulator's load sits at tool0's origin
    for robot in ("puma550", "titan2"):
        from arm_description import urdf_path
        from arm_description.model import ArmModel

        Q = poses(ArmModel.from_urdf(urdf_path(robot)), POSES, seed)
        est, model = rest_estimate(robot, root, seed, Q)
        controllers[f"{robot}_rest"] = _case({
            "mass_error": _metric(100 * (est.mass / LOAD[robot] - 1), "%"),
            "com_error": _metric(1e3 * np.linalg.norm(est.com - truth), "mm"),
            "com_observed": _metric(est.observed, "components")}, est.samples)
        q0 = np.asarray(_sim(robot, root, seed)[1].initial_positions, float)[None]
        one, _ = rest_estimate(robot, root, seed + 1, q0, com_prior=(0.0, 0.0, 0.0), seconds=POSES * REST_S)  # own noise
        controllers[f"{robot}_rest_one_pose"] = _case({
            "mass_error": _metric(100 * (one.mass / LOAD[robot] - 1), "%"),
            "com_error_normal_to_gravity": _metric(1e3 * _gravity_normal(model, q0[0], one.com - truth), "mm"),
            "com_observed": _metric(one.observed, "components")}, one.samples)
        mot, speed = motion_estimate(robot, root, seed)
        controllers[f"{robot}_motion"] = _case({
            "mass_error": _metric(100 * (mot.mass / LOAD[robot] - 1), "%"),
            "com_error": _metric(1e3 * np.linalg.norm(mot.com - truth), "mm"),
            "peak_speed": _metric(np.degrees(speed), "deg/s")}, mot.samples)
        worst = random_loads(robot, 20, seed)
        controllers[f"{robot}_random_loads"] = _case({
            "worst_mass_error": _metric(100 * worst["mass"], "%"),
            "worst_com_error": _metric(1e3 * worst["com"], "mm"),
            "worst_motion_mass_error": _metric(100 * worst["motion_mass"], "%")}, 20)
    plots = []
    if out is not None:
        plots.append(_plot(out / "payload_errors.png", controllers))
    return {"controllers": controllers, "thesis": {"source": "none (beyond the thesis; issue 14 acceptance: rest "
                                                   "mass 1 %, COM 5 mm; motion mass 5 %)", "controllers": {}},
            "comparisons": {}, "plots": plots,
            "parameters": {"noise_sigma": NOISE, "loads_kg": LOAD, "poses": POSES, "rest_s": REST_S,
                           "motion_s": MOTION_S}}


def _plot(path: Path, controllers: dict) -> str:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4))
    names = list(controllers)
    mass = [abs(next(v["value"] for k, v in c["metrics"].items() if "mass" in k)) for c in controllers.values()]
    com = [next((v["value"] for k, v in c["metrics"].items() if "com_error" in k), 0.0) for c in controllers.values()]
    a.barh(names, mass)
    a.axvline(1.0, color="r", ls="--", label="rest bound 1 %")
    a.axvline(5.0, color="m", ls=":", label="motion bound 5 %")
    a.set_xlabel("|mass error| (%)")
    a.legend(fontsize=7)
    b.barh(names, com)
    b.axvline(5.0, color="r", ls="--", label="rest bound 5 mm")
    b.set_xlabel("COM error (mm)")
    b.set_yticklabels([])
    b.legend(fontsize=7)
    fig.suptitle("payload-estimation: noise 0.5 N / 0.05 N·m")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path.name


def titan_payload(root: Path, seed: int = 1) -> dict:
    """The Titan II payload estimate (rest, 6 poses, noise) as the payload file's content."""
    from arm_description import urdf_path
    from arm_description.model import ArmModel

    Q = poses(ArmModel.from_urdf(urdf_path("titan2")), POSES, seed)
    est, _ = rest_estimate("titan2", root, seed, Q)
    return {"payload": {"mass": round(float(est.mass), 6), "com": [round(float(x), 6) for x in est.com],
                        "frame": est.frame}}


@dataclass
class OfflineExperiment:
    """A ``basesense experiment`` that runs offline (no DDS graph): ``run(run_dir, seed, root)`` returns
    results.json's experiment part; ``basesense experiment`` adds the run's fields and writes it."""

    name: str
    description: str
    robot: str
    controllers: list[str]
    run: Callable[[Path, int, Path], dict]


EXPERIMENT = OfflineExperiment(
    "payload-estimation", DESCRIPTION, "puma550, titan2",
    [f"{r}_{case}" for r in ("puma550", "titan2") for case in ("rest", "rest_one_pose", "motion", "random_loads")],
    lambda run_dir, seed, root: analyse(root, seed, run_dir))


def main(argv=None) -> int:
    import yaml

    from experiments.paths import config_root

    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--write-payload", metavar="YAML", help="write the Titan II payload estimate (the file "
                   "titan-payload's *_payload_accepted runs accept)")
    p.add_argument("--seed", type=int, default=1)
    args = p.parse_args(argv)
    if args.write_payload:
        doc = titan_payload(config_root(), args.seed)
        text = ("# The Titan II payload as estimated from the base wrench at rest (6 poses, 1 s each, sensor noise\n"
                "# 0.5 N / 0.05 N·m, seed %d; true: 21.41 kg at tool0's origin). Written by\n"
                "# python -m experiments.payload_estimation --write-payload %s\n" % (args.seed, args.write_payload))
        Path(args.write_payload).write_text(text + yaml.safe_dump(doc, sort_keys=False))
        print(yaml.safe_dump(doc, sort_keys=False), end="")
    return 0


if __name__ == "__main__":
    sys.exit(main())
