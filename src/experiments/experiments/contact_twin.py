"""The offline twin of contact sensing (issue 14): arm motions, scripted contacts, the base sensor.

ROS-free and without physics steps, so that the acceptance tests can run hundreds of contacts in
seconds. The arm's TRUE motion (q, q̇, q̈, mutually consistent) is a stiff position loop following a
trajectory: the desired position passed through a critically damped second-order response
(``servo_hz``), integrated at 1 kHz and sampled at the control period; it stands for the closed
loop of the position experiments (their controllers track within millidegrees). The sensor reads the
base wrench of the TRUE model (URDF parameters) for that motion, plus every scripted contact
(F, p x F) (Newton-Euler of the whole arm: exact for the given motion), plus seeded Gaussian noise;
the encoder quantizes q. The estimator sees only the encoder and the sensor, and its model has
the IDENTIFIED parameters (:func:`models`: an identification run with the project's own
``basesense identify inertial`` on the simulator's data, :mod:`experiments.contact_ident`).

Motions: :func:`experiment_motions` (the position experiments' trajectories, from the catalog) and
:func:`fast_motion` (every joint at up to 60 deg/s).
"""
from __future__ import annotations

import tempfile
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from arm_description import urdf_path
from arm_description.model import ArmModel

DEG = np.pi / 180.0
NOISE = np.array([0.5, 0.5, 0.5, 0.05, 0.05, 0.05])  # the sensor noise (N, N·m)
ROBOTS = {"puma550": {"period": 0.008, "encoder": 1.0123e-4, "q0": [-3.1416, 0.0, -1.5708, 0.0, 0.0]},
          "titan2": {"period": 0.007, "encoder": 1.5184e-3, "q0": [0.0, -0.3, -1.2, 0.0, 0.0, 0.0]}}


@dataclass
class Motion:
    """A true joint motion sampled at the control period: t (N,), q, v, a (N, n)."""

    name: str
    robot: str
    t: np.ndarray
    q: np.ndarray
    v: np.ndarray
    a: np.ndarray

    @property
    def max_speed_deg_s(self) -> float:
        """The fastest joint speed of the motion (deg/s)."""
        return float(np.abs(self.v).max() / DEG)


@dataclass(frozen=True)
class Contact:
    """A scripted contact: force (3,) N in the sensor frame at ``point`` (3,) in the frame of
    ``link``'s body, from ``start`` for ``duration`` s (the point moves with the link)."""

    link: str
    point: np.ndarray
    force: np.ndarray
    start: float
    duration: float = np.inf


@dataclass
class Recording:
    """What the estimator sees (t, encoder q (N, n), measured wrench (N, 6)) and the truth (the
    contact wrench (N, 6) about the sensor centre, the contact point (N, 3) in the sensor frame)."""

    motion: Motion
    q_encoder: np.ndarray
    measured: np.ndarray
    contact_wrench: np.ndarray
    contact_point: np.ndarray = field(default=None)


def smootherstep(x) -> np.ndarray:
    """0 -> 1 for x in [0, 1] with zero first and second derivatives at both ends (6x^5 - 15x^4 + 10x^3):
    a motion that starts from rest with a bounded jerk."""
    x = np.clip(x, 0.0, 1.0)
    return x * x * x * (x * (6 * x - 15) + 10)


def servo(desired: np.ndarray, period: float, servo_hz: float = 20.0) -> tuple:
    """(q, v, a) (N, n): the critically damped second-order response (natural frequency ``servo_hz``)
    to the desired positions (N, n) sampled at ``period`` and interpolated linearly between samples
    (so that the acceleration is continuous), discretised exactly (matrix exponential with a
    first-order hold), starting at rest on the first desired position."""
    from scipy.linalg import expm

    wn = 2 * np.pi * servo_hz
    # state (q, v, d, d'): q'' = wn² (d - q) - 2 wn q', d' constant over a period
    M = np.zeros((4, 4))
    M[0, 1] = 1.0
    M[1, 0], M[1, 1], M[1, 2] = -wn * wn, -2 * wn, wn * wn
    M[2, 3] = 1.0
    E = expm(M * period)
    N = desired.shape[0]
    slope = np.zeros_like(desired)
    slope[:-1] = np.diff(desired, axis=0) / period
    Q, V = np.empty_like(desired), np.empty_like(desired)
    q, v = desired[0].copy(), np.zeros(desired.shape[1])
    for k in range(N):
        Q[k], V[k] = q, v
        d, s = desired[k], slope[k]
        q, v = E[0, 0] * q + E[0, 1] * v + E[0, 2] * d + E[0, 3] * s, E[1, 0] * q + E[1, 1] * v + E[1, 2] * d + E[1, 3] * s
    A = wn * wn * (desired - Q) - 2 * wn * V
    return Q, V, A


