"""Identification time against the number of samples (goal: <= 2 s for 1e5 samples, near-linear), and
the physically consistent fit (the semidefinite program on every link's pseudo-inertia) beside the
unconstrained one (goal: at most 5x its time).

Synthetic PUMA 550 data (joints 1-2 moving on a Fourier trajectory, joint 3 at -142.1 deg, 8 ms
samples, wrench from the model plus 0.5 N / N·m noise), so that data generation is not timed:

- inertial: ``identify_inertial`` with a static pass (thesis 4.3), full pipeline (base parameters,
  filtering, streaming least squares, residual autocorrelation pass, realisation);
- mass: ``find_stops`` + ``identify_mass`` on static stops of 100 samples each (thesis 4.2);
- constrained: ``identify_inertial`` without a static pass (gravity, offsets and all 18 base
  parameters in the regression): ``fit='lsq'``, the default ``fit='consistent'`` (here the least
  squares admit physical links, so only the links program runs) and the consistent fit with a
  vanishing URDF prior (``prior_weight=1e-9``), which always solves the constrained fit program
  too: the cost when the constraints are active. Each times the whole identification.

Run: ``python bench/identification_time.py [--max 1e6]``; prints a table.
"""
from __future__ import annotations

import argparse
import time

import numpy as np


def synthetic(model, n, T=0.008, noise=0.5, seed=0):
    from identification.data import Dataset
    from identification.excitation import FourierTrajectory
    from identification.parameters import ParameterSpace
    from identification.regressor import WrenchRegressor

    rng = np.random.default_rng(seed)
    q0 = np.array([-np.pi, 0.4, np.radians(-142.1), 0.0, 0.0])
    a = np.zeros((5, 4))
    b = np.zeros((5, 4))
    a[:2, :3] = rng.normal(0, 0.3, (2, 3))
    b[:2, :3] = rng.normal(0, 0.3, (2, 3))
    a[:2, 3] = -a[:2, :3].sum(axis=1)
    b[:2, 3] = -(np.arange(1, 4) * b[:2, :3]).sum(axis=1) / 4
    traj = FourierTrajectory(q0, a, b, 2 * np.pi / 5.0)
    t = np.arange(n) * T
    space = ParameterSpace.from_model(model, "inertial")
    reg = WrenchRegressor(model, space)
    phi = space.true_vector(model)
    W = np.empty((n, 6))
    S = np.empty((n, 6))
    Q = np.empty((n, 5))
    chunk = 50000
    for s in range(0, n, chunk):
        e = min(s + chunk, n)
        tt = np.arange(s - 1, e + 1) * T
        q, qd, _ = traj(tt)
        h = reg.momentum_regressor(q, qd) @ phi
        G = reg.gravity_regressor(q[1:-1]) @ phi
        W[s:e] = G - (h[2:] - h[:-2]) / (2 * T)
        S[s:e] = G
        Q[s:e] = q[1:-1]
    W += rng.normal(0, noise, W.shape)
    S += rng.normal(0, noise, S.shape)
    return Dataset(t, model.joint_names, Q, W, source="synthetic"), S


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--max", type=float, default=1e6, help="largest sample count")
    args = parser.parse_args()
    from arm_description import urdf_path
    from arm_description.model import ArmModel
    from identification.data import Dataset
    from identification.inertial import identify_inertial
    from identification.mass import find_stops, identify_mass

    model = ArmModel.from_urdf(urdf_path("puma550"))
    sizes = [int(n) for n in (1e4, 1e5, 1e6) if n <= args.max]
    rows = []
    for n in sizes:
        ds, static = synthetic(model, n)
        t0 = time.perf_counter()
        r = identify_inertial(model, ds, static, sampling="point", fit="lsq")
        t_in = time.perf_counter() - t0
        truth = r.truth()
        err = np.abs(r.values - truth).max() / np.abs(truth).max()
        # mass: stops of 100 samples at random poses of joints 1-3
        rng = np.random.default_rng(1)
        poses = np.column_stack([rng.uniform(-4, -1.5, n // 100), rng.uniform(-0.6, 1.4, n // 100),
                                 rng.uniform(-1.5, 0, n // 100), np.zeros(n // 100), np.zeros(n // 100)])
        Q = np.repeat(poses, 100, axis=0)
        from identification.parameters import ParameterSpace
        from identification.regressor import WrenchRegressor

        sp = ParameterSpace.from_model(model, "mass")
        W = WrenchRegressor(model, sp).gravity_regressor(Q) @ sp.true_vector(model)
        W += np.random.default_rng(2).normal(0, 0.5, W.shape)
        mds = Dataset(np.arange(len(Q)) * 0.008, model.joint_names, Q, W, source="synthetic")
        t0 = time.perf_counter()
        stops = find_stops(mds)
        identify_mass(model, stops)
        t_m = time.perf_counter() - t0
        # constrained against unconstrained, the full structure (no static pass), the same data
        times = {}
        for key, fit, prior in (("lsq", "lsq", 0.0), ("consistent", "consistent", 0.0), ("sdp", "consistent", 1e-9)):
            t0 = time.perf_counter()
            rf = identify_inertial(model, ds, None, sampling="point", fit=fit, prior_weight=prior, noise=[0.5] * 6)
            times[key] = time.perf_counter() - t0
        assert rf.fit["constraints_active"], "the constrained fit program did not run"
        rows.append((n, t_in, t_in / n * 1e6, err, t_m, len(stops), times["lsq"], times["consistent"], times["sdp"]))
    print(f"{'samples':>9} {'inertial [s]':>13} {'us/sample':>10} {'max rel err':>12} {'mass [s]':>9} {'stops':>6} "
          f"{'lsq [s]':>8} {'consistent [s]':>15} {'+fit SDP [s]':>13} {'ratio':>6}")
    for n, t_in, per, err, t_m, ns, t_l, t_c, t_s in rows:
        print(f"{n:>9d} {t_in:>13.3f} {per:>10.2f} {err:>12.2e} {t_m:>9.3f} {ns:>6d} {t_l:>8.3f} {t_c:>15.3f} "
              f"{t_s:>13.3f} {max(t_c, t_s) / t_l:>6.2f}")
    if len(rows) > 1:
        growth = np.polyfit(np.log([r[0] for r in rows]), np.log([r[1] for r in rows]), 1)[0]
        print(f"inertial time ~ samples^{growth:.2f} (1 = linear)")
    ok = all(r[1] <= 2.0 for r in rows if r[0] == 100000)
    print("goal (<= 2 s for 1e5 samples):", "met" if ok else "NOT met")
    ratio = [max(r[7], r[8]) / r[6] for r in rows if r[0] == 100000]
    if ratio:
        print(f"constrained fit at 1e5 samples: {ratio[0]:.2f} x the unconstrained time (goal <= 5x):",
              "met" if ratio[0] <= 5.0 else "NOT met")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
