"""Joint control laws of the thesis (chapter 2.3.1, 2.5.1, 3.4), discrete time, no ROS.

Every law runs once per control period T on one joint and returns the actuator command (N·m):

``pd``   (eq 2.15 alone)  u = ff + Kp·e + Kd·ė
``p``                     u = ff + Kp·e
``pid``                   u = ff + Kp·e + Kd·ė + Ki·∫e
``pi``   (Titan baseline) u = ff + Kp·e + Ki·∫e
``torque`` (eqs 2.13/2.14 with 2.15, or 2.20 with 2.21: "P + base sensor feedback")
                          τ_des = Kp·e + Kd·ė   (outer ``pd``)  or  Kp·e   (outer ``p``)
                          u = ff + τ_des + K_int·∫(τ_des − τ_est)
``torque_tracking`` (Fig 2.8, chapter 3.4) τ_des = τ_ref from a trajectory, optionally with the
                          eq 3.7 damping term and the eq 3.8 dominant pole a/(s+a):
                          u = ff + F_a(τ_des) + K_int·∫(τ_des − τ_est) − D·θ̇

with e = θ_d − θ, ė = θ̇_d − θ̇ (θ̇ as the controller sees it: the backward difference of encoder
positions) and ff a feed-forward torque supplied by the caller (e.g. the model's gravity torque; the
same for every controller of a comparison). Eq 3.7 writes "+K_d·θ̇"; a damping term opposes the
motion, so it is implemented as −D·θ̇ with D >= 0.

Where the feed-forward enters the torque loop (``ff_in_loop``): with a *tare* estimate (the static
wrench removed, so τ_est is the change of joint torque since the tare) ff is added outside the loop;
with a *static/dynamic* estimate (τ_est includes gravity) ff is part of τ_des, so the loop tracks
τ_des + ff.

Discretisation (period T, sample k): the integral is the rectangle rule including the current
sample, I_k = I_{k−1} + g·T·x_k, where g is the integral gain and x_k the integrand (e or
τ_des − τ_est); the state stores the integral *term* in N·m (g already applied), so a gain changed on
line acts on the integration from the next sample on without a jump (bumpless). The eq 3.8 pole is
the exact discretisation of a/(s+a) with a zero-order-held input: y_k = y_{k−1} + (1 − e^{−aT})(x_k − y_{k−1}).

Saturation and anti-windup: the command is clipped at ±effort_limit. With ``anti_windup = "clamp"``
(conditional integration, clamping) an integration step that would take the unsaturated command past
the effort limit in the direction of the integrand is cut at the saturation point: the integral moves
at most until the command reaches the limit and never backwards (if it is already past that point it
is held). So the integral never winds up into saturation, yet keeps integrating inside the linear
range (a step is never rejected whole, which would stall a large integral that must cross the whole
range). Independently the integral term is kept within ±integral_limit (N·m, default the effort
limit). ``anti_windup = "none"`` integrates always (still bounded by integral_limit, which may be inf).
``Output.integrating`` is False on samples where the clamp acted.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, fields, replace

LAWS = ("pd", "p", "pid", "pi", "torque", "torque_tracking")
OUTER_LOOPS = ("pd", "p")
ANTI_WINDUP = ("clamp", "none")
POLE_ON = ("feedforward", "desired")
TORQUE_LAWS = ("torque", "torque_tracking")

# gain name -> (low, high, unit, meaning)
GAIN_RANGES: dict[str, tuple[float, float, str, str]] = {
    "kp": (0.0, 1e7, "N·m/rad", "proportional gain on the position error"),
    "kd": (0.0, 1e5, "N·m·s/rad", "derivative gain on the velocity error"),
    "ki": (0.0, 1e8, "N·m/(rad·s)", "integral gain on the position error (pid, pi)"),
    "k_int": (0.0, 1e5, "1/s", "integral gain of the torque loop, eq 2.13 (torque, torque_tracking)"),
    "damping": (0.0, 1e5, "N·m·s/rad", "velocity damping of torque tracking, eq 3.7"),
    "pole": (0.0, 1e5, "rad/s", "dominant pole a of torque tracking, eq 3.8 (0 = none)"),
}

# which gains each law uses (the others are ignored)
USES: dict[str, tuple[str, ...]] = {
    "pd": ("kp", "kd"),
    "p": ("kp",),
    "pid": ("kp", "kd", "ki"),
    "pi": ("kp", "ki"),
    "torque": ("kp", "kd", "k_int"),
    "torque_tracking": ("k_int", "damping", "pole"),
}


class GainError(ValueError):
    """A gain or setting that is refused; the message says which, the value and the accepted range."""


@dataclass(frozen=True)
class Gains:
    """Gains of one joint (SI units, see GAIN_RANGES); a law uses only its own (USES)."""

    kp: float = 0.0
    kd: float = 0.0
    ki: float = 0.0
    k_int: float = 0.0
    damping: float = 0.0
    pole: float = 0.0

    def as_dict(self) -> dict[str, float]:
        """Every gain by name (the keys of GAIN_RANGES), in SI units."""
        return {f.name: getattr(self, f.name) for f in fields(self)}


def gain_reason(name: str, value, joint: str = "") -> str | None:
    """Why ``value`` is not acceptable for gain ``name``, or None."""
    where = f" of {joint}" if joint else ""
    if name not in GAIN_RANGES:
        return f"unknown gain '{name}'{where}; gains are {list(GAIN_RANGES)}"
    low, high, unit, _ = GAIN_RANGES[name]
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return f"gain {name}{where} must be a number, got {value!r}"
    if not math.isfinite(value):
        return f"gain {name}{where} = {value} is not finite; accepted range [{low:g}, {high:g}] {unit}"
    if not low <= value <= high:
        return f"gain {name}{where} = {value:g} is outside the accepted range [{low:g}, {high:g}] {unit}"
    return None


def validate_gains(gains: Gains, joint: str = "") -> None:
    """Raise GainError naming the first unacceptable gain."""
    for name, value in gains.as_dict().items():
        reason = gain_reason(name, value, joint)
        if reason:
            raise GainError(reason)


@dataclass(frozen=True)
class JointConfig:
    """Everything that defines one joint's controller (immutable; replace it to change on line)."""

    law: str = "pd"
    gains: Gains = field(default_factory=Gains)
    period: float = 0.008  # s, the control period T
    effort_limit: float = math.inf  # N·m, output saturation
    outer: str = "pd"  # outer loop of the torque law: "pd" (eq 2.15) or "p" (eq 2.21)
    anti_windup: str = "clamp"
    integral_limit: float | None = None  # N·m bound of the integral term; None = effort_limit
    ff_in_loop: bool = False  # torque loop: feed-forward part of tau_des (static/dynamic estimate)
    pole_on: str = "feedforward"  # eq 3.8 pole on the feed-forward only (literal) or on tau_des
    name: str = ""  # joint name, for messages

    def __post_init__(self):
        where = f" of {self.name}" if self.name else ""
        if self.law not in LAWS:
            raise GainError(f"controller{where} = '{self.law}' is not one of {list(LAWS)}")
        if self.outer not in OUTER_LOOPS:
            raise GainError(f"outer loop{where} = '{self.outer}' is not one of {list(OUTER_LOOPS)}")
        if self.anti_windup not in ANTI_WINDUP:
            raise GainError(f"anti_windup{where} = '{self.anti_windup}' is not one of {list(ANTI_WINDUP)}")
        if self.pole_on not in POLE_ON:
            raise GainError(f"pole_on{where} = '{self.pole_on}' is not one of {list(POLE_ON)}")
        if not (math.isfinite(self.period) and 0.0 < self.period <= 1.0):
            raise GainError(f"control period{where} = {self.period} s is outside (0, 1] s")
        if math.isnan(self.effort_limit) or self.effort_limit <= 0.0:
            raise GainError(f"effort limit{where} = {self.effort_limit} N·m must be > 0")
        if self.integral_limit is not None and (math.isnan(self.integral_limit) or self.integral_limit < 0):
            raise GainError(f"integral limit{where} = {self.integral_limit} N·m must be >= 0")
        validate_gains(self.gains, self.name)

    @property
    def uses_estimate(self) -> bool:
        """True for the torque laws (TORQUE_LAWS), which need the estimated joint torque τ_est every sample (eqs
        2.13/2.20)."""
        return self.law in TORQUE_LAWS

    @property
    def integral_bound(self) -> float:
        """Bound of the integral term (N·m): ``integral_limit``, or the effort limit when that is None."""
        return self.effort_limit if self.integral_limit is None else self.integral_limit