def fast_motion(robot: str, speed_deg_s: float = 60.0, duration: float = 6.0, ramp: float = 2.0) -> Motion:
    """Every joint at once: q_i = q0_i + A_i e(t) sin(w t + phi_i) - A_i e(t) sin(phi_i), peak speed
    ``speed_deg_s`` (A w), w = 2 rad/s, with an envelope e rising over ``ramp`` s from rest (:func:`smootherstep`)."""
    spec = ROBOTS[robot]
    period = spec["period"]
    q0 = np.array(spec["q0"])
    n = q0.size
    w = 2.0
    A = speed_deg_s * DEG / w * np.ones(n)
    phi = np.linspace(0.0, np.pi, n, endpoint=False)
    t = np.arange(int(round(duration / period))) * period
    e = smootherstep(t / ramp)
    desired = q0 + A * e[:, None] * (np.sin(w * t[:, None] + phi) - np.sin(phi))
    fine = np.gradient(desired, t, axis=0)  # the envelope adds to A w: scale to the peak speed asked
    desired = q0 + (desired - q0) * (speed_deg_s * DEG / np.abs(fine).max())
    q, v, a = servo(desired, period)
    return Motion(f"{robot}-multi-joint-{speed_deg_s:g}deg_s", robot, t, q, v, a)


def abrupt_start(robot: str, speed_deg_s: float, duration: float = 3.0, start: float = 0.5) -> Motion:
    """An abrupt start: from rest, every joint commanded at once to ``speed_deg_s`` (alternating signs)
    from ``start`` s on, a velocity step in the desired motion; the servo's acceleration jumps to
    about wn x speed (PUMA at 20 deg/s: 14 rad/s² within one period), unlike :func:`fast_motion`'s
    smooth start."""
    spec = ROBOTS[robot]
    period = spec["period"]
    q0 = np.array(spec["q0"])
    t = np.arange(int(round(duration / period))) * period
    sign = np.where(np.arange(q0.size) % 2, -1.0, 1.0)
    desired = q0 + speed_deg_s * DEG * sign * np.clip(t - start, 0.0, None)[:, None]
    q, v, a = servo(desired, period)
    return Motion(f"{robot}-abrupt-start-{speed_deg_s:g}deg_s", robot, t, q, v, a)


def calibration_motion(robot: str, speed_deg_s: float = 60.0, duration: float = 16.0, seed: int = 11) -> Motion:
    """The free-motion run the residual band is fitted on (``contact_sensing.calibrate``): every joint
    a sum of two sines (1.3 and 3.1 rad/s, seeded phases; not the frequencies of :func:`fast_motion`),
    from rest, peak joint speed ``speed_deg_s``, then the same at a twentieth of the speed."""
    spec = ROBOTS[robot]
    period = spec["period"]
    q0 = np.array(spec["q0"])
    rng = np.random.default_rng(seed)
    t = np.arange(int(round(duration / period))) * period
    e = smootherstep((t - 0.3) / 2.0)  # 0.3 s at rest (the tare), then from rest over 2 s
    phases = rng.uniform(0, 2 * np.pi, size=(2, q0.size))
    wave = np.sin(1.3 * t[:, None] + phases[0]) + 0.5 * np.sin(3.1 * t[:, None] + phases[1])
    wave = e[:, None] * (wave - wave[0])
    slow = (1.0 - 0.95 * smootherstep((t - duration / 2) / 2.0 + 0.5))[:, None]  # to 1/20 of the speed
    fine = np.gradient(wave, t, axis=0)
    desired = q0 + wave * slow * (speed_deg_s * DEG / np.abs(fine).max())
    q, v, a = servo(desired, period)
    return Motion(f"{robot}-calibration", robot, t, q, v, a)


