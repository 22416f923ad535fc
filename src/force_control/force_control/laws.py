"""Force control laws on the base-sensor torque estimate (thesis ch. 3.4, 5.2), discrete time, no ROS.

A force task is a frictionless point contact at the end-effector frame (``tool0``): the arm pushes
the environment with a scalar force f along the unit direction d (sensor frame; d = minus the
surface normal). ``jacobian`` below is the 3 x n linear Jacobian of the contact point,
``ArmModel.frame_jacobian(q, frame)[:3]``; the laws act on the task joints only (the caller holds the
others, e.g. by PD + gravity feed-forward).

Torque control (:class:`TorqueForceControl`, ch. 3.4): eq 3.6, tau_des = J^T (f_des d), closed on
the base-sensor estimate tau_est by the integral-plus-feed-forward loop (eq 2.13), per task joint

    integral:       u = ff + tau_des + K_int ∫(tau_des − tau_est)                 (eq 2.13)
    damping:        u = ff + tau_des + K_int ∫(tau_des − tau_est) − D·θ̇           (eq 3.7)
    dominant pole:  u = ff + F_a(tau_des) + K_int ∫(F_a(tau_des) − tau_est),
                    F_a = a/(s + a)                                                 (eq 3.8)

Each step calls :class:`joint_controllers.laws.JointController` (law ``torque_tracking``) per joint,
so the discretisation, saturation and anti-windup are those of laws.py: rectangle-rule integral
including the current sample; the pole discretised exactly for a zero-order-held input,
y_k = y_{k−1} + (1 − e^{−aT})(x_k − y_{k−1}); the command clipped at ±effort_limit; ``clamp``
anti-windup (an integration step is cut where it would carry the command past the limit in the
integrand's direction); the integral term bounded by ±integral_limit (default the effort limit).
Eq 3.7's "+K_d θ̇" is a damping term, implemented as −D·θ̇ (D >= 0; θ̇ is the backward difference
of the encoder positions, what a controller has). Where the pole acts (``pole_on``): ``"desired"``
(default) filters tau_des for both the feed-forward and the integrator, i.e. the command signal is
filtered as the thesis describes ("the rise time corresponds to the time constant of the dominant
pole"); ``"feedforward"`` is eq 3.8 read literally (only the feed-forward term filtered, the
integrator sees the raw step), kept for comparison.

Explicit force control (:class:`ExplicitForceControl`, ch. 5.2 further work): the loop is closed on
the contact force measured through the base sensor (:mod:`force_control.contact`), not on the
joint torque. Closing an integral loop on the contact force alone is non-collocated: the link
inertia sits between the actuator and the contact, and with friction removed by the loop the
link-surface mode is nearly undamped (zeta ~ 0.02 from b_env), so such a loop only tolerates a small
gain (a PI on the contact force around the torque loop, tuned by the sweep rule, settles into a
friction-bounded oscillation that saturates within a 20 s run). The law therefore closes
one integral loop on a complementary blend of the two measurements, per task joint,

    tau_c   = [J^T (f_meas d)]_i               the joint torque the measured contact force accounts for
    c_k     = c_{k−1} + β (tau_c − tau_est − c_{k−1}),  β = 1 − e^{−ω_b T}   (low-pass at ω_b)
    tau_fb  = tau_est + c                      = LP(tau_c) + (1 − LP)(tau_est)
    u       = ff + F_a(tau_des) + K_int ∫(F_a(tau_des) − tau_fb) − D·θ̇,   tau_des = J^T (f_des d)

Below the blend frequency ω_b the loop regulates the measured contact force (zero steady-state
error on it, whatever the error of the torque estimate or of J); above it the loop is the collocated
torque loop of eq 3.8 and keeps its stability. The low-pass also removes the arm's own inertial
wrench from the contact estimate (which it attributes to contact during motion). At rest the
integrator converges to tau_fb = F_a(tau_des), i.e. J^T (f_meas d) = J^T (f_des d).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from joint_controllers.laws import Gains, JointConfig, JointController

POLE_ON = ("desired", "feedforward")


def unit(vector) -> np.ndarray:
    """``vector`` (3,) scaled to unit length; ValueError unless it is a finite nonzero 3-vector."""
    v = np.asarray(vector, dtype=float)
    norm = float(np.linalg.norm(v))
    if v.shape != (3,) or not math.isfinite(norm) or norm == 0.0:
        raise ValueError(f"a direction must be a finite nonzero 3-vector, got {vector}")
    return v / norm


def desired_torque(jacobian, direction, f_des: float) -> np.ndarray:
    """Eq 3.6: tau_des = J^T F_des with F_des = f_des·d (n,), N·m."""
    J = np.asarray(jacobian, dtype=float)
    return J.T @ (float(f_des) * unit(direction))


def pole_alpha(pole: float, period: float) -> float:
    """1 − e^{−aT}: the exact ZOH discretisation of a/(s + a) (0 when a = 0: no filter)."""
    return 0.0 if pole <= 0.0 else 1.0 - math.exp(-pole * period)


@dataclass(frozen=True)
class ForceTask:
    """The force task: the push direction d (unit 3-vector, sensor frame, = minus the surface normal), the
    force-controlled joints (indices in the arm's joint order) and the contact frame."""

    direction: tuple[float, float, float]  # unit vector the arm pushes along (= -surface normal), sensor frame
    joints: tuple[int, ...] = (0,)  # force-controlled joints (indices in the arm's joint order)
    frame: str = "tool0"  # the contact point

    def __post_init__(self):
        unit(self.direction)
        if not self.joints:
            raise ValueError("a force task needs at least one joint")

    @property
    def d(self) -> np.ndarray:
        """The unit push direction d (3,), sensor frame."""
        return unit(self.direction)


@dataclass(frozen=True)
class TorqueForceGains:
    """Gains of the torque control of a force: K_int (1/s, eq 2.13), damping D (N·m·s/rad, eq 3.7) and the dominant
    pole a (rad/s, eq 3.8; 0 = none)."""

    k_int: float  # 1/s, integral gain of the torque loop (eq 2.13)
    damping: float = 0.0  # N·m·s/rad, D of eq 3.7
    pole: float = 0.0  # rad/s, a of eq 3.8 (0 = none)


@dataclass(frozen=True)
class TorqueForceConfig:
    """Settings of :class:`TorqueForceControl`: gains, effort limit per task joint (N·m), control period T (s), where
    the eq 3.8 pole acts (``pole_on``, POLE_ON), the anti-windup and the integral bound (N·m; None = the effort
    limit), joint names for messages."""

    gains: TorqueForceGains
    effort_limits: tuple[float, ...]  # N·m, one per task joint
    period: float = 0.008  # s
    pole_on: str = "desired"
    anti_windup: str = "clamp"
    integral_limit: float | None = None  # N·m, None = the effort limit
    names: tuple[str, ...] = ()

    def __post_init__(self):
        if self.pole_on not in POLE_ON:
            raise ValueError(f"pole_on = '{self.pole_on}' is not one of {list(POLE_ON)}")

    def joint_configs(self) -> list[JointConfig]:
        """One ``torque_tracking`` JointConfig of joint_controllers.laws per task joint, carrying these gains and
        limits."""
        g = self.gains
        names = self.names or tuple(f"force joint {i}" for i in range(len(self.effort_limits)))
        return [JointConfig("torque_tracking", Gains(k_int=g.k_int, damping=g.damping, pole=g.pole),
                            self.period, float(lim), anti_windup=self.anti_windup,
                            integral_limit=self.integral_limit, pole_on=self.pole_on, name=name)
                for lim, name in zip(self.effort_limits, names)]


@dataclass(frozen=True)
class ForceOutput:
    """One step of a force law, arrays over the task joints."""

    command: np.ndarray  # N·m, saturated
    tau_des: np.ndarray  # N·m, eq 3.6 of the force command
    integral: np.ndarray  # N·m, torque-loop integral terms
    saturated: np.ndarray  # bool, the command is at the effort limit (clipped, or held there by the clamp)
    f_cmd: float  # N, the force fed to eq 3.6 (f_des)
    f_meas: float = math.nan  # N, the contact force the law closed on (explicit control)


class TorqueForceControl:
    """Torque control of a force (eqs 3.6, 2.13, 3.7, 3.8) on the task joints."""

    def __init__(self, task: ForceTask, config: TorqueForceConfig):
        if len(config.effort_limits) != len(task.joints):
            raise ValueError(f"{len(task.joints)} task joints need as many effort limits, "
                             f"got {list(config.effort_limits)}")
        self.task = task
        self.config = config
        self.joints = [JointController(c) for c in config.joint_configs()]
        self._limits = np.asarray(config.effort_limits, dtype=float)

    def reset(self) -> None:
        """Forget every task joint's integral and filter state."""
        for j in self.joints:
            j.reset()

    def update(self, qdot, jacobian, f_des: float, tau_est, tau_ff=None) -> ForceOutput:
        """qdot, tau_est, tau_ff: arrays over all n joints (arm order); returns task-joint commands."""
        tau = desired_torque(jacobian, self.task.d, f_des)
        return self._torque_step(qdot, tau, tau_est, tau_ff, f_des)

    def _torque_step(self, qdot, tau, tau_est, tau_ff, f_cmd, f_meas=math.nan) -> ForceOutput:
        idx = self.task.joints
        ff = np.zeros(len(tau)) if tau_ff is None else np.asarray(tau_ff, dtype=float)
        outs = [jc.update(0.0, float(qdot[i]), tau_est=float(tau_est[i]), tau_ff=float(ff[i]),
                          tau_ref=float(tau[i])) for jc, i in zip(self.joints, idx)]
        command = np.array([o.command for o in outs])
        at_limit = np.abs(command) >= self._limits * (1.0 - 1e-12)
        return ForceOutput(command, tau[list(idx)], np.array([o.integral for o in outs]), at_limit,
                           float(f_cmd), float(f_meas))


@dataclass(frozen=True)
class ExplicitForceGains:
    """Gains of the explicit law: K_int (1/s) of the blended loop, the blend frequency ω_b (rad/s), the dominant pole
    a on tau_des (rad/s, 0 = none) and the damping D (N·m·s/rad, eq 3.7)."""

    k_int: float  # 1/s, integral gain of the blended loop
    blend: float  # rad/s, ω_b: below it the loop is closed on the contact force, above on tau_est
    pole: float = 0.0  # rad/s, dominant pole a/(s+a) on tau_des (0 = none)
    damping: float = 0.0  # N·m·s/rad, D of eq 3.7


@dataclass(frozen=True)
class ExplicitForceConfig:
    """Settings of :class:`ExplicitForceControl`: gains, effort limit per task joint (N·m), control period T (s), the
    anti-windup and joint names for messages."""

    gains: ExplicitForceGains
    effort_limits: tuple[float, ...]  # N·m, one per task joint
    period: float = 0.008
    anti_windup: str = "clamp"
    names: tuple[str, ...] = ()

    def __post_init__(self):
        if not self.gains.blend > 0:
            raise ValueError(f"the blend frequency must be > 0 rad/s, got {self.gains.blend}")

    def inner(self) -> TorqueForceConfig:
        """The TorqueForceConfig of the inner torque loop (pole on tau_des, ``pole_on = "desired"``)."""
        g = self.gains
        return TorqueForceConfig(TorqueForceGains(g.k_int, g.damping, g.pole), self.effort_limits, self.period,
                                 pole_on="desired", anti_windup=self.anti_windup, names=self.names)


class ExplicitForceControl:
    """The torque loop closed on LP(contact torque) + HP(tau_est) (see the module docstring)."""

    def __init__(self, task: ForceTask, config: ExplicitForceConfig):
        self.task = task
        self.config = config
        self.inner = TorqueForceControl(task, config.inner())
        self.correction = np.zeros(len(task.joints))  # c, N·m

    def reset(self) -> None:
        """Forget the inner loop's state and the blend correction c."""
        self.inner.reset()
        self.correction = np.zeros(len(self.task.joints))

    def update(self, qdot, jacobian, f_des: float, f_meas: float, tau_est, tau_ff=None) -> ForceOutput:
        """f_meas: N, the base-sensor contact force along the normal (the arm's push); tau_est, qdot,
        tau_ff over all n joints."""
        idx = list(self.task.joints)
        est = np.asarray(tau_est, dtype=float)
        tau_c = desired_torque(jacobian, self.task.d, f_meas)[idx]
        beta = pole_alpha(self.config.gains.blend, self.config.period)
        self.correction = self.correction + beta * (tau_c - est[idx] - self.correction)
        fb = est.copy()
        fb[idx] = est[idx] + self.correction
        tau = desired_torque(jacobian, self.task.d, f_des)
        return self.inner._torque_step(qdot, tau, fb, tau_ff, f_des, float(f_meas))
