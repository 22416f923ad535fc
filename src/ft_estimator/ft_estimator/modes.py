"""The three estimation modes: joint torques from the base wrench (thesis ch. 2.2.2-2.2.3).

All three estimate the torque each joint *transmits* to its distal link: actuator torque minus joint
friction (minus the rotor's own inertial torque, which stays on the actuator side) -- what an ideal
joint-torque sensor in the joint would read. Friction never reaches the base sensor (ch. 2.2.2), so
it is invisible to every mode. Inputs: W = (F, M) the arm exerts on the sensor, about the sensor
centre, sensor axes (N, N·m); q, v, a in rad, rad/s, rad/s²; output N·m in URDF joint order.

Newton-Euler of the chain (eq 2.7): the wrench joint i passes to its distal link is the wrench the
sensor applies, -W_base, plus the loads of the proximal bodies (pedestal and links 1..i-1; each
body's load is its weight minus its rate of change of momentum, eqs 2.6 and 2.8):

    w_{i-1 -> i} = -(W_base - P_i),   P_i = sum_{j proximal to i} (m_j g - W_dyn_j),

and its component on the joint axis is the joint torque (eqs 2.9-2.10): tau_i = A_i(q) . (W_base - P_i).

- ``static``: P_i = the weights of the proximal bodies (eq 2.6 restricted to the proximal links, eq 2.7
  with W_dyn = 0). Exact for an arm at rest; needs the proximal masses and centres of mass.
- ``dynamic``: the full form of eqs 2.7-2.9, P_i also holds the proximal inertial wrenches W_dyn_j
  from the inertial parameters and the joint velocities/accelerations (estimated by
  :mod:`ft_estimator.differentiation`).
- ``tare``: the fine-motion simplification of ch. 2.2.3: the gravity wrench is taken as the wrench
  measured at rest just before the motion (W_tare) and dynamics are neglected:
  tau = A(q) . (W_base - W_tare) (eqs 2.10-2.11), kinematics only. This is a gravity-free torque
  (the motion part, as eq 2.6's W_d); to report the full transmitted torque like the other modes,
  the static torque at the tare instant, tau_tare (the ``static`` estimate of the tare sample), is
  added back. The kinematic form cancels any constant sensor offset (and an unknown payload's
  weight); the full form carries the offset through tau_tare just as ``static`` does (calibrate it
  with the parameter file's sensor.offset).

Computation. With W_model = sum_j (load of body j) the base wrench the model predicts for (q, v, a)
(``ArmModel.base_wrench``) and tau_model = A_i . (W_model - P_i) the model's own transmitted torque
(RNEA, ``ArmModel.inverse_dynamics``; ``gravity_torque`` at rest), the same estimate reads

    tau_i = A_i . (W_base - P_i) = tau_model_i + A_i . (W_base - W_model),

the model torque corrected by the projected residual of the measured base wrench. The distal bodies'
terms cancel exactly between tau_model and W_model (so distal masses and an unknown payload do not
matter). :func:`proximal_form_torques` evaluates the first form literally (with
``ArmModel.body_loads``); the tests check that both agree.

One implementation per mode, two evaluations of the model. Each mode below is written once against
``terms``, the arm model at the sample(s) being estimated (:class:`Terms`): ``terms.project(X)`` is
A(q) X (eqs 2.10-2.11) and ``terms.transmitted(W, v, a, gravity)`` is tau_model + A (W - W_model)
(eqs 2.7-2.9; v = a = None: at rest). :class:`SampleTerms` evaluates them for one sample with
Pinocchio (two C++ RNEA calls, what the node computes); ``ft_estimator.batch.ChainTerms`` for N
samples at once with the vectorised chain of ``ArmModel.chain`` (sample index last, wrenches (6, N)).

Gravity removal (eq 2.6): ``remove_gravity`` subtracts the model's gravity torque g(q) from the
``static``/``dynamic`` results; in ``tare`` mode it omits tau_tare (the thesis' form, gravity as it
was at the tare).
"""
from __future__ import annotations

from typing import Protocol

import numpy as np

from arm_description.model import ArmModel
from ft_estimator.torque_map import project, torque_map

MODES = ("static", "tare", "dynamic")