def experiment_motions(stride: float = 0.05) -> list[Motion]:
    """The position experiments' trajectories (the catalog's, built as the joint_controller node
    builds them, from the arm_sim initial positions of the experiment), over their durations.
    ``puma-torque-tracking`` tracks a torque below static friction: its motion is a hold. The
    ``titan-payload`` motion is run without its payload (the payload estimate is another part of
    issue 14)."""
    from arm_sim.config import offline_config
    from basesense_ros.param_spec import flatten
    from experiments.catalog import CATALOG, TorqueExperiment
    from experiments.paths import config_root
    from experiments.plan import write_params
    from joint_controllers.config import base_params, trajectory_spec
    from joint_controllers.trajectories import build

    out = []
    for name, exp in CATALOG.items():
        if exp.robot not in ROBOTS or not hasattr(exp, "trajectory") or getattr(exp, "cartesian", None) is None \
                and not hasattr(exp, "joints"):
            continue
        if exp.name.startswith(("puma-force", "titan-force")) or "force" in type(exp).__name__.lower():
            continue
        controller = exp.controllers[-1]
        plan = exp.plan(controller, exp.robot, 1, config_root())
        with tempfile.TemporaryDirectory() as tmp:
            files = write_params(Path(tmp), plan)
            cfg, model = offline_config(str(files["arm_sim"]))
        # the trajectory parameters alone (the node's defaults and the experiment's values; the
        # gains, whose design takes seconds, do not shape the desired motion)
        values = {p.name: p.default for p in base_params()}
        given = flatten(plan.params["joint_controller"])
        values.update({k: v for k, v in given.items() if k.startswith("trajectory.")})
        period = cfg.control_period
        t = np.arange(int(round(exp.duration / period))) * period
        q0 = np.asarray(cfg.initial_positions, dtype=float)
        if isinstance(exp, TorqueExperiment):
            desired = np.tile(q0, (t.size, 1))
        else:
            traj = build(trajectory_spec(values), q0, model.joint_names, model)
            # evaluated every ``stride`` s and interpolated (a circle's every sample is an IK solve);
            # these motions are slower than 2 deg/s, the interpolation error is below 1e-7 rad
            coarse = np.append(t[:: max(1, int(round(stride / period)))], t[-1])
            knots = np.array([traj.sample(tk).position for tk in coarse])
            desired = np.stack([np.interp(t, coarse, knots[:, j]) for j in range(q0.size)], axis=1)
        q, v, a = servo(desired, period)
        out.append(Motion(name, exp.robot, t, q, v, a))
    return out


def models(robot: str) -> tuple[ArmModel, ArmModel, object]:
    """(true model, identified model, sensor calibration) of ``robot``: the URDF, and the URDF with the
    parameters that ``basesense identify inertial`` found on the simulator's excitation run
    (:mod:`experiments.contact_ident`, the committed ``config/identified/<robot>_contact.yaml``)
    applied as the contact_estimator node applies its ``parameters_file``, with the file's sensor
    offset (:class:`ft_estimator.calibration.Calibration`)."""
    from experiments.contact_ident import parameters_path
    from ft_estimator.identified import load_parameters

    true = ArmModel.from_urdf(urdf_path(robot))
    ident = ArmModel.from_urdf(urdf_path(robot))
    parameters = load_parameters(parameters_path(robot))
    parameters.apply(ident)
    return true, ident, parameters.calibration