@dataclass
class JointState:
    """The controller's memory for one joint."""

    integral: float = 0.0  # N·m, the integral term (gain applied)
    filtered: float | None = None  # N·m, eq 3.8 pole output (None until the first sample)
    command: float = 0.0  # N·m, last command
    saturated: bool = False


@dataclass(frozen=True)
class Output:
    """One control step of one joint: the command and what it was made of."""

    command: float  # N·m, saturated
    unsaturated: float  # N·m, before saturation
    tau_des: float  # N·m, desired torque of the torque laws (the outer-loop output otherwise)
    error: float  # rad, θ_d − θ
    error_rate: float  # rad/s, θ̇_d − θ̇
    integral: float  # N·m, integral term after this step
    saturated: bool
    integrating: bool  # False when anti-windup held the integral on this step


class JointController:
    """One joint's control law; ``update`` once per control period."""

    def __init__(self, config: JointConfig):
        self.config = config
        self.state = JointState()

    def reset(self) -> None:
        """Forget the integral, the eq 3.8 filter state and the last command (a fresh JointState)."""
        self.state = JointState()

    def configure(self, config: JointConfig) -> None:
        """New gains/settings from the next update; the integral is kept (clipped to the new bound) unless the law
        or the outer loop changed, which resets the state."""
        if config.law != self.config.law or config.outer != self.config.outer:
            self.reset()
        self.config = config
        bound = config.integral_bound
        self.state.integral = max(-bound, min(bound, self.state.integral))

    def update(self, q: float, qdot: float, qd: float = 0.0, qd_dot: float = 0.0,
               tau_est: float | None = None, tau_ff: float = 0.0, tau_ref: float = 0.0,
               hold_integral: bool = False) -> Output:
        """One step. q, qdot: measured position (rad) and velocity (rad/s); qd, qd_dot: desired;
        tau_est: estimated joint torque (torque laws only); tau_ff: feed-forward torque (N·m);
        tau_ref: desired torque of ``torque_tracking``. ``hold_integral``: no integration on this
        step (a torque law then needs no tau_est: the estimate of this sample is missing)."""
        c, g, s = self.config, self.config.gains, self.state
        T = c.period
        e = qd - q
        edot = qd_dot - qdot
        law = c.law
        inner = 0.0  # the part of the command before the integral
        rate = 0.0  # integrand times gain (N·m/s)
        if law in TORQUE_LAWS:
            if hold_integral and tau_est is None:
                tau_est = math.nan
            elif tau_est is None or not math.isfinite(tau_est):
                raise ValueError(f"{c.name or 'joint'}: the {law} law needs a finite tau_est, got {tau_est}")
            if law == "torque":
                tau_des = g.kp * e + (g.kd * edot if c.outer == "pd" else 0.0)
                target = tau_des + (tau_ff if c.ff_in_loop else 0.0)
                inner = target + (0.0 if c.ff_in_loop else tau_ff)
            else:
                tau_des = tau_ref
                target = tau_des + (tau_ff if c.ff_in_loop else 0.0)
                fed = target
                if g.pole > 0.0:
                    alpha = 1.0 - math.exp(-g.pole * T)
                    s.filtered = 0.0 if s.filtered is None else s.filtered
                    s.filtered = s.filtered + alpha * (target - s.filtered)
                    fed = s.filtered
                    if c.pole_on == "desired":
                        target = fed
                inner = fed + (0.0 if c.ff_in_loop else tau_ff) - g.damping * qdot
            rate = 0.0 if hold_integral else g.k_int * (target - tau_est)
        else:
            tau_des = g.kp * e + (g.kd * edot if law in ("pd", "pid") else 0.0)
            inner = tau_ff + tau_des
            if law in ("pid", "pi") and not hold_integral:
                rate = g.ki * e
        bound = c.integral_bound
        candidate = max(-bound, min(bound, s.integral + rate * T))
        integrating = True
        if c.anti_windup == "clamp" and rate != 0.0:
            u_try, limit = inner + candidate, c.effort_limit
            if u_try > limit and rate > 0:  # integrate at most up to the saturation point, never back
                candidate, integrating = max(s.integral, min(candidate, limit - inner)), False
            elif u_try < -limit and rate < 0:
                candidate, integrating = min(s.integral, max(candidate, -limit - inner)), False
        s.integral = candidate
        unsat = inner + s.integral
        command = max(-c.effort_limit, min(c.effort_limit, unsat))
        s.command = command
        s.saturated = command != unsat
        return Output(command, unsat, tau_des, e, edot, s.integral, s.saturated, integrating)


