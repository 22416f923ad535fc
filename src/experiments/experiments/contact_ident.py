"""The identified parameters of contact sensing's twin: a real identification run on the simulator.

What a user does before contact sensing: excite every joint of the arm with a free motion, record
encoder positions and the base sensor, and run ``basesense identify inertial`` on the recording
(no static pass: gravity, offsets and the inertial parameters of the whole arm in one regression).
Here the recording is arm_sim's (:class:`arm_sim.simulator.ArmSimulator`, full physics, the robot's
own parameter file: friction, the Titan's hydraulic valves, its encoders), with the issue's sensor
noise (0.5 N, 0.05 N·m) behind the simulator's 30 Hz anti-aliasing filter, the arm following a
random Fourier excitation (:func:`identification.excitation.random_excitation`, every joint, about
60 deg/s peak) by computed torque (:func:`experiments.ident_sim.track`). The identification is the
command's own pipeline (:func:`identification.pipeline.inertial_from_files`, the command's defaults
and ``--sensor-bandwidth 30``), so the file is what the command writes.

The files are committed (``config/identified/<robot>_contact.yaml``, written by
``python -m experiments.contact_ident``; PUMA 28 s, Titan 38 s on this machine) and
read by :func:`experiments.contact_twin.models`; the CSV recording goes to a temporary directory.
"""
from __future__ import annotations

import tempfile
from pathlib import Path

import numpy as np

NOISE = [0.5, 0.5, 0.5, 0.05, 0.05, 0.05]  # the sensor noise (N, N·m)
SENSOR_BANDWIDTH = 30.0  # Hz, the simulated sensor's anti-aliasing filter (known to the identification)
#: the excitation per robot: duration (s), Fourier amplitude (rad), period (s), harmonics, seeds, and the
#: tracking loop's natural frequency wn (rad/s): the Titan's needs 40 to break its joints' seal friction
#: (at the default 15 joints 3 and 6 stay stuck, and a joint that never moves leaves its parameters grouped
#: at that one angle)
EXCITATION = {"puma550": {"duration": 30.0, "amplitude": 0.6, "period": 8.0, "harmonics": 4, "seed": 2, "noise_seed": 5,
                          "wn": 15.0},
              "titan2": {"duration": 30.0, "amplitude": 0.6, "period": 8.0, "harmonics": 4, "seed": 2, "noise_seed": 5,
                         "wn": 40.0}}


def parameters_path(robot: str) -> Path:
    """The committed parameter file of ``robot``."""
    from experiments.paths import config_root

    return config_root() / "config" / "identified" / f"{robot}_contact.yaml"


def record_excitation(robot: str):
    """The simulator's recording (:class:`identification.data.Dataset`) of the excitation of ``robot``."""
    from experiments.ident_sim import make_sim, track
    from experiments.paths import config_file
    from identification.excitation import random_excitation

    spec = EXCITATION[robot]
    sim, cfg, model = make_sim(str(config_file(f"{robot}.yaml")), **{
        "sensor.noise_sigma": NOISE, "sensor.bandwidth": SENSOR_BANDWIDTH, "seed": spec["noise_seed"]})
    try:
        traj = random_excitation(model, np.ones(model.nq, bool), np.asarray(cfg.initial_positions, float),
                                 amplitude=spec["amplitude"], period=spec["period"], harmonics=spec["harmonics"],
                                 seed=spec["seed"])
        return track(sim, model, traj, spec["duration"], wn=spec["wn"])
    finally:
        sim.close()


def identify(robot: str, output: Path | None = None):
    """Record the excitation and identify: writes the parameter file (default :func:`parameters_path`)
    and returns the identification result."""
    from arm_description import urdf_path
    from arm_description.model import ArmModel
    from identification.data import write_csv
    from identification.pipeline import InertialOptions, Inputs, Outputs, inertial_from_files

    output = Path(output) if output is not None else parameters_path(robot)
    output.parent.mkdir(parents=True, exist_ok=True)
    ds = record_excitation(robot)
    model = ArmModel.from_urdf(urdf_path(robot))
    with tempfile.TemporaryDirectory() as tmp:
        csv = Path(tmp) / f"{robot}_excitation.csv"
        write_csv(csv, ds)
        return inertial_from_files(model, Inputs(str(csv)),
                                   Outputs(output, source=f"arm_sim {robot} excitation (experiments.contact_ident)"),
                                   InertialOptions(sensor_bandwidth=SENSOR_BANDWIDTH))


if __name__ == "__main__":
    import sys
    import time

    robots = sys.argv[1:] or list(EXCITATION)
    for name in robots:
        if name not in EXCITATION:
            sys.exit(f"usage: python -m experiments.contact_ident [{' '.join(EXCITATION)}]")
        t0 = time.perf_counter()
        identify(name)
        print(f"wrote {parameters_path(name)} ({time.perf_counter() - t0:.1f} s)")