def record(true: ArmModel, motion: Motion, contacts=(), noise=NOISE, seed: int = 0,
           encoder: float | None = None) -> Recording:
    """The sensor and encoder readings of ``motion`` with ``contacts`` (module docstring)."""
    rng = np.random.default_rng(seed)
    N = motion.t.size
    res = ROBOTS[motion.robot]["encoder"] if encoder is None else encoder
    q_enc = np.round(motion.q / res) * res if res > 0 else motion.q.copy()
    measured = np.array([true.base_wrench(motion.q[k], motion.v[k], motion.a[k]) for k in range(N)])
    contact = np.zeros((N, 6))
    point = np.full((N, 3), np.nan)
    if contacts:
        frames = {c.link for c in contacts}
        body_of = {name: true.model.frames[true.model.getFrameId(name)].parentJoint for name in frames}
        Rs, ps, _ = true.body_placements_batch(motion.q)
        for c in contacts:
            on = (motion.t >= c.start) & (motion.t < c.start + c.duration)
            j = body_of[c.link] - 1
            p = ps[on, j] + np.einsum("nij,j->ni", Rs[on, j], np.asarray(c.point, float))
            F = np.broadcast_to(np.asarray(c.force, float), p.shape)
            contact[on, :3] += F
            contact[on, 3:] += np.cross(p, F)
            point[on] = p
    measured = measured + contact + rng.normal(size=(N, 6)) * np.asarray(noise, float)
    return Recording(motion, q_enc, measured, contact, point)


def contact_point(model: ArmModel, q, contact: Contact) -> np.ndarray:
    """Where ``contact``'s point is in the sensor frame at q (3,)."""
    body = model.model.frames[model.model.getFrameId(contact.link)].parentJoint
    Rs, ps = model.body_placements(q)
    return ps[body - 1] + Rs[body - 1] @ np.asarray(contact.point, float)


def with_contact(residual, wrench, matched=None):
    """The residual of the same sample with the contact wrench (6,) added to the measurement: the
    residual is linear in the measured wrench (the prediction depends on q only); ``matched`` the
    contact wrench through the matched residual's filter H (``ResidualModel(matched=True)``)."""
    from dataclasses import replace

    if residual.matched is None:
        return replace(residual, wrench=residual.wrench + np.asarray(wrench, float))
    return replace(residual, wrench=residual.wrench + np.asarray(wrench, float),
                   matched=residual.matched + np.asarray(matched, float))


def random_contact(geometry, motion: Motion, rng: np.random.Generator, force_range=(10.0, 100.0),
                   cone_deg: float = 70.0, after: float = 2.5, before: float = 0.5,
                   clearance: float = 0.03) -> tuple[Contact, int]:
    """A random single contact during ``motion`` and its onset sample: onset uniform in
    [``after``, end - ``before``] s; link uniform among the links with geometry; point uniform over
    that link's surface, not inside another link's shape at the onset; force magnitude uniform in
    ``force_range`` N, direction uniform within ``cone_deg`` of the inward normal (a contact pushes;
    70 deg is a friction coefficient up to 2.7), fixed in the sensor frame while the point moves with
    the link; the object that pushes comes from outside: no other link on the line of the force within
    ``clearance`` m before the point (the room an object needs; ``contact_sensing.isolation``)."""
    from contact_sensing.geometry import distance_to_point, line_interval, sample_surface, surface_normal

    ks = np.flatnonzero((motion.t >= after) & (motion.t <= motion.t[-1] - before))
    while True:
        k0 = int(rng.choice(ks))
        link = geometry.links[rng.integers(len(geometry.links))]
        shapes = [s for s in geometry.shapes if s.link == link]
        areas = np.array([s.surface_area() for s in shapes])
        shape = shapes[rng.choice(len(shapes), p=areas / areas.sum())]
        local = sample_surface(shape, rng)
        placed = geometry.place(motion.q[k0])
        Rb, pb = geometry.body_frames(motion.q[k0])
        x = pb[shape.body - 1] + Rb[shape.body - 1] @ local
        if any(s.link != link and distance_to_point(s, R, c, x[None])[0] < 1e-3 for s, R, c in placed):
            continue
        R, c = next((R, c) for s, R, c in placed if s is shape)
        inward = -surface_normal(shape, R, c, x)
        while True:
            u = rng.normal(size=3)
            u /= np.linalg.norm(u)
            if u @ inward >= np.cos(np.radians(cone_deg)):
                break
        crossings = [line_interval(s, Rs, cs, x, u) for s, Rs, cs in placed if s.link != link]
        if any(h is not None and h[0] < 0.0 and h[1] > -clearance for h in crossings):
            continue
        force = u * rng.uniform(*force_range)
        return Contact(link, local, force, float(motion.t[k0])), k0


