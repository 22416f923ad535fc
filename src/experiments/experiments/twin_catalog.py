"""The offline twin of ``basesense experiment <name>`` (no DDS): the catalog's plan for one
controller (gains file section + trajectory and law overrides + arm_sim overrides, a seed) is
written as params files, read back with the nodes' own parameter code (arm_sim.config.offline_config,
joint_controllers.config), and run in lockstep by experiments.twin with the tare estimate
A(q)(w - w_tare) (ft_estimator's tare mode with remove_gravity, as the DDS runs use). Errors are
measured as the catalog's analysis does (experiments.metrics): desired minus TRUE joint position
(deg), the radial error of tool0 about the circle (mm), desired minus transmitted torque (N·m).

Used by tests/experiments/test_targets_offline.py (the thesis targets) and
tests/basesense/test_experiment_twin.py (the DDS experiment gives the same numbers)."""
from __future__ import annotations

import tempfile
import time
from dataclasses import replace
from pathlib import Path

import numpy as np

from experiments.paths import config_root



def experiment(name: str, gains_file: str | None = None, sim: dict | None = None):
    """Catalog experiment ``name``, optionally with another gains file and more arm_sim overrides."""
    from experiments.catalog import CATALOG

    exp = CATALOG[name]
    return replace(exp, sim={**exp.sim, **(sim or {})}, gains_file=gains_file or exp.gains_file)


def _watch(observe):
    """An ``abort`` hook of :func:`experiments.twin.run` that shows each sample to ``observe`` and never aborts."""
    def abort(k, sample, outputs) -> bool:
        observe(k, sample)
        return False
    return abort


def offline(name: str, controller: str, duration: float | None = None, gains_file: str | None = None,
            sim: dict | None = None, seed: int = 1, observe=None) -> dict:
    """Run one controller of catalog experiment ``name`` offline; its measures (plain numbers).

    ``observe(k, sample)``, if given, sees every sample the controller answers (e.g. to check the
    inputs the nodes would get); it cannot change the run."""
    from arm_sim.config import offline_config
    from arm_sim.simulator import ArmSimulator
    from experiments import metrics
    from experiments.plan import write_params
    from experiments.catalog import TorqueExperiment
    from experiments import twin
    from joint_controllers.config import joint_configs, offline_values, supervisor, trajectory_spec
    from joint_controllers.laws import ArmController
    from joint_controllers.trajectories import build

    t0, c0 = time.time(), time.process_time()
    exp = experiment(name, gains_file, sim)
    plan = exp.plan(controller, exp.robot, seed, config_root())
    with tempfile.TemporaryDirectory() as tmp:
        files = write_params(Path(tmp), plan)
        cfg, model = offline_config(str(files["arm_sim"]))
        values, _ = offline_values(str(files["joint_controller"]))
    if abs(values["control_period"] - cfg.control_period) > 1e-12:
        raise ValueError("sim and controller rates differ")
    names = model.joint_names
    sim_ = ArmSimulator(cfg)
    base = sim_.reset(cfg.initial_positions).position  # the node's trajectory starts at the first sample
    traj = build(trajectory_spec(values), base, names, model)
    controller = ArmController(joint_configs(values, model))  # the defaults of the unloaded model, as the node's
    if values["payload.mass"] > 0:  # an accepted payload: the nodes' model with it (basesense_ros.payload)
        from arm_description import urdf_path
        from arm_description.model import ArmModel
        from basesense_ros.payload import apply_payload

        model = ArmModel.from_urdf(urdf_path(values["robot"]))
        apply_payload(model, values)
    rec = twin.run(sim_, model, controller, traj,
                      duration or exp.duration, gravity_ff=bool(values["gravity_feedforward"]),
                      retare_after=float(plan.params["ft_estimator"].get("retare_after", 0.0)),
                      abort=None if observe is None else _watch(observe),
                      supervisor=supervisor(values, model), plausibility=True)
    # the safety supervisor's transitions (0 in a fault-free run: no false stop)
    out = {"wall_s": time.time() - t0, "cpu_s": time.process_time() - c0, "samples": int(rec.t.size),
           "supervisor_faults": float(len(rec.detections)), "implausible": rec.implausible}
    if rec.detections:
        out["supervisor_first_fault_t"] = float(rec.detections[0][0])
    if isinstance(exp, TorqueExperiment):
        j = names.index(exp.joints[0])
        for k, v in metrics.torque_tracking(rec.tau_des[:, j], rec.transmitted[:, j]).items():
            out[k] = v["value"]
        out["travel_rad"] = float(np.ptp(rec.q_true[:, j]))
        return out
    skip = exp.skip(rec.t - rec.t[0])  # a settling hold before the measures (measure_from)
    for joint in exp.joints:
        j = names.index(joint)
        suffix = "" if len(exp.joints) == 1 else f"_{joint}"
        for k, v in metrics.tracking(rec.qd[:, j], rec.q_true[:, j], skip).items():
            out[k + suffix] = v["value"]
    if exp.cartesian:
        s = {"order": names, "q_true": rec.q_true,
             **{joint: {"desired": rec.qd[:, names.index(joint)], "t": rec.t - rec.t[0]} for joint in exp.joints}}
        for k, v in exp._cartesian(s).items():
            out[k] = v["value"]
    return out
