"""A simulated calibration rig for Appendix B: known loads by weights, cables and bars on the
sensor's mounting plate, with misalignment and attachment errors, read through arm_sim's sensor
model. Data for the tests and demos of :mod:`identification.calibration` (which never needs it)."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from arm_sim.sensor_model import SensorModel
from identification.calibration import LoadRecord


def random_coupling(rng, gain: float = 0.05, cross: float = 0.02) -> np.ndarray:
    """A plausible sensor coupling S (reading = S w): gains 1 +- gain, cross-talk ~ cross."""
    S = np.diag(1.0 + rng.uniform(-gain, gain, 6)) + rng.normal(0.0, cross, (6, 6)) * (1 - np.eye(6))
    return S


@dataclass
class CalibrationRig:
    """A calibration rig with weights and pulleys on the sensor's mounting plate.

    plate_height: the plate (where cables and bars attach) above the sensor centre, m;
    lever: bar length for moments, m; misalignment: rms angle of a cable's direction, rad
    (weights hang along gravity: only the sensor's fixed ``tilt``);
    point_error: rms error of an attachment point, m; lever_error: rms error of the lever, m.
    """

    plate_height: float = 0.05
    lever: float = 0.5
    misalignment: float = np.radians(0.3)
    point_error: float = 0.0005
    lever_error: float = 0.0005
    tilt: tuple = (np.radians(0.05), np.radians(-0.03))  # sensor z against gravity (about x, y)
    g: float = 9.81

    def _direction(self, axis: np.ndarray, rng) -> np.ndarray:
        if abs(axis[2]) == 1.0:  # a hanging weight: along gravity, i.e. -z tilted by the sensor's tilt
            tx, ty = self.tilt
            d = np.array([np.sin(ty), -np.sin(tx), 1.0]) * axis[2]
        else:  # a cable over a pulley: misaligned
            d = axis + rng.normal(0.0, self.misalignment, 3) * (1 - np.abs(axis))
        return d / np.linalg.norm(d)

    def load(self, axis: int, magnitude: float, rng, pure: bool = False) -> tuple[np.ndarray, np.ndarray, float]:
        """(true wrench, nominal wrench, known load along ``axis``) for one applied load.

        Known loads: Fx, Fy by a horizontal cable over a pulley attached at the plate (a moment
        h F comes with it); Fz by a weight hung at the centre; Mx, My by a weight at the end of a bar
        (its weight comes with it); Mz by a couple of two cables. ``pure`` loads (the unknown loads
        on the non-control axes, Appendix B.3 step 3): forces on a bracket at the centre's height,
        moments as couples, so that nominally they load no other axis. Every load has the rig's
        direction misalignment and attachment-point errors (unknown parasitic components)."""
        h, L = self.plate_height, self.lever
        e = np.eye(3)
        true, nominal = np.zeros(6), np.zeros(6)

        def add(force_dir_nom, F, p_nom, p_err):
            d = self._direction(force_dir_nom, rng)
            p = p_nom + p_err
            true[:3] += F * d
            true[3:] += np.cross(p, F * d)
            nominal[:3] += F * force_dir_nom
            nominal[3:] += np.cross(p_nom, F * force_dir_nom)

        sgn = 1.0 if magnitude >= 0 else -1.0
        mag = abs(magnitude)
        perr = lambda: rng.normal(0.0, self.point_error, 3)
        if axis in (0, 1):
            add(e[axis] * sgn, mag, np.array([0.0, 0.0, 0.0 if pure else h]), perr())
        elif axis == 2:
            add(e[2] * sgn, mag, np.zeros(3), perr() * np.array([1, 1, 0]))
        elif pure or axis == 5:
            # couple about `axis`: forces +-F along a perpendicular direction, L apart
            k = axis - 3
            u = e[(k + 1) % 3]  # force direction
            r = e[(k + 2) % 3]  # separation direction; (r x u) = -e_k
            F = mag / L
            for side in (-1.0, 1.0):
                add(-side * sgn * u, F, side * r * L / 2 + (np.array([0.0, 0.0, h]) if axis == 5 else 0.0), perr())
        else:
            # weight W at the end of a bar: along -y for +Mx (Mx = -y W... sign via the arm), +x for +My
            W = mag / L
            arm = (-e[1] if axis == 3 else e[0]) * sgn
            lever = L + rng.normal(0.0, self.lever_error)
            add(-e[2], W, arm * L + np.array([0.0, 0.0, h]),
                arm * (lever - L) + perr() * np.array([1, 1, 0]))
        known = float(nominal[axis])
        return true, nominal, known


def simulate_calibration(S: np.ndarray, offset, noise_sigma, seed: int = 0, rig: CalibrationRig | None = None,
                         force_levels=(20.0, 50.0, 100.0, 150.0, 200.0),
                         moment_levels=(5.0, 10.0, 20.0, 35.0, 50.0),
                         samples_per_record: int = 100, zero_records: int = 3) -> list[LoadRecord]:
    """The procedure of Appendix B.3 on a simulated sensor (reading = S w + offset + noise, the
    arm_sim sensor model): for each axis, known loads of increasing magnitude (both signs), each
    alone and then with an unknown load on each other axis in turn; plus zero-load records."""
    rig = CalibrationRig() if rig is None else rig
    rng = np.random.default_rng(seed)
    sensor = SensorModel(noise_sigma=np.asarray(noise_sigma, float), offset=np.asarray(offset, float),
                         coupling=np.asarray(S, float), seed=seed + 1)

    def read(w):
        sensor.filter(w, 0.0)
        return np.mean([sensor.read() for _ in range(samples_per_record)], axis=0)

    records = []
    for _ in range(zero_records):
        records.append(LoadRecord(-1, 0.0, read(np.zeros(6)), np.zeros(6), "zero", np.zeros(6)))
    for i in range(6):
        levels = force_levels if i < 3 else moment_levels
        for k, mag in enumerate(levels):
            mag = mag * (1 if k % 2 == 0 or i == 2 else -1)  # alternate signs (Fz: weights pull down)
            true, nominal, known = rig.load(i, mag, rng)
            records.append(LoadRecord(i, known, read(true), nominal, "primary", true))
            for j in range(6):
                if j == i:
                    continue
                jl = force_levels if j < 3 else moment_levels
                unknown = rng.uniform(0.2, 0.6) * max(jl) * rng.choice([-1, 1])
                t2, n2, _ = rig.load(j, unknown, rng, pure=True)
                records.append(LoadRecord(i, known, read(true + t2), nominal + n2, "cross", true + t2))
    return records