# ------------------------------------------------------------------ the estimator on the twin
#: the derivative filter of each arm (the svf's cutoff): 5 Hz on the PUMA's 1e-4 rad encoders; 2 Hz on
#: the Titan's 1.5e-3 rad ones, whose quantization steps a faster filter turns into acceleration ripple
CUTOFF = {"puma550": 5.0, "titan2": 2.0}
#: the matched residual's H (detection, ``ResidualModel(matched=...)``): 10 Hz on the PUMA (a 10 N contact
#: through H reaches the threshold within 3 periods; at 5 Hz not always), the Titan's 2 Hz
MATCHED_CUTOFF = {"puma550": 10.0, "titan2": 2.0}
TARE = 10  # samples at rest at the start of every run
#: both arms test the lag-matched residual (``ResidualModel(matched=True)``): an unmatched one alarms at
#: abrupt motion starts (the derivative filter's lag leaves the inertial wrench unpredicted)
MATCHED = True


@dataclass
class Rig:
    """One arm's contact-sensing set-up on the twin: the true and the identified model, the filter,
    the band fitted on :func:`calibration_motion` (seeded noise), the collision geometry, the
    identified sensor calibration (offset) the residual applies to the readings."""

    robot: str
    true: ArmModel
    ident: ArmModel
    filter: object
    band: object
    geometry: object
    calibration: object = None
    matched: object = None  # the matched residual's H (FilterConfig)


_RIGS: dict = {}


def rig(robot: str) -> Rig:
    """The :class:`Rig` of ``robot`` (built once per process: the band fit takes seconds)."""
    if robot not in _RIGS:
        from contact_sensing.calibrate import fit_band
        from contact_sensing.geometry import ArmGeometry
        from contact_sensing.residual import Band
        from ft_estimator.differentiation import FilterConfig

        true, ident, calibration = models(robot)
        fc = FilterConfig(cutoff=CUTOFF[robot])
        partial = Rig(robot, true, ident, fc, Band(NOISE, np.zeros(6)), ArmGeometry(ident), calibration,
                      FilterConfig(cutoff=MATCHED_CUTOFF[robot]))
        cal = residual_run(partial, calibration_motion(robot), seed=1)[TARE:]
        partial.band = fit_band(np.array([r.test for r in cal]), np.array([r.dynamic for r in cal]), NOISE)
        _RIGS[robot] = partial
    return _RIGS[robot]


def guard(r: Rig) -> int:
    """``ContactConfig.guard`` of the rig: twice the matched residual's delay 2 zeta / wn in samples (the
    contact's first samples, which its test sees late, stay out of the baseline); 0 unmatched."""
    if not MATCHED:
        return 0
    wn = 2.0 * np.pi * r.matched.cutoff
    return int(np.ceil(2.0 * 2.0 * r.matched.damping / wn / ROBOTS[r.robot]["period"]))


def residual_run(r: Rig, motion: Motion, seed: int, contacts=(), matched: bool | None = None) -> list:
    """The per-sample residuals (``contact_sensing.residual.Residual``) of ``motion`` recorded with
    ``contacts`` and seeded noise, as the node computes them (``matched`` None: :data:`MATCHED`)."""
    matched = MATCHED if matched is None else matched
    from contact_sensing.residual import ResidualModel

    rec = record(r.true, motion, contacts, seed=seed)
    model = ResidualModel(r.ident, r.band, r.filter, r.calibration, tare=TARE, matched=r.matched if matched else None)
    return [model.update(motion.t[k], rec.q_encoder[k], rec.measured[k]) for k in range(motion.t.size)]


