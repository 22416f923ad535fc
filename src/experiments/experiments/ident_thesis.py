"""The thesis' identification experiments on the simulator (chapter 4), for tests, reports, demos.

Inertial set-up of 4.3.2: PUMA 550, joints 1 and 2 move, joints 3, 4, 5 held at -142.1, 0, 0 deg;
8 ms sampling, quantized encoders (0.0058 deg), velocities by differencing; a computed-torque
controller tracks an optimised Fourier excitation (Figs 4.5-4.6), a different one validates
(Figs 4.7-4.9); the static pass reads the sensor at rest at every sampled position (eq 4.30).
The sensor: noise 0.5 N / N·m per axis (the thesis' AMTI level), read through a first-order
anti-aliasing filter (default 30 Hz) that the identification knows (sampling 'sensor').
"""
from __future__ import annotations

import numpy as np

from experiments.paths import config_file
from identification.excitation import optimise_excitation
from experiments.ident_sim import make_sim, static_pass, track

THESIS_FIXED_DEG = {"joint_3": -142.1, "joint_4": 0.0, "joint_5": 0.0}
#: position bounds of the excitation (deg): the thesis' ranges of 4.2.2 for joints 1-2
THESIS_BOUNDS_DEG = {"joint_1": (-270.0, -90.0), "joint_2": (-35.0, 85.0)}


def thesis_setup(model):
    """(moving mask, fixed angles, lower, upper) of the thesis' inertial experiment."""
    n = model.nq
    moving = np.array([name in THESIS_BOUNDS_DEG for name in model.joint_names])
    fixed = np.zeros(n)
    lo = np.array([max(j.lower, -np.pi) for j in model.joints])
    hi = np.array([min(j.upper, np.pi) for j in model.joints])
    for k, name in enumerate(model.joint_names):
        if name in THESIS_FIXED_DEG:
            fixed[k] = np.radians(THESIS_FIXED_DEG[name])
        if name in THESIS_BOUNDS_DEG:
            lo[k], hi[k] = np.radians(THESIS_BOUNDS_DEG[name])
            fixed[k] = 0.5 * (lo[k] + hi[k])
    return moving, fixed, lo, hi


def inertial_experiment(friction: bool = True, noise=0.5, sensor_bandwidth: float = 30.0,
                        duration: float = 60.0, validation_duration: float = 20.0, seed: int = 3,
                        max_evals: int = 400, params_file: str | None = None) -> dict:
    """Run the identification and validation trajectories on the simulator; returns the data."""
    params_file = params_file or str(config_file("puma550.yaml"))
    noise = [noise] * 6 if np.isscalar(noise) else list(noise)
    ov = {"sensor.noise_sigma": noise, "sensor.bandwidth": float(sensor_bandwidth), "seed": seed}
    if not friction:
        ov.update({f"friction.joint_{i}.model": "none" for i in (1, 2, 3)})
    sim, cfg, model = make_sim(params_file, **ov)
    moving, fixed, lo, hi = thesis_setup(model)
    traj, info = optimise_excitation(model, moving, fixed, lower=lo, upper=hi, period=5.0, harmonics=4,
                                     max_evals=max_evals, seed=0)
    vtraj, vinfo = optimise_excitation(model, moving, fixed, lower=lo, upper=hi, period=7.0, harmonics=4,
                                       max_evals=max_evals // 2, seed=5)
    ds = track(sim, model, traj, duration)
    static = static_pass(sim, ds.position)
    vds = track(sim, model, vtraj, validation_duration)
    vstatic = static_pass(sim, vds.position)
    sim.close()
    return {"model": model, "config": cfg, "traj": traj, "traj_info": info, "vtraj": vtraj,
            "vtraj_info": vinfo, "ds": ds, "static": static, "vds": vds, "vstatic": vstatic,
            "friction": friction, "noise": noise, "sensor_bandwidth": sensor_bandwidth}


def normalized_errors(values, truth, floor: float = 0.25) -> np.ndarray:
    """|error| / max(|truth|, floor * max|truth|): 2 % of the value, or 0.5 % of the largest
    parameter for parameters near zero (the acceptance rule)."""
    truth = np.asarray(truth, float)
    return np.abs(np.asarray(values) - truth) / np.maximum(np.abs(truth), floor * np.nanmax(np.abs(truth)))
