"""Offline closed loop: the arm_sim simulator and a joint controller, no DDS (tuning, checks, tests).

The loop is the node's lockstep contract without the transport: sample k -> torque estimate from
sample k -> one command -> ``ArmSimulator.advance`` (which applies it after ``command_delay``
periods). Gravity feed-forward, when on, is the model's g(q) at the measured positions, for every
joint and every controller alike.

:class:`TareEstimate` is ft_estimator's tare mode with remove_gravity (eqs 2.10-2.11), kept here so
that joint_controllers needs no ft_estimator: tau_i = -z_i · (M + (O_s - O_i) x F) applied to
w - w_tare, with O_i, z_i from ArmModel.joint_frames(q) in the sensor frame (O_s = 0); the DDS runs,
with the ft_estimator node, give the same numbers (tests/basesense/test_experiment_twin.py). The control laws never compute estimates
(they take tau_est as an input) and the node takes it from the ``estimated_joint_torque`` topic.
Pass ``estimator=`` to use another one.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from joint_controllers.laws import ArmController
from joint_controllers.trajectories import Trajectory


class TareEstimate:
    """tau = A(q)·(w − w_tare), eq 2.10 row by row; ``tare`` stores the wrench at rest."""

    def __init__(self, model):
        self.model = model
        self.w_tare = np.zeros(6)

    def torque_map(self, q) -> np.ndarray:
        """A(q), n x 6: row i = [-(O_s − O_i) x z_i ... ] such that tau_i = -z_i·(M + (O_s − O_i) x F)."""
        origins, axes = self.model.joint_frames(q)
        # -z·(M − O x F) = -z·M + z·(O x F) = -z·M + F·(z x O)
        rows = [np.concatenate([np.cross(z, o), -z]) for o, z in zip(origins, axes)]
        return np.array(rows)

    def tare(self, wrench) -> None:
        self.w_tare = np.asarray(wrench, dtype=float).copy()

    def __call__(self, q, wrench) -> np.ndarray:
        return self.torque_map(q) @ (np.asarray(wrench, dtype=float) - self.w_tare)


@dataclass
class Record:
    """One closed-loop run; arrays are (steps, n) in the simulator's joint order unless noted."""

    t: np.ndarray  # s, sample times
    q: np.ndarray  # rad, encoder positions (what the controller saw)
    q_true: np.ndarray
    qd: np.ndarray  # rad, desired
    command: np.ndarray  # N·m, sent
    tau_des: np.ndarray
    tau_est: np.ndarray
    transmitted: np.ndarray  # N·m, ground truth joint torque
    saturated: np.ndarray  # bool

    @property
    def error(self) -> np.ndarray:
        """rad, desired − true position (the thesis' tracking error; encoder error is ``qd - q``)."""
        return self.qd - self.q_true

    def stats_deg(self, joint: int, since: float = 0.0) -> tuple[float, float]:
        """RMS and max |error| of ``joint`` in degrees over t >= since."""
        sel = self.t >= since
        e = np.degrees(self.error[sel, joint])
        return float(np.sqrt(np.mean(e**2))), float(np.max(np.abs(e)))


def run(sim, model, controller: ArmController, trajectory: Trajectory, duration: float,
        estimator=None, gravity_ff: bool = True, q0=None, abort=None, retare_after: float = 0.0) -> Record:
    """Run ``duration`` s of closed loop from rest at ``q0`` (default: the sim's initial positions).

    ``abort(k, sample, outputs)`` may return True to stop early (e.g. a diverging trial).
    ``retare_after`` (s, 0 = never): the estimator tares again on the first sample that long after the
    first (ft_estimator's parameter of that name).
    """
    cfg = sim.config
    sample = sim.reset(cfg.initial_positions if q0 is None else q0)
    controller.reset()
    needs = controller.needs_estimate
    if estimator is None and any(needs):
        estimator = TareEstimate(model)
    tares = estimator is not None and hasattr(estimator, "tare")
    if tares:
        estimator.tare(sample.wrench)
    retare_at = sample.time + retare_after if tares and retare_after > 0.0 else None
    steps = int(round(duration / cfg.control_period))
    n = len(cfg.joint_names)
    rec = {k: np.zeros((steps, n)) for k in ("q", "q_true", "qd", "command", "tau_des", "tau_est", "transmitted")}
    sat = np.zeros((steps, n), dtype=bool)
    t = np.zeros(steps)
    zeros = np.zeros(n)
    done = steps
    for k in range(steps):
        sp = trajectory.sample(sample.time)
        if retare_at is not None and sample.time >= retare_at - 1e-9:
            estimator.tare(sample.wrench)
            retare_at = None
        est = estimator(sample.position, sample.wrench) if estimator is not None else None
        ff = model.gravity_torque(sample.position) if gravity_ff else zeros
        outs = controller.update(sample.position, sample.velocity, sp.position, sp.velocity,
                                 tau_est=est, tau_ff=ff, tau_ref=sp.torque)
        command = np.array([o.command for o in outs])
        t[k] = sample.time
        rec["q"][k], rec["q_true"][k], rec["qd"][k] = sample.position, sample.true_position, sp.position
        rec["command"][k], rec["tau_des"][k] = command, [o.tau_des for o in outs]
        rec["tau_est"][k] = np.nan if est is None else est
        rec["transmitted"][k] = sample.transmitted
        sat[k] = [o.saturated for o in outs]
        if not np.all(np.isfinite(command)):
            done = k + 1
            break
        if abort is not None and abort(k, sample, outs):
            done = k + 1
            break
        sample = sim.advance(command)
    return Record(t[:done], *(rec[k][:done] for k in ("q", "q_true", "qd", "command", "tau_des", "tau_est",
                                                      "transmitted")), sat[:done])