def contact_trial(r: Rig, motion: Motion, free: list, contact: Contact, k0: int, config=None,
                  pre: int | None = None, post: int = 24) -> dict:
    """One contact from sample k0 on, added to the free-motion residuals ``free`` (exact: the residual
    is linear in the measured wrench, :func:`with_contact`), the estimator run from ``pre`` samples
    before to ``post`` after the onset. Returns the detection latency (samples from the onset to the
    first detected sample; None if never, or if it fired before the onset: then ``false_alarm``), the
    last state's isolation and peak force, and the truth (link, point and force at the last sample)."""
    from contact_sensing.estimator import ContactConfig, ContactEstimator
    from ft_estimator.differentiation import Differentiator

    config = config or ContactConfig(reaction="none", guard=guard(r))
    est = ContactEstimator(None, r.geometry, config)
    pre = config.baseline + config.guard + 5 if pre is None else pre
    shaper = Differentiator(r.matched, 6)  # the matched residual's H on the contact wrench (zero before the onset)
    latency, false_alarm, state, p = None, False, None, None
    for k in range(max(k0 - pre, TARE), min(k0 + post + 1, motion.t.size)):
        res = free[k]
        wc = np.zeros(6)
        if k >= k0:
            p = contact_point(r.true, motion.q[k], contact)
            wc = np.concatenate([contact.force, np.cross(p, contact.force)])
        shaper.update(motion.t[k], wc)
        if k >= k0:
            res = with_contact(res, wc, shaper.position)
        state = est.step(motion.q[k], res)
        if state.detected and latency is None:
            if k < k0:
                false_alarm = True
            else:
                latency = k - k0
    return {"latency": None if false_alarm else latency, "false_alarm": false_alarm, "state": state,
            "link": contact.link, "point": p, "force": np.asarray(contact.force, float)}


def node_parameters(robot: str) -> dict:
    """contact_estimator parameters of ``robot`` from its :class:`Rig`: the filter and the fitted band."""
    r = rig(robot)
    return {"robot": robot, "filter.cutoff": float(r.filter.cutoff), "residual.matched": MATCHED,
            "residual.matched_cutoff": float(r.matched.cutoff), "isolation.guard": guard(r), "tare_samples": TARE,
            "sensor.noise_sigma": [float(x) for x in r.band.sensor],
            "model.error": [round(float(x), 4) for x in r.band.model], "model.relative": round(float(r.band.relative), 4)}


def write_config(root: Path) -> list[Path]:
    """config/contact_estimator.yaml (PUMA) and config/contact_estimator_titan2.yaml from
    :func:`node_parameters` (``python -m experiments.contact_twin --write-config``)."""
    import yaml

    out = []
    for robot, name in (("puma550", "contact_estimator.yaml"), ("titan2", "contact_estimator_titan2.yaml")):
        nested: dict = {}
        for key, value in node_parameters(robot).items():  # dotted names as the nested YAML of ROS params files
            *parents, leaf = key.split(".")
            node = nested
            for part in parents:
                node = node.setdefault(part, {})
            node[leaf] = value
        doc = {"contact_estimator": {"ros__parameters": nested}}
        header = (f"# contact_estimator for {robot}: the residual band fitted by experiments.contact_twin on its\n"
                  "# free-motion calibration run (the twin's sensor noise 0.5 N / 0.05 N·m, the twin's encoders and the\n"
                  f"# parameters identified on the simulator, config/identified/{robot}_contact.yaml: set parameters_file\n"
                  "# to it). Written by `python -m experiments.contact_twin --write-config`;\n"
                  "# on a real arm fit the band again on a free-motion recording with its own identified parameters.\n")
        path = root / "config" / name
        path.write_text(header + yaml.safe_dump(doc, sort_keys=False))
        out.append(path)
    return out


if __name__ == "__main__":
    import sys

    from experiments.paths import config_root

    if sys.argv[1:] != ["--write-config"]:
        sys.exit("usage: python -m experiments.contact_twin --write-config")
    for p in write_config(config_root()):
        print(f"wrote {p}")