class Terms(Protocol):
    """The arm model at the configuration(s) q being estimated: what the modes need from it."""

    def project(self, wrench):
        """A(q) . wrench (eqs 2.10-2.11): the torque of every joint for one wrench about the sensor centre."""

    def transmitted(self, wrench, velocity=None, acceleration=None, gravity: bool = True):
        """tau_model + A(q) (W - W_model) (eqs 2.7-2.9) for the joint velocities and accelerations given
        (None: at rest); without the gravity torque g(q) when not ``gravity`` (eq 2.6)."""


class SampleTerms:
    """:class:`Terms` of one sample, evaluated with Pinocchio through ``model`` (the per-sample path).

    ``A`` (n, 6) is built from the URDF unless given (:func:`ft_estimator.torque_map.torque_map`).
    """

    def __init__(self, model: ArmModel, q, A: np.ndarray | None = None):
        self.model = model
        self.q = q
        self.A = torque_map(model, q) if A is None else A

    def project(self, wrench) -> np.ndarray:
        """A(q) . wrench (n,), eqs 2.10-2.11."""
        return self.A @ wrench

    def transmitted(self, wrench, velocity=None, acceleration=None, gravity: bool = True) -> np.ndarray:
        """tau_model + A (W - W_model) (n,): RNEA's torque and the model's base wrench at (q, v, a)."""
        if velocity is None:
            velocity = acceleration = np.zeros(self.model.nq)
        model_tau = self.model.inverse_dynamics(self.q, velocity, acceleration)
        if not gravity:
            model_tau = model_tau - self.model.gravity_torque(self.q)
        return model_tau + self.A @ (np.asarray(wrench, dtype=float)
                                     - self.model.base_wrench(self.q, velocity, acceleration))


def static_torques(terms: Terms, wrench, remove_gravity: bool = False):
    """``static``: the transmitted joint torques of an arm at rest, eq 2.7 minus the proximal weights
    (eq 2.10); minus g(q) (eq 2.6) with ``remove_gravity``."""
    return terms.transmitted(wrench, gravity=not remove_gravity)


def dynamic_torques(terms: Terms, wrench, velocity, acceleration, remove_gravity: bool = False):
    """``dynamic``: the full Newton-Euler form (eqs 2.7-2.9), proximal weights and inertial wrenches
    subtracted; minus g(q) with ``remove_gravity``. The estimate of joint i uses v, a of the proximal
    joints only."""
    return terms.transmitted(wrench, velocity, acceleration, gravity=not remove_gravity)


def tare_torques(terms: Terms, wrench, tare_wrench, tare_torque=None):
    """``tare``, the fine-motion form (ch. 2.2.3, eqs 2.10-2.11): A(q) . (W - W_tare), plus tau_tare
    (the :func:`static_torques` estimate of the tare sample) if given."""
    tau = terms.project(np.asarray(wrench, dtype=float) - np.asarray(tare_wrench, dtype=float))
    return tau if tare_torque is None else tau + tare_torque


def mode_torques(terms: Terms, mode: str, remove_gravity: bool, wrench, velocity, acceleration,
                 tare_wrench, tare_torque):
    """The estimate of ``mode`` (one of :data:`MODES`): the one dispatch of the per-sample and the
    batch path. ``tare_wrench``/``tare_torque`` are used by ``tare`` only (tau_tare added back unless
    ``remove_gravity``), ``velocity``/``acceleration`` by ``dynamic`` only."""
    if mode == "tare":
        return tare_torques(terms, wrench, tare_wrench, None if remove_gravity else tare_torque)
    if mode == "static":
        return static_torques(terms, wrench, remove_gravity)
    return dynamic_torques(terms, wrench, velocity, acceleration, remove_gravity)


def proximal_loads(loads: np.ndarray) -> np.ndarray:
    """P (n, 6): row i sums the loads of the bodies proximal to joint i.

    ``loads`` (n+1, 6) as :meth:`ArmModel.body_loads`: row 0 the pedestal (proximal to every joint),
    row j the body moved by joint j. Joint i (0-based) has rows 0..i proximal to it.
    """
    return np.cumsum(loads, axis=0)[:-1]


def proximal_form_torques(model: ArmModel, q, wrench, v=None, a=None) -> np.ndarray:
    """tau_i = A_i . (W - P_i) (eq 2.7 literally), P_i summed from ``ArmModel.body_loads`` (v = a =
    None: at rest); the independent form the tests check :class:`SampleTerms` against."""
    return project(torque_map(model, q), wrench, proximal_loads(model.body_loads(q, v, a)))
