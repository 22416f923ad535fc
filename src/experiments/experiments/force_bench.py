"""Offline force-control experiments of thesis ch. 3 (no DDS): the bench, the closed loop (the
force_controller node's session) and the three experiments. The measures themselves are in
:mod:`experiments.force_measures` (so the same definitions run on DDS recordings).

Set-up (thesis ch. 3.3-3.4.2). PUMA 550 joint 1 presses the eq 3.1 surface (K_env = 50 kN/m,
b_env = 100 N·s/m) with the tool0 origin, from the thesis' force configuration theta = (0, 0, 90°,
0, 0). In our URDF convention that pose folds the forearm back over the upper arm (forearm along +x
at theta3 = +90°): tool0 sits at (0.0575, 0.1455, 0.861) m, 0.156 m from the joint-1 axis. The
surface is the vertical plane through tool0 at q0 whose normal is minus the tool's direction of
motion for positive theta1 (d = J_1 / |J_1|, J_1 the joint-1 column of the linear Jacobian): a
positive joint-1 torque presses tool0 straight into it, and the contact force (horizontal) loads no
other joint (the columns of joints 2-5 are orthogonal to d at q0). The run starts at rest touching
the surface with zero force ("beginning in contact"). Joints 2-5 are held by PD + gravity
feed-forward with the shared outer-loop rule (:mod:`joint_controllers.outer_loop`).

Per control period (8 ms, the simulator's one-period command delay, 1 kHz physics), through
:func:`experiments.twin.closed_loop`: sample k -> torque estimate tau_est = A(q)(w - w_tare) (tare
mode of eqs 2.10-2.11, :func:`ft_estimator.modes.tare_torques`, A from ft_estimator.torque_map;
w_tare the tare's mean wrench or the first sample's, ``estimate_tare`` of :func:`run`) -> the
force_controller node's :class:`~force_control.session.ForceSession`: the tare phase, then the
contact force estimate (ContactEstimator, ``model_tare`` / ``normal``) -> the law under test for
joint 1 -> the optional safety supervisor, PD + gravity feed-forward for joints 2-5 ->
``ArmSimulator.advance``. The ground-truth contact force along the normal is recorded next to the
estimate.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

from experiments.twin import closed_loop
from force_control.session import ForceSession, SessionConfig, TareWindow
from ft_estimator.modes import SampleTerms, tare_torques
from experiments.paths import config_file
from force_control.contact import DEFAULT_SIGMA, ContactEstimatorConfig
from force_control.cycle import FORCE_LAWS, ForceCycle
from force_control.laws import ForceTask
from force_control.safety import ContactSupervisor
from force_control.schedules import LadderSchedule, StepSchedule
from joint_controllers.outer_loop import design, effective_inertia
from joint_controllers.supervisor import SupervisorConfig

THESIS_Q0 = (0.0, 0.0, math.pi / 2, 0.0, 0.0)

# the force laws compared (thesis Figs 3.7-3.9, 3.15-3.17, and ch. 5.2)
LAWS = FORCE_LAWS


# ------------------------------------------------------------------------------------ bench
@dataclass(frozen=True)
class ForceSetup:
    """One force set-up (module docstring): the arm_sim params file, the start configuration q0 (rad), the force
    joint (index) and contact frame, the surface stiffness K_env (N/m) and damping b_env (N·s/m, eq 3.1),
    base-sensor noise sigma per axis (N, N·m) and seed, control period (s), physics rate (Hz), joints with
    friction switched off and any other arm_sim parameter."""

    params_file: str = field(default_factory=lambda: str(config_file("puma550.yaml")))
    q0: tuple[float, ...] = THESIS_Q0
    joint: int = 0
    frame: str = "tool0"
    k_env: float = 50e3  # N/m
    b_env: float = 100.0  # N·s/m
    noise_sigma: tuple[float, ...] = (0.0,) * 6  # N, N·m
    seed: int = 1
    control_period: float = 0.008  # s
    physics_rate: float = 1000.0  # Hz
    frictionless: tuple[int, ...] = ()  # joints whose friction is switched off
    extra: tuple[tuple[str, object], ...] = ()  # any other arm_sim parameter (e.g. sensor.coupling)

    def sim_overrides(self, geometry: "Geometry", joint_names) -> dict:
        """The arm_sim parameter overrides of this set-up: start configuration, the eq 3.1 surface at ``geometry``
        (point, normal, stiffness, damping), sensor noise and seed, rates, and the friction switched off on
        ``frictionless`` joints (``joint_names``: URDF order)."""
        off = {f"friction.{joint_names[j]}.model": "none" for j in self.frictionless}
        off.update(dict(self.extra))
        return {**off, "initial_positions": list(self.q0), "surface.enabled": True,
                "surface.point": [float(x) for x in geometry.point],
                "surface.normal": [float(x) for x in geometry.normal],
                "surface.stiffness": float(self.k_env), "surface.damping": float(self.b_env),
                "sensor.noise_sigma": [float(x) for x in self.noise_sigma], "seed": int(self.seed),
                "control_period": float(self.control_period), "physics_rate": float(self.physics_rate)}


@dataclass(frozen=True)
class Geometry:
    """The contact geometry at q0: the surface point (tool0, m, sensor frame), the surface normal towards the arm,
    the push direction d = −normal (unit vectors, sensor frame) and the lever r = d . J_joint (m: contact force
    per N·m of force-joint torque is 1/r)."""

    point: np.ndarray  # surface point = tool0 at q0 (m, sensor frame)
    normal: np.ndarray  # surface normal towards the arm
    direction: np.ndarray  # the arm pushes along this (= -normal)
    lever: float  # m, d . J_joint: torque per newton on the force joint


def geometry(model, setup: ForceSetup) -> Geometry:
    """The surface through tool0 at q0 whose normal is minus the force joint's Jacobian column direction (module
    docstring), so a positive joint torque presses straight into it."""
    q0 = np.asarray(setup.q0, dtype=float)
    point = model.frame_placement(q0, setup.frame).translation.copy()
    J = model.frame_jacobian(q0, setup.frame)[:3]
    d = J[:, setup.joint] / np.linalg.norm(J[:, setup.joint])
    return Geometry(point, -d, d, float(d @ J[:, setup.joint]))


class Bench:
    """Simulator, model, geometry and the joints 2-5 hold for one set-up."""

    def __init__(self, setup: ForceSetup = ForceSetup()):
        from arm_sim.config import offline_config
        from arm_sim.simulator import ArmSimulator

        self.setup = setup
        _, model = offline_config(setup.params_file)
        self.geometry = geometry(model, setup)
        self.config, self.model = offline_config(setup.params_file,
                                                **setup.sim_overrides(self.geometry, model.joint_names))
        self.sim = ArmSimulator(self.config)
        self.q0 = np.asarray(setup.q0, dtype=float)
        self.n = self.model.nq
        self.period = setup.control_period
        self.delay = self.config.command_delay
        self.effort = np.asarray(self.config.effort_limit, dtype=float)
        self.task = ForceTask(tuple(self.geometry.direction), (setup.joint,), setup.frame)
        # the shared outer loop (bandwidth and damping rule) for every position-controlled joint
        self.outer = [design(effective_inertia(self.model, self.q0, j), self.period, self.delay)
                      for j in range(self.n)]

    def close(self) -> None:
        """Close the simulator (PyBullet client)."""
        self.sim.close()

    def joint_stiffness(self) -> np.ndarray:
        """Servo stiffness Kp of every joint under the shared outer loop (N·m/rad)."""
        return np.array([o.kp for o in self.outer])

    def contact_inertia(self) -> float:
        """J_eff = M_jj(q0) + rotor inertia of the force joint (kg·m²), the inertia of the contact mode
        (force_tuning's damping rule)."""
        return effective_inertia(self.model, self.q0, self.setup.joint)

    def cycle(self, law: str, gains: dict) -> ForceCycle:
        """The force joint's cycle for law ``law`` (gains keys: :func:`force_control.cycle.make_law`);
        the implicit laws' Kp, Kd default to the shared outer loop, K_env to the set-up's."""
        o = self.outer[self.setup.joint]
        return ForceCycle(self.model, law, gains, self.task, self.effort, self.period,
                          contact=self.contact_config(), k_env=self.setup.k_env, outer=(o.kp, o.kd))

    def contact_config(self) -> ContactEstimatorConfig:
        """model_tare / normal fit, weights from the configured noise (the default ratio when off)."""
        sigma = tuple(float(s) if s > 0 else d for s, d in zip(self.setup.noise_sigma, DEFAULT_SIGMA))
        return ContactEstimatorConfig(static="model_tare", solve="normal", frame=self.setup.frame,
                                      normal=tuple(float(x) for x in self.geometry.normal), sigma=sigma)


# -------------------------------------------------------------------------------- the loop
@dataclass
class ForceRun:
    """One closed-loop run; per-sample arrays."""

    t: np.ndarray  # s
    f_des: np.ndarray  # N
    f_true: np.ndarray  # N, ground-truth contact force along the normal (the surface's push)
    f_meas: np.ndarray  # N, base-sensor estimate (ContactEstimator)
    command: np.ndarray  # N·m, joint-1 command sent
    tau_des: np.ndarray  # N·m
    tau_est: np.ndarray  # N·m, joint-1 torque estimate
    q: np.ndarray  # rad, joint-1 encoder
    q_true: np.ndarray  # rad
    saturated: np.ndarray  # bool, joint-1 command at the effort limit
    stopped: np.ndarray  # bool, safety stop active
    reason: str = ""
    aborted: str = ""  # why the run ended early ("" = full length)

    def as_dict(self) -> dict:
        """The per-sample arrays as lists (plain JSON values)."""
        return {k: getattr(self, k).tolist() for k in ("t", "f_des", "f_true", "f_meas", "command", "tau_des",
                                                       "tau_est", "q", "q_true")}


TARE_TIME = 1.0  # s


class BenchStep:
    """One sample of the force_controller node on the bench: the node's own
    :class:`~force_control.session.ForceSession` (tare phase, schedule, cycle, holds), fed the torque
    estimate of ft_estimator's tare mode (eqs 2.10-2.11) with W_tare = the first sample's wrench
    (``"first"``, what ft_estimator does over DDS) or the session's tare (``"mean"``)."""

    FIELDS = ("t", "f_des", "f_true", "f_meas", "command", "tau_des", "tau_est", "q", "q_true")

    def __init__(self, bench: Bench, session: ForceSession, steps: int, estimate_tare: str, abort=None):
        self.bench, self.session, self.abort = bench, session, abort
        self.estimate_tare = estimate_tare
        self.pre = session.tare_samples
        self.tare = TareWindow(self.pre)  # the estimate's own "mean" tare (the session keeps its own)
        self.w_first = None
        self.cols = {k: np.zeros(steps) for k in self.FIELDS}
        self.saturated = np.zeros(steps, dtype=bool)
        self.stopped = np.zeros(steps, dtype=bool)
        self.reason, self.aborted, self.done = "", "", steps

    def __call__(self, k: int, s) -> np.ndarray | None:
        bench, j = self.bench, self.bench.setup.joint
        if self.w_first is None:
            self.w_first = s.wrench.copy()
        self.tare.add(k, s.position, s.wrench)
        tau_est = np.zeros(bench.n)
        if k >= self.pre:
            w_tare = self.tare.wrench if self.estimate_tare == "mean" else self.w_first
            tau_est = tare_torques(SampleTerms(bench.model, s.position), s.wrench, w_tare)
        out = self.session.step(s.position, s.velocity, s.wrench, tau_est)
        if out.phase == "tare":
            return out.command
        i = k - self.pre
        u = out.command
        self.stopped[i], self.reason = out.stopped, out.reason
        f_true = float(bench.geometry.normal @ s.contact_force)
        for key, val in (("t", out.t), ("f_des", out.f_des), ("f_true", f_true), ("f_meas", out.f_meas),
                         ("command", u[j]), ("tau_des", out.tau_des[0]), ("tau_est", tau_est[j]),
                         ("q", s.position[j]), ("q_true", s.true_position[j])):
            self.cols[key][i] = val
        self.saturated[i] = abs(u[j]) >= float(bench.effort[j]) * (1 - 1e-9)
        if not np.all(np.isfinite(u)):
            self.done, self.aborted = i + 1, "non-finite command"
            return None
        if self.abort is not None:
            why = self.abort(i, f_true, u[j], s.true_position[j] - bench.q0[j])
            if why:
                self.done, self.aborted = i + 1, why
                return None
        return u

    def record(self) -> ForceRun:
        """The ForceRun of the force-task samples answered (the tare phase is not recorded)."""
        d = self.done
        return ForceRun(*(self.cols[key][:d] for key in self.FIELDS), self.saturated[:d], self.stopped[:d],
                        self.reason, self.aborted)


def run(bench: Bench, cycle: ForceCycle, schedule, duration: float, supervisor: ContactSupervisor | None = None,
        abort=None, estimate_tare: str = "mean", guard: SupervisorConfig | None = None) -> ForceRun:
    """``duration`` s of closed loop from rest at q0 touching the surface.

    First ``TARE_TIME`` s of tare phase (the force joint on its gravity feed-forward alone, the others
    held by PD; the tare: mean wrench and position over its second half, as a real tare averages the
    sensor); then ``cycle`` runs the force joint
    (:class:`ForceCycle`: contact estimate, law, optional supervisor) while joints 2-5 hold q0 with
    PD + gravity feed-forward: the force_controller node's session, sample by sample. Times in the
    record (and the schedule's t) count from the end of the tare. ``abort(k, f_true, command, dq)``
    may return a reason string to stop early.

    ``estimate_tare``: the W_tare of the torque estimate, ``"mean"`` (the tare above) or ``"first"``
    (the wrench of the very first sample: what ft_estimator's ``tare`` mode does over DDS, so the
    offline run is the same computation as a lockstep run of the force_controller node).

    ``guard``: the controllers' safety supervisor the session runs (:mod:`joint_controllers.supervisor`);
    default the force_controller node's default (``supervisor.*`` parameters at their defaults).
    """
    if estimate_tare not in ("mean", "first"):
        raise ValueError(f"estimate_tare = '{estimate_tare}' is not one of ['mean', 'first']")
    if supervisor is not None:
        cycle.supervisor = supervisor
    config = SessionConfig(law=cycle.name, gains={}, task=bench.task, effort_limits=tuple(bench.effort),
                           period=bench.period, schedule=schedule,
                           hold_gains=tuple((o.kp, o.kd) for o in bench.outer),
                           hold_positions=tuple(bench.q0), tare_time=TARE_TIME,
                           supervisor=SupervisorConfig(period=bench.period) if guard is None else guard)
    session = ForceSession(bench.model, config, cycle=cycle)
    steps = int(round(duration / bench.period))
    step = BenchStep(bench, session, steps, estimate_tare, abort)
    closed_loop(bench.sim, bench.sim.reset(bench.q0), step, session.tare_samples + steps)
    return step.record()


def divergence(bench: Bench, force_max: float, runaway: float = 0.02):
    """Abort test of a run: the command at the effort limit (the torque loop's instability ends in
    saturation), the contact force above ``force_max`` N, or the joint more than ``runaway`` rad
    from q0 (it left the surface: 0.02 rad is 3 mm at the tool)."""
    limit = float(bench.effort[bench.setup.joint]) * 0.99

    def check(k, f_true, command, dq):
        if abs(command) >= limit:
            return "saturated"
        if f_true > force_max:
            return "force"
        if abs(dq) > runaway:
            return "runaway"
        return ""
    return check


# ------------------------------------------------------------------------------ experiments
STEP = 10.0  # N, Figs 3.7-3.9
STEP_AT = 0.1  # s
STEP_DURATION = 20.0  # s; final window = the last half (about 10 s)
LADDER = (0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0)  # N
LADDER_BASE = 5.0  # N


def force_step(name: str, gains: dict, setup: ForceSetup = ForceSetup(), step: float = STEP,
               t_step: float = STEP_AT, duration: float = STEP_DURATION, bench: Bench | None = None,
               estimate_tare: str = "mean") -> dict:
    """Experiment 1: a ``step`` N step from touching; metrics of the true and the measured force
    (``estimate_tare``: see :func:`run`)."""
    from experiments.force_measures import step_metrics

    own = bench is None
    bench = Bench(setup) if own else bench
    try:
        r = run(bench, bench.cycle(name, gains), StepSchedule(step, t_step), duration,
                abort=divergence(bench, 10 * step), estimate_tare=estimate_tare)
    finally:
        if own:
            bench.close()
    out = {"law": name, "gains": dict(gains), "aborted": r.aborted, "run": r}
    if not r.aborted:
        out["metrics"] = step_metrics(r.t, r.f_true, step, t_step).as_dict()
        out["metrics_measured"] = step_metrics(r.t, r.f_meas, step, t_step).as_dict()
    return out


LADDER_HOLD = 5.0  # s: the measured second half is >= 3.5 time constants of the 1.43 rad/s pole


def ladder_run(bench: Bench, name: str, gains: dict, size: float, base: float = LADDER_BASE,
               hold: float = LADDER_HOLD, holds: int = 8) -> tuple[ForceRun, LadderSchedule]:
    """One resolution ladder of ``size`` N about ``base`` N (LadderSchedule: ramp 1 s, start 3 s, ``holds`` holds of
    ``hold`` s) under law ``name``; aborted on divergence (contact force above 3·(base + size) + 20 N, saturation
    or runaway). Returns the run and its schedule."""
    sched = LadderSchedule(size, base=base, ramp=1.0, start=3.0, hold=hold, holds=holds)
    r = run(bench, bench.cycle(name, gains), sched, sched.duration,
            abort=divergence(bench, 3 * (base + size) + 20.0))
    return r, sched


def force_resolution(name: str, gains: dict, setup: ForceSetup = ForceSetup(), sizes=LADDER,
                     signals=("true", "measured"), cutoff: float = 2.0, keep_runs: bool = False,
                     progress=None) -> dict:
    """Experiments 2 and 3: the resolution measure (force_measures) over a ladder of sizes, one run
    per size (from the largest down).

    ``signals``: which force signals are measured, ``true`` (the simulator's contact force) and/or
    ``measured`` (the base-sensor contact estimate)."""
    from experiments.force_measures import ladder_result, resolution

    bench = Bench(setup)
    per_signal = {s: [] for s in signals}  # (size, LadderResult or None if the run diverged)
    runs, aborts, noise = {}, {}, []
    try:
        for size in sorted(sizes, reverse=True):
            r, sched = ladder_run(bench, name, gains, size)
            entry = {}
            for sig in signals:
                res = None
                if not r.aborted:
                    f = r.f_true if sig == "true" else r.f_meas
                    res = ladder_result(r.t, f, sched.windows(), size, bench.period, cutoff)
                per_signal[sig].append((size, res))
                entry[sig] = res
            if not r.aborted:
                noise.append(measurement_noise(r, bench.period, cutoff))
            if r.aborted:
                aborts[size] = r.aborted
            if keep_runs:
                runs[size] = r
            if progress:
                progress(name, size, r.aborted, entry)
    finally:
        bench.close()
    out = {"law": name, "gains": dict(gains), "noise_sigma": list(setup.noise_sigma), "cutoff": cutoff,
           "aborted": aborts, "diverged_sizes": sorted(aborts),
           "measurement_noise": {k: float(np.mean([x[k] for x in noise])) for k in noise[0]} if noise else {}}
    for sig, results in per_signal.items():
        out[sig] = {"resolution": resolution(results),
                    "ladder": [res.as_dict() if res is not None else {"size": size, "aborted": aborts[size]}
                               for size, res in results]}
    if keep_runs:
        out["runs"] = runs
    return out


def measurement_noise(r: ForceRun, period: float, cutoff: float) -> dict:
    """How far the base-sensor force estimate is from the true force (N): raw and after the
    measurement filter (std of the difference, after the first second)."""
    from experiments.force_measures import butterworth

    sel = r.t >= 1.0
    raw = r.f_meas - r.f_true
    filt = butterworth(r.f_meas, period, cutoff) - butterworth(r.f_true, period, cutoff)
    return {"raw_std": float(raw[sel].std()), "filtered_std": float(filt[sel].std())}


def force_noise(name: str, gains: dict, sigma=DEFAULT_SIGMA, seed: int = 1, setup: ForceSetup = ForceSetup(),
                **kw) -> dict:
    """Experiment 3: the resolution with base-sensor noise (sigma per axis, seeded), measured on the
    Butterworth-filtered base-sensor estimate (``measured``) and on the true force."""
    noisy = replace(setup, noise_sigma=tuple(float(s) for s in sigma), seed=int(seed))
    return force_resolution(name, gains, noisy, signals=kw.pop("signals", ("measured", "true")), **kw)
