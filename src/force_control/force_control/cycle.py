"""One force-control cycle: what the force_controller node calls every control period (through
:class:`~force_control.session.ForceSession`, as the offline bench :mod:`experiments.force_bench` does), no ROS.

    cycle = ForceCycle(model, "pole", gains, task, effort_limits, period,
                       contact=ContactEstimatorConfig(normal=...), limits=SafetyLimits(...))
    cycle.start(q, wrench)                       # at rest before the force task (tare)
    every period:
        out = cycle.step(t, q, qdot, wrench, tau_est, f_des, tau_ff=gravity)
        command[task.joints] = out.command       # the other joints: their own (position) controllers

``tau_est`` is the base-sensor joint-torque estimate in tare mode (eqs 2.10-2.11, the
``estimated_joint_torque`` topic of ft_estimator), over all n joints; ``wrench`` the raw base wrench
(the ``base_wrench`` topic) for the contact-force estimate; ``tau_ff`` the feed-forward (gravity)
torque, n joints. The laws (names as in the gains file, :mod:`experiments.force_tuning`):

- ``integral``, ``damping``, ``pole``: torque control, eq 3.6 + eqs 2.13 / 3.7 / 3.8
  (:class:`~force_control.laws.TorqueForceControl`);
- ``explicit``: the torque loop closed on the base-sensor contact force below a blend frequency
  (:class:`~force_control.laws.ExplicitForceControl`);
- ``implicit_pd``, ``implicit_torque``: the eqs 3.9-3.12 setpoint tracked by
  :mod:`joint_controllers.laws`' ``pd`` or ``torque`` (PD + base-sensor torque loop); joint stiffness = Kp.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from force_control.contact import ContactEstimator, ContactEstimatorConfig
from force_control.laws import (ExplicitForceConfig, ExplicitForceControl, ExplicitForceGains,
                                          ForceTask, TorqueForceConfig, TorqueForceControl, TorqueForceGains)
from force_control.safety import ContactSupervisor, SafetyLimits
from force_control.implicit import ImplicitForceConfig, ImplicitForceSetpoint
from joint_controllers.laws import Gains, JointConfig, JointController

FORCE_LAWS = ("integral", "damping", "pole", "explicit", "implicit_pd", "implicit_torque")
THESIS_POLE = 1.43  # rad/s, ch. 3.4.3


@dataclass
class Context:
    """What a force law sees at one sample (arrays over all n joints)."""

    t: float
    q: np.ndarray
    qdot: np.ndarray
    tau_est: np.ndarray
    f_meas: float  # N, base-sensor contact force along the normal
    jacobian: np.ndarray  # 3 x n, contact point
    gravity: np.ndarray  # feed-forward torque
    f_des: float
    f_rate: float = 0.0


class TorqueLaw:
    """Adapter of :class:`~force_control.laws.TorqueForceControl` (laws ``integral``, ``damping``, ``pole``) to the
    ForceCycle law interface: ``reset(model, q0)`` and ``__call__(Context) -> (command, tau_des)`` over the task
    joints."""

    def __init__(self, task: ForceTask, gains: TorqueForceGains, limits, period: float, pole_on: str = "desired"):
        self.law = TorqueForceControl(task, TorqueForceConfig(gains, tuple(float(x) for x in limits), period,
                                                              pole_on=pole_on))

    def reset(self, model, q0) -> None:
        """Reset the torque loop (``model`` and ``q0`` are not needed by this law)."""
        self.law.reset()

    def __call__(self, c: Context):
        out = self.law.update(c.qdot, c.jacobian, c.f_des, c.tau_est, c.gravity)
        return out.command, out.tau_des


class ExplicitLaw:
    """Adapter of :class:`~force_control.laws.ExplicitForceControl` (law ``explicit``) to the ForceCycle law
    interface."""

    def __init__(self, task: ForceTask, gains: ExplicitForceGains, limits, period: float):
        self.law = ExplicitForceControl(task, ExplicitForceConfig(gains, tuple(float(x) for x in limits), period))

    def reset(self, model, q0) -> None:
        """Reset the blended loop (``model`` and ``q0`` are not needed by this law)."""
        self.law.reset()

    def __call__(self, c: Context):
        out = self.law.update(c.qdot, c.jacobian, c.f_des, c.f_meas, c.tau_est, c.gravity)
        return out.command, out.tau_des


class ImplicitLaw:
    """Eqs 3.9-3.12 setpoint (linearised at the start configuration, touching the surface) tracked
    by :mod:`joint_controllers.laws` ``pd`` (k_int = 0) or ``torque`` (PD + torque loop, eqs 2.13-2.15)
    on each task joint."""

    def __init__(self, task: ForceTask, kp: float, kd: float, k_int: float, k_env: float, limits, period: float,
                 n: int, names=()):
        law = "torque" if k_int > 0 else "pd"
        names = tuple(names) or tuple(f"joint {j}" for j in task.joints)
        self.joints = list(task.joints)
        self.controllers = [JointController(JointConfig(law, Gains(kp=kp, kd=kd, k_int=k_int), period, float(lim),
                                                        name=name))
                            for lim, name in zip(limits, names)]
        stiff = np.full(n, np.inf)
        stiff[self.joints] = kp
        self.config = ImplicitForceConfig(k_env, tuple(stiff), tuple(task.d), tuple(task.joints), task.frame)
        self.setpoint: ImplicitForceSetpoint | None = None

    def reset(self, model, q0, depth0: float = 0.0) -> None:
        """Reset the position controllers and linearise the eqs 3.9-3.12 setpoint at ``q0`` (rad), the surface
        penetration there being ``depth0`` (m)."""
        for c in self.controllers:
            c.reset()
        self.setpoint = ImplicitForceSetpoint(model, self.config, q0, depth0)

    def __call__(self, c: Context):
        qd = self.setpoint.target(c.f_des)
        qd_dot = self.setpoint.target_rate(c.f_rate)
        outs = [jc.update(c.q[j], c.qdot[j], qd[j], qd_dot[j], tau_est=float(c.tau_est[j]), tau_ff=float(c.gravity[j]))
                for jc, j in zip(self.controllers, self.joints)]
        return np.array([o.command for o in outs]), np.array([o.tau_des for o in outs])


def make_law(name: str, gains: dict, task: ForceTask, limits, period: float, n: int, k_env: float | None = None,
             outer=None, names=()):
    """A force law by name with its gains dict (SI; keys as in the gains file):
    integral {k_int}; damping {k_int, damping}; pole {k_int, pole[, pole_on]};
    explicit {k_int, blend, pole[, damping]}; implicit_pd {kp, kd}; implicit_torque {kp, kd, k_int}.
    ``k_env`` (N/m) is the implicit laws' environment-stiffness estimate; ``outer`` (kp, kd) fills
    missing implicit Kp, Kd (the shared outer loop)."""
    g = dict(gains)
    if name == "integral":
        return TorqueLaw(task, TorqueForceGains(g["k_int"]), limits, period)
    if name == "damping":
        return TorqueLaw(task, TorqueForceGains(g["k_int"], g["damping"]), limits, period)
    if name == "pole":
        return TorqueLaw(task, TorqueForceGains(g["k_int"], 0.0, g.get("pole", THESIS_POLE)), limits, period,
                         pole_on=g.get("pole_on", "desired"))
    if name == "explicit":
        return ExplicitLaw(task, ExplicitForceGains(g["k_int"], g.get("blend", g.get("pole", THESIS_POLE)),
                                                    g.get("pole", 0.0), g.get("damping", 0.0)), limits, period)
    if name in ("implicit_pd", "implicit_torque"):
        if k_env is None:
            raise ValueError(f"{name} needs the environment stiffness estimate k_env")
        kp = g.get("kp", None if outer is None else outer[0])
        kd = g.get("kd", None if outer is None else outer[1])
        if kp is None or kd is None:
            raise ValueError(f"{name} needs kp and kd")
        k_int = g["k_int"] if name == "implicit_torque" else 0.0
        return ImplicitLaw(task, kp, kd, k_int, k_env, limits, period, n, names)
    raise ValueError(f"unknown force law '{name}', expected one of {list(FORCE_LAWS)}")


@dataclass(frozen=True)
class CycleOutput:
    """One cycle: the command (N·m, task joints, after the supervisor), tau_des (N·m, task joints), the base-sensor
    contact force along the normal (N), the stop state and reason, and which task joints the supervisor clipped at
    the torque limit."""

    command: np.ndarray  # N·m, task joints, after the safety supervisor
    tau_des: np.ndarray  # N·m, task joints
    f_meas: float  # N, base-sensor contact force along the normal
    stopped: bool
    reason: str
    limited: np.ndarray  # bool, task joints clipped at the torque limit


class ForceCycle:
    """Contact estimate -> force law -> safety supervisor, once per control period."""

    def __init__(self, model, law, gains: dict, task: ForceTask, effort_limits, period: float,
                 contact: ContactEstimatorConfig | None = None, limits: SafetyLimits | None = None,
                 k_env: float | None = None, outer=None):
        """``law``: a name of FORCE_LAWS (with ``gains``), or any object with ``reset(model, q0)``
        and ``__call__(Context) -> (command, tau_des)`` over the task joints."""
        self.model = model
        self.task = task
        n = model.nq
        names = [model.joint_names[j] for j in task.joints]
        lim = np.asarray(effort_limits, dtype=float)
        lim = lim[list(task.joints)] if lim.size == n else lim
        if isinstance(law, str):
            self.name = law
            self.law = make_law(law, gains, task, lim, period, n, k_env, outer, names)
        else:
            self.name, self.law = type(law).__name__, law
        if contact is None:
            contact = ContactEstimatorConfig(frame=task.frame, normal=tuple(-task.d))
        self.contact = ContactEstimator(model, contact)
        self.supervisor = None if limits is None else ContactSupervisor(limits)

    def start(self, q, wrench, depth0: float = 0.0) -> None:
        """At rest before the force task: tare the contact estimate, reset the law (the implicit
        setpoint is linearised here, ``depth0`` = the surface penetration at q, m)."""
        q = np.asarray(q, dtype=float)
        self.contact.tare(q, wrench)
        if isinstance(self.law, ImplicitLaw):
            self.law.reset(self.model, q, depth0)
        else:
            self.law.reset(self.model, q)
        if self.supervisor is not None:
            self.supervisor.reset()

    def step(self, t: float, q, qdot, wrench, tau_est, f_des: float, tau_ff=None, f_rate: float = 0.0) -> CycleOutput:
        """One control period at task time ``t`` (s): measured q (rad), qdot (rad/s), the raw base wrench (N, N·m),
        tau_est (N·m), f_des (N) and its rate ``f_rate`` (N/s), arrays over all n joints; ``tau_ff`` the
        feed-forward (N·m, default zero). Returns the task joints' CycleOutput."""
        q = np.asarray(q, dtype=float)
        n = q.size
        ff = np.zeros(n) if tau_ff is None else np.asarray(tau_ff, dtype=float)
        f_meas = self.contact.update(q, wrench).normal_force
        J = self.model.frame_jacobian(q, self.task.frame)[:3]
        ctx = Context(t, q, np.asarray(qdot, dtype=float), np.asarray(tau_est, dtype=float), f_meas, J, ff,
                      float(f_des), float(f_rate))
        command, tau_des = self.law(ctx)
        command = np.atleast_1d(np.asarray(command, dtype=float))
        stopped, reason, limited = False, "", np.zeros(command.size, dtype=bool)
        if self.supervisor is not None:
            s = self.supervisor.update(t, f_meas, command, ff[list(self.task.joints)])
            command, stopped, reason, limited = s.command, s.stopped, s.reason, s.limited
        return CycleOutput(command, np.atleast_1d(np.asarray(tau_des, dtype=float)), f_meas, stopped, reason, limited)
