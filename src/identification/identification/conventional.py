"""The conventional identification, from actuator torques, for comparison (thesis 4.4: "unmodeled
joint friction does not degrade the accuracy of the results, since the method does not use motor
current").

tau = Y_tau(q, qd, qdd) phi + J qdd  (+ optionally Coulomb and viscous friction columns), with the
accelerations from second differences of the positions and both sides passed through the same
double low-pass filter as the base-sensor method. The torque sample ending period k is the
actuator torque held over that period, so the regressor is evaluated at the period's midpoint.
Only the moving joints' equations are used (held joints are stuck in stiction).
"""
from __future__ import annotations

import numpy as np
import pinocchio as pin

from identification.base_params import fold_columns, random_motion
from identification.data import DataError, Dataset
from identification.filters import LowPass
from identification.inertial import sample_period
from identification.lsq import AxisLeastSquares
from identification.parameters import body_links


def standard_names(model, friction: bool) -> list[str]:
    """Names of the conventional (joint-torque) identification's parameters: ten per link, rotor inertias, and with ``friction`` a Coulomb and a viscous coefficient per joint."""
    names = []
    for link in body_links(model)[1:]:
        names += [f"m_{link}", f"m_{link}*cx_{link}", f"m_{link}*cy_{link}", f"m_{link}*cz_{link}",
                  f"Ixx_{link}", f"Ixy_{link}", f"Iyy_{link}", f"Ixz_{link}", f"Iyz_{link}", f"Izz_{link}"]
    names += [f"Ia_{j}" for j in model.joint_names]
    if friction:
        names += [f"Fc_{j}" for j in model.joint_names] + [f"Fv_{j}" for j in model.joint_names]
    return names


def true_vector(model, friction: bool) -> np.ndarray:
    """The model's own values of :func:`standard_names` (friction coefficients NaN: the simulator's friction is not of that form)."""
    phi = [model.model.inertias[k].toDynamicParameters() for k in range(1, model.model.njoints)]
    phi = np.concatenate(phi + [np.array([j.rotor_inertia for j in model.joints])])
    if friction:
        phi = np.concatenate([phi, np.full(2 * model.nq, np.nan)])  # no "true" friction of this form
    return phi


def torque_regressor(model, q, v, a, friction: bool) -> np.ndarray:
    """Joint-torque regressor Y(q, q̇, q̈) [n x parameters] with rotor inertias (and friction) appended: tau = Y phi."""
    data = model.model.createData()
    n = model.nq
    Y = np.asarray(pin.computeJointTorqueRegressor(model.model, data, q, v, a))
    extra = [np.diag(a)]
    if friction:
        extra += [np.diag(np.sign(v)), np.diag(v)]
    return np.hstack([Y] + extra).reshape(n, -1)


def identify_from_torque(model, ds: Dataset, l: float = 1.0, d: float = 50.0, friction: bool = False,
                         fixed_tolerance: float = 1e-2, seed: int = 0) -> dict:
    """Base parameters from ``ds.effort``: dict(names, expressions, values, std, K, independent, truth)."""
    if ds.effort is None:
        raise DataError(f"{ds.source} has no effort columns")
    T = sample_period(ds.time, ds.source)
    Q = ds.position
    moving = np.ptp(Q, axis=0) > fixed_tolerance
    fixed = np.median(Q, axis=0)
    rows = np.flatnonzero(moving)
    # base parameters of the moving joints' torque equations
    rng = np.random.default_rng(seed)
    Qr, Vr = random_motion(model, moving, fixed, 150, rng)
    Ar = np.where(moving, rng.uniform(-1, 1, Vr.shape), 0.0)
    stack = np.vstack([torque_regressor(model, q, v, a, friction)[rows] for q, v, a in zip(Qr, Vr, Ar)])
    indep, K, _ = fold_columns(stack)
    names = standard_names(model, friction)
    # period-midpoint kinematics from positions: q, qd over (t_{k-1}, t_k], qdd centred there
    qm = 0.5 * (Q[1:] + Q[:-1])
    vm = np.diff(Q, axis=0) / T
    am = np.zeros_like(vm)
    am[1:-1] = (vm[2:] - vm[:-2]) / (2 * T)
    am[0], am[-1] = am[1], am[-2]
    Y = np.array([torque_regressor(model, q, v, a, friction)[rows][:, indep] for q, v, a in zip(qm, vm, am)])
    tau = ds.effort[1:, rows]
    Yf = LowPass(d, T)(LowPass(l, T)(Y))
    tf = LowPass(d, T)(LowPass(l, T)(tau))
    acc = AxisLeastSquares(len(indep), axes=len(rows))
    acc.add(Yf, tf)
    fit = acc.solve()
    from identification.base_params import format_expression

    phi = true_vector(model, False)
    truth = K[:, : len(phi)] @ phi
    if friction:  # eq 2.12 friction has no Coulomb + viscous "truth"
        truth[np.asarray(indep) >= len(phi)] = np.nan
    return {"names": [names[i] for i in indep],
            "expressions": [format_expression(K[i], names, indep[i]) for i in range(len(indep))],
            "values": fit.x, "std": fit.std, "K": K, "independent": indep, "truth": truth,
            "moving_joints": [j for j, m in zip(model.joint_names, moving) if m], "friction_columns": friction}
