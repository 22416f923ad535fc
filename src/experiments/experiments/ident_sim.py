"""Identification experiments on the simulator (arm_sim's ArmSimulator, no ROS): data for tests,
benchmarks and demos. Imports arm_sim lazily; the identification library itself never needs it.

- :func:`rest_stops`: the arm placed at each pose at rest, the sensor oversampled there (fast: no
  physics steps, fresh sensor noise per sample from the simulator's own sensor model);
- :func:`drive_stops`: the arm driven along straight joint-space lines between the poses by a
  computed-torque controller, stopped, settled and held while the sensor is sampled (full physics);
- :func:`track`: a computed-torque controller following a trajectory (excitation, validation);
- :func:`static_pass`: the sensor read with the arm at rest at given positions (thesis eq 4.30).
"""
from __future__ import annotations

import numpy as np

from experiments.twin import closed_loop
from identification.data import Dataset
from identification.motion import quintic_path


def make_sim(params_file: str | None = "config/puma550.yaml", **overrides):
    """(simulator, config, model) from an arm_sim parameter file and overrides by name."""
    from arm_sim.config import offline_config
    from arm_sim.simulator import ArmSimulator

    cfg, model = offline_config(params_file, **overrides)
    return ArmSimulator(cfg), cfg, model


def _read_at_rest(sim, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(true static wrench, one sensor reading) at rest at q (sensor state advanced by one read)."""
    w = sim.world.step_static(q).base_wrench
    sensor = sim.config.sensor
    if sensor.bandwidth > 0:
        sensor._filtered = np.array(w, dtype=float)  # at rest the sensor's low pass has settled
    else:
        sensor.filter(w, 0.0)
    return w, sensor.read()


def rest_stops(sim, poses: np.ndarray, samples_per_stop: int, period: float | None = None) -> Dataset:
    """Oversampled static readings at each pose (arm at rest there): one row per sample."""
    period = sim.config.control_period if period is None else period
    t, Q, W, Wt = [], [], [], []
    k = 0
    for q in np.asarray(poses, float):
        sim.world.reset(q)
        qm = sim.encoder.quantize(q)
        for _ in range(samples_per_stop):
            w_true, w = _read_at_rest(sim, q)
            t.append(k * period)
            Q.append(qm)
            W.append(w)
            Wt.append(w_true)
            k += 1
        k += int(round(1.0 / period))  # a second of travel between stops
    ds = Dataset(np.array(t), list(sim.config.joint_names), np.array(Q), np.array(W), source="sim:rest_stops")
    ds.extra["true_wrench"] = np.array(Wt)
    return ds


def static_pass(sim, positions: np.ndarray) -> np.ndarray:
    """Sensor readings (N, 6) with the arm stopped at each of ``positions`` (eqs 4.29-4.30)."""
    out = np.empty((len(positions), 6))
    for k, q in enumerate(np.asarray(positions, float)):
        out[k] = _read_at_rest(sim, q)[1]
    return out


#: record key -> Sample attribute of the simulated identification runs
TRACK_FIELDS = {"t": "time", "q": "position", "v": "velocity", "e": "effort", "w": "wrench", "tq": "true_position",
                "tv": "true_velocity", "ta": "true_acceleration", "tw": "true_wrench", "tr": "transmitted"}


def _append(rec: dict, sample, fields: dict) -> None:
    for key, attr in fields.items():
        rec[key].append(getattr(sample, attr))


class ComputedTorque:
    """tau = (M(q) + J)(qdd_d + Kp e + Kd de) + h(q, qd_d): tracking on encoder feedback, with the
    simulator's command delay compensated by evaluating the reference where the torque acts."""

    def __init__(self, model, rotor_inertia, period: float, delay: int, wn: float = 15.0, zeta: float = 1.0):
        self.model = model
        self.J = np.asarray(rotor_inertia, float)
        self.T = period
        self.delay = delay
        self.kp, self.kd = wn**2, 2 * zeta * wn

    def __call__(self, t: float, q: np.ndarray, qd: np.ndarray, ref) -> np.ndarray:
        qr, vr, _ = ref(np.array([t]))
        qr, vr = qr[0], vr[0]
        _, vh, _ = ref(np.array([t - 0.5 * self.T]))  # the encoder velocity is a backward difference
        ta = t + (self.delay + 0.5) * self.T
        qa, va, aa = ref(np.array([ta]))
        a = aa[0] + self.kp * (qr - q) + self.kd * (vh[0] - qd)
        return self.model.inverse_dynamics(q, va[0], a) + self.J * a


def track(sim, model, ref, duration: float, wn: float = 15.0, start=None) -> Dataset:
    """Follow ``ref(t) -> (q, qd, qdd)`` (arrays over t) from rest at ref(0) for ``duration`` s.

    Returns the samples (encoder positions and velocities, effort, sensor wrench) with the ground
    truth in ``extra`` (true_position, true_velocity, true_acceleration, true_wrench, transmitted).
    """
    cfg = sim.config
    q0 = ref(np.array([0.0]))[0][0] if start is None else np.asarray(start, float)
    ctl = ComputedTorque(model, cfg.rotor_inertia, cfg.control_period, cfg.command_delay, wn)
    steps = int(round(duration / cfg.control_period))
    rec = {k: [] for k in ("t", "q", "v", "e", "w", "tq", "tv", "ta", "tw", "tr")}

    def step(k, s):  # the samples after the first are recorded: the run's data starts one period in
        if k:
            _append(rec, s, TRACK_FIELDS)
        return ctl(s.time, s.position, s.velocity, ref)

    last, _ = closed_loop(sim, sim.reset(q0), step, steps)
    _append(rec, last, TRACK_FIELDS)
    ds = Dataset(np.array(rec["t"]), list(cfg.joint_names), np.array(rec["q"]), np.array(rec["w"]),
                 np.array(rec["v"]), np.array(rec["e"]), source="sim:track")
    for key, name in (("tq", "true_position"), ("tv", "true_velocity"), ("ta", "true_acceleration"),
                      ("tw", "true_wrench"), ("tr", "transmitted")):
        ds.extra[name] = np.array(rec[key])
    return ds


def drive_stops(sim, model, poses: np.ndarray, samples_per_stop: int, move_time: float = 1.0,
                settle_time: float = 0.5, wn: float = 15.0, hold: str = "servo") -> Dataset:
    """Drive through the poses on straight joint-space lines (the identification node's quintic,
    :func:`identification.motion.quintic_path`) by computed torque,
    settle for ``settle_time`` s, then hold while the sensor is sampled. ``hold``: 'servo' keeps the
    controller on (it hunts by an encoder count or so, a small dynamic wrench remains), 'freeze'
    holds the torque at the model's gravity torque at the measured position (stiction holds the
    joints that have it). Every sample (moving, settling, holding) is in the dataset."""
    poses = np.asarray(poses, float)
    cfg = sim.config
    T = cfg.control_period
    n_move, n_settle = int(round(move_time / T)), int(round(settle_time / T))
    s = sim.reset(poses[0])
    ctl = ComputedTorque(model, cfg.rotor_inertia, T, cfg.command_delay, wn)
    rec = {k: [] for k in ("t", "q", "v", "e", "w", "tq", "tw")}
    fields = {k: TRACK_FIELDS[k] for k in rec}
    for k, target in enumerate(poses):
        start = poses[max(k - 1, 0)]
        t0 = s.time

        def ref(t, t0=t0, start=start, target=target):
            return quintic_path(start, target, move_time, np.atleast_1d(t) - t0)

        moving = n_move if k else 0
        steps = moving + n_settle + samples_per_stop + cfg.command_delay
        frozen = []

        def step(i, s, ref=ref, moving=moving, frozen=frozen):
            if i:  # every sample after the segment's first is recorded (the first closed the last segment)
                _append(rec, s, fields)
            if hold == "freeze" and i >= moving + n_settle:
                if not frozen:
                    frozen.append(model.gravity_torque(s.position))
                return frozen[0]
            return ctl(s.time, s.position, s.velocity, ref)

        s, _ = closed_loop(sim, s, step, steps)
        _append(rec, s, fields)
    ds = Dataset(np.array(rec["t"]), list(cfg.joint_names), np.array(rec["q"]), np.array(rec["w"]),
                 np.array(rec["v"]), np.array(rec["e"]), source="sim:drive_stops")
    ds.extra["true_position"] = np.array(rec["tq"])
    ds.extra["true_wrench"] = np.array(rec["tw"])
    return ds