class ArmController:
    """The joint controllers of an arm, in ``joint_names`` order (the order of every array here)."""

    def __init__(self, configs: list[JointConfig]):
        self.joints = [JointController(c) for c in configs]
        self.joint_names = [c.name for c in configs]

    @property
    def configs(self) -> list[JointConfig]:
        """The current JointConfig of every joint, in ``joint_names`` order."""
        return [j.config for j in self.joints]

    @property
    def needs_estimate(self) -> list[bool]:
        """Per joint, whether its law needs τ_est (JointConfig.uses_estimate)."""
        return [j.config.uses_estimate for j in self.joints]

    def reset(self) -> None:
        """Reset every joint's controller state (JointController.reset)."""
        for j in self.joints:
            j.reset()

    def configure(self, index: int, config: JointConfig) -> None:
        """New config for the joint at ``index`` (JointController.configure: the integral is kept unless the law or
        outer loop changed)."""
        self.joints[index].configure(config)

    def update(self, q, qdot, qd, qd_dot, tau_est=None, tau_ff=None, tau_ref=None,
               hold_integral: bool = False) -> list[Output]:
        """One step of every joint; ``hold_integral``: the estimate of this sample is missing, the
        torque laws hold their integral (the other laws do not need it and run as usual)."""
        n = len(self.joints)
        tau_ff = [0.0] * n if tau_ff is None else tau_ff
        tau_ref = [0.0] * n if tau_ref is None else tau_ref
        out = []
        for i, j in enumerate(self.joints):
            est = None if tau_est is None else tau_est[i]
            hold = hold_integral and j.config.uses_estimate
            if hold and est is not None and not math.isfinite(est):
                est = None
            out.append(j.update(float(q[i]), float(qdot[i]), float(qd[i]), float(qd_dot[i]),
                                None if est is None else float(est), float(tau_ff[i]), float(tau_ref[i]),
                                hold))
        return out


def with_gains(config: JointConfig, **gains) -> JointConfig:
    """``config`` with some gains replaced (validated)."""
    return replace(config, gains=replace(config.gains, **gains))
