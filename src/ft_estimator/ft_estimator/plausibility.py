"""Plausibility of each base-wrench sample: is this a reading the sensor and the arm can produce?

Pure numpy and the arm's model (no ROS). :class:`Plausibility` checks one sample (stamp time t s,
joint positions q rad, the calibrated wrench W = (F N, M N·m) the arm exerts on the sensor, about
the sensor centre, sensor axes) and returns a :class:`Result`: one :class:`Verdict` per check,
each naming the check, the axis (or joint) nearest to its limit, the value and the limit.
A sample is plausible when every verdict is. The five checks, in the order they are reported:

- ``range``: |W_k| <= the sensor's rated range on axis k (six limits). Default, when the sensor's
  datasheet values are not given: ``range_factor`` (4) times the largest static load the arm with
  its payload allowance can put on the sensor: force (m_total + m_payload) |g| on every force axis,
  moment (m_total + m_payload) |g| R on every moment axis, R = ``ArmModel.reach`` (the farthest any
  mass or frame of the arm gets from the sensor centre). A base sensor is sized with such a
  multiple so that the dynamic loads and an overload stay inside its range.
- ``rate``: |W_k - W_k,prev| / (t - t_prev) <= the axis' maximum rate (N/s, N·m/s), measured
  against the last *plausible* sample (a rejected reading never becomes the reference, so a reading
  that jumps back after a fault is not rejected for the jump, and a sustained offset is rejected at
  its onset only). Default, at each sample: the half-width of the arm-motion envelope of the
  ``model`` check (below) crossed in ``slew_time`` (25 ms), or in 3 sample periods where that is
  shorter (a fast loop's zero-order-hold commands step every sample: the PUMA's 1 ms torque loop
  moves joint 1's torque by up to 20 N·m per sample, fault-free): the actuators are taken to need at
  least that long to go from zero to full effort (a first-order lag of time constant T has its
  steepest slope, full effort / T, at a step: the Titan's servo valve has T = 30 ms; a band-limited
  controller's commands to an electric drive change slower still). A wrench that moves faster did
  not come from the arm. On the PUMA's Mz (joint 1's torque, effort 97.6 N·m) the default admits
  4.9 kN·m/s, 39 N·m per 8 ms sample: a 50 N·m step is rejected, a smaller one is left to the
  controllers' supervisors. Sensor noise is not added: it must stay far below that per-sample
  change (0.05 N·m here). A controller that switches its joints between full efforts from one
  period to the next (a bang-bang limit cycle) violates the assumption too: those samples are
  rejected as well (105 of 250 in the issue's +50 N·m PUMA limit cycle), which is a fault anyway.
- ``model``: the residual W - c(q, v) must lie within what the arm's own torques, a payload and the
  sensor's accuracy explain, per axis:

      |W_k - c_k| <= sum_i |K_ki| e_i (1 + effort_margin) + payload_k(q) + tolerance_k,

  with W = c - K tau the base wrench as a function of the transmitted joint torques at (q, v)
  (``ArmModel.base_wrench_affine``: eqs 2.7-2.9 in the form of the free-flyer model; the arm's
  weight at q is in c, its accelerations a = M^-1 (tau - C v - g) in K tau), e_i the URDF effort
  limits. The payload allowance is an external force on the tool up to m_payload |g| on every
  force axis and its moment, m_payload |g| R, on every moment axis (a carried payload or a contact
  force alike). The tolerance is ``accuracy`` (2 %) of the rated range: six-axis strain-gauge
  sensors specify their accuracy as one to two percent of full scale, far above the noise (the
  experiments' 0.5 N / 0.05 N·m).
- ``torque``: the joint torques the wrench implies within the effort limits times
  (1 + ``effort_margin``): the ``static`` estimate (eqs 2.7 and 2.10, ``SampleTerms.transmitted``:
  the model's g(q) plus A(q) (W - W_model)), or the ``dynamic`` one (eqs 2.7-2.9) when velocities
  and accelerations are given. The margin (25 %) covers friction adding to the actuator while it
  brakes (the thesis' arms have static friction up to about 12 % of their effort limits) and, in
  the static form, the proximal links' inertial loads of a slow (fine) motion; a fast motion
  checked in the static form can exceed it (give the accelerations).
- ``frozen``: the reading must not be bit-identical on all six axes over ``frozen_samples`` (N)
  consecutive samples. A live strain-gauge sensor's reading carries noise of at least about one
  count of its converter: two consecutive readings of axis k fall on the same count with
  probability p_k = sum_i P_i^2 (P_i the probability of count i under Gaussian noise sigma_k on
  counts of ``resolution`` r_k, the noise centred on a count: the worst case), 0.27 for
  sigma_k = r_k. With the axes independent, N - 1 repeats of all six in a row have probability
  (prod_k p_k)^(N-1); the default N (:func:`frozen_samples`) is the smallest with that probability
  at most ``false_alarm`` (1e-9 per sample: one false alarm in about 3 years of an 8 ms loop):
  N = 4 at the defaults (sigma_k = r_k = the rated range / 2^16, a 16-bit converter: p_k = 0.271,
  prod_k p_k = 4.0e-4 per sample; 3 repeats in a row 6e-11).
  A frozen driver, a stuck converter or a relay repeating its last message (the fault injector's
  ``stuck``) is caught N - 1 samples after the reading froze; the rate, model and torque checks
  pass such a reading (it was plausible when it froze). Declare the sensor's ``resolution`` and
  ``noise`` (its datasheet; 0 entries = the defaults) or N itself; a sensor whose noise is below
  a count (p_k -> 1) gets a larger N (e.g. 7 at sigma = r/2, 19 at r/3.3; :func:`frozen_samples`
  is 0, no check, for a noise-free one: switch ``frozen`` off for such a sensor).
  The check compares each sample with the one before it, plausible or not (:meth:`Plausibility.observe`).
  A run of identical readings counts as frozen only once the joint positions given with them have
  changed since the run began: a noise-free (simulated) sensor under an arm at exact rest reads
  bit-identical and is not told from a frozen one, and a frozen reading is harmless until the arm
  moves; from the first sample the encoders change on, a run already N long is rejected at once.
  (Without positions, ``q`` None, every run counts.)

Default payload allowance: the arm's moving mass (an arm carries at most about its own moving
mass; the Titan II's 21.4 kg test payload is a third of its 65 kg). A declared ``payload_mass``
replaces it. NaN/Inf never reach here (the node drops them as malformed); a non-finite value is
reported as the ``finite`` check. Velocities, when given, enter the Coriolis and centrifugal part
of c (None: at rest). The ft_estimator node and :func:`screen` check at rest, so the check depends
on the sample alone and not on a filter's state; a motion's velocity terms are left to the
envelope, whose full-effort accelerations dwarf them (all 22 position runs of the experiment
catalog, full length, offline twins: no sample rejected).

Offline (``basesense estimate``): :func:`screen` checks a whole run the same way, sample by
sample; the implausible samples come out as NaN and are counted.

Usage (the ft_estimator node and force_control's contact estimate call the same code)::

    check = Plausibility(model, PlausibilityConfig())
    result = check.check(t, q, wrench)     # result.ok, result.failed (the first failing Verdict)
    check.observe(wrench, q)               # the frozen check's count: every sample
    if result.ok: check.accept(t, wrench)  # the rate check's reference: only plausible samples

:meth:`Plausibility.check` does not change the checker; :meth:`Plausibility.observe` counts the
sample for the frozen check, :meth:`Plausibility.accept` stores the reference of the rate check
(:meth:`Plausibility.update` does all three), :meth:`Plausibility.reset` forgets both (a clock jump).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

from arm_description.model import ArmModel
from basesense_ros.param_spec import Param
from ft_estimator.modes import SampleTerms

AXES = ("force.x", "force.y", "force.z", "torque.x", "torque.y", "torque.z")
UNITS = ("N", "N", "N", "N·m", "N·m", "N·m")
CHECKS = ("finite", "range", "rate", "model", "torque", "frozen")
RANGE_FACTOR = 4.0
SLEW_TIME = 0.025  # s
SLEW_SAMPLES = 3  # a drive commanded through a zero-order hold can step every sample: the envelope in 3
EFFORT_MARGIN = 0.25
ACCURACY = 0.02
FROZEN_FALSE_ALARM = 1e-9  # per sample: the default frozen_samples' false-alarm probability
CONVERTER_BITS = 16  # the default resolution: the rated range over 2^16 counts


@dataclass(frozen=True)
class PlausibilityConfig:
    """Limits of :class:`Plausibility` (module docstring). None = the documented default.

    ``range`` (6,) rated range per axis (N, N·m); ``rate`` (6,) maximum rate per axis (N/s, N·m/s),
    None = the arm-motion envelope over ``slew_time``; in both a 0 entry means that axis' default;
    ``payload_mass`` kg (None = the arm's moving mass); ``effort_margin`` fraction above the URDF effort limits; ``accuracy`` fraction of the
    range allowed as sensor error; ``model``/``torque``/``frozen`` switch those checks; ``frozen_samples``
    N of the frozen check (0 = derived from ``resolution`` and ``noise``, (6,) each, with ``false_alarm``
    per sample: :func:`frozen_samples`).
    """

    enabled: bool = True
    range: tuple[float, ...] | None = None
    range_factor: float = RANGE_FACTOR
    rate: tuple[float, ...] | None = None
    slew_time: float = SLEW_TIME
    payload_mass: float | None = None
    effort_margin: float = EFFORT_MARGIN
    accuracy: float = ACCURACY
    model: bool = True
    torque: bool = True
    frozen: bool = True
    frozen_samples: int = 0  # 0 = derived (frozen_samples()) from resolution, noise and false_alarm
    resolution: tuple[float, ...] | None = None  # (6,) N, N·m per count; None / 0 entries = range / 2^16
    noise: tuple[float, ...] | None = None  # (6,) N, N·m sigma; None / 0 entries = one count (the resolution)
    false_alarm: float = FROZEN_FALSE_ALARM

    def validate(self) -> None:
        """Raise ValueError with the reason if a limit is not usable."""
        for name in ("range", "rate", "resolution", "noise"):
            value = getattr(self, name)
            if value is not None:
                if len(value) != 6:
                    raise ValueError(f"plausibility {name} needs 6 values (Fx, Fy, Fz, Mx, My, Mz), got {len(value)}")
                if not all(math.isfinite(v) and v >= 0 for v in value):
                    raise ValueError(f"plausibility {name} limits must be finite and >= 0 (0 = the default), "
                                     f"got {list(value)}")
        for name, low in (("range_factor", 1.0), ("slew_time", 1e-6), ("effort_margin", 0.0), ("accuracy", 0.0)):
            v = getattr(self, name)
            if not (math.isfinite(v) and v >= low):
                raise ValueError(f"plausibility {name} must be finite and >= {low}, got {v}")
        if not (isinstance(self.frozen_samples, (int, np.integer)) and self.frozen_samples >= 0
                and self.frozen_samples != 1):
            raise ValueError(f"plausibility frozen_samples must be 0 (derived) or an integer >= 2, got "
                             f"{self.frozen_samples}")
        if not (math.isfinite(self.false_alarm) and 0.0 < self.false_alarm < 1.0):
            raise ValueError(f"plausibility false_alarm must be a probability in (0, 1), got {self.false_alarm}")
        if self.payload_mass is not None and not (math.isfinite(self.payload_mass) and self.payload_mass >= 0):
            raise ValueError(f"plausibility payload_mass must be finite and >= 0 kg, got {self.payload_mass}")


@dataclass(frozen=True)
class Verdict:
    """One check of one sample: the axis (or joint) nearest to its limit, |value| against ``limit``."""

    check: str  # one of CHECKS
    axis: str  # an AXES name or a joint name
    value: float
    limit: float
    unit: str = ""

    @property
    def ok(self) -> bool:
        """True when |value| <= limit."""
        return bool(abs(self.value) <= self.limit)

    @property
    def message(self) -> str:
        """The verdict in words (what diagnostics and warnings show)."""
        rel = "within" if self.ok else "beyond"
        return (f"{self.check} check: {self.axis} = {self.value:.6g} {self.unit} {rel} its limit "
                f"{self.limit:.6g} {self.unit}").replace("  ", " ")


@dataclass(frozen=True)
class Result:
    """The verdicts of one sample, in :data:`CHECKS` order (the disabled checks left out)."""

    verdicts: tuple[Verdict, ...] = field(default_factory=tuple)

    @property
    def ok(self) -> bool:
        return all(v.ok for v in self.verdicts)

    @property
    def failed(self) -> Verdict | None:
        """The first failing verdict, or None."""
        return next((v for v in self.verdicts if not v.ok), None)


def repeat_probability(resolution: float, sigma: float) -> float:
    """Probability that two independent readings of one axis fall on the same count: counts of width
    ``resolution`` (0 = a continuous reading), Gaussian noise of standard deviation ``sigma`` centred
    on a count (the worst case of the noise's position): sum_i P_i^2, P_i = Phi((i + 1/2) r / sigma) -
    Phi((i - 1/2) r / sigma). 1 without noise, 0 for a continuous reading with noise."""
    if sigma <= 0.0:
        return 1.0
    if resolution <= 0.0:
        return 0.0
    u = resolution / sigma
    half = math.ceil(9.0 / u) + 1  # counts beyond 9 sigma add nothing in double precision
    edges = (np.arange(-half, half + 2) - 0.5) * u
    cdf = np.array([0.5 * (1.0 + math.erf(x / math.sqrt(2.0))) for x in edges])
    return float(min(1.0, np.sum(np.diff(cdf) ** 2)))


def frozen_samples(resolution, noise, false_alarm: float = FROZEN_FALSE_ALARM) -> int:
    """The smallest N for which N consecutive readings bit-identical on all six axes have probability
    at most ``false_alarm`` from a live sensor: (prod_k p_k)^(N-1) <= false_alarm, p_k the
    :func:`repeat_probability` of axis k (``resolution`` and ``noise`` (6,) N, N·m); the axes' noise
    taken independent. 0 when no N is enough (every axis noise-free: the frozen check is off)."""
    logp = sum(math.log(p) if p > 0 else -math.inf for p in
               (repeat_probability(float(r), float(s)) for r, s in zip(resolution, noise)))
    if logp == -math.inf:
        return 2
    if logp >= -1e-12:
        return 0
    return 1 + max(1, math.ceil(math.log(false_alarm) / logp - 1e-9))


def _worst(check: str, names, values, limits, units) -> Verdict:
    """The verdict of the entry with the largest |value| / limit."""
    k = int((np.abs(values) / limits).argmax())
    unit = units[k] if isinstance(units, (tuple, list)) else units
    return Verdict(check, names[k], float(values[k]), float(limits[k]), unit)


class Plausibility:
    """The checks of the module docstring for one arm (``model``) and limits (``config``); keeps the
    last plausible sample as the rate check's reference."""

    def __init__(self, model: ArmModel, config: PlausibilityConfig | None = None):
        self.model = model
        self.effort = np.array([j.effort for j in model.joints])
        self.reach = model.reach()
        self.moving_mass = float(model.link_masses().sum())
        self._ref: tuple[float, np.ndarray] | None = None
        self._last: np.ndarray | None = None  # the last sample observed (frozen check)
        self._same = 0  # how many samples in a row, up to _last, equalled the one before them
        self._q_start: np.ndarray | None = None  # the joint positions at the first sample of that run
        self.configure(config or PlausibilityConfig())

    def configure(self, config: PlausibilityConfig) -> None:
        """New limits (validated; ValueError with the reason). The rate reference is kept."""
        config.validate()
        self.config = config
        weight = float(np.linalg.norm(self.model.gravity))
        self.payload_force = self.payload_mass * weight
        load = (self.model.total_mass() + self.payload_mass) * weight
        self.range = config.range_factor * np.array([load] * 3 + [load * self.reach] * 3)
        if config.range is not None:
            given = np.asarray(config.range, dtype=float)
            self.range = np.where(given > 0, given, self.range)
        self.tolerance = config.accuracy * self.range
        self.resolution = self.range / 2.0 ** CONVERTER_BITS
        if config.resolution is not None:
            given = np.asarray(config.resolution, dtype=float)
            self.resolution = np.where(given > 0, given, self.resolution)
        self.noise = self.resolution.copy()
        if config.noise is not None:
            given = np.asarray(config.noise, dtype=float)
            self.noise = np.where(given > 0, given, self.noise)
        #: N of the frozen check (0: off): the configured one, or derived (:func:`frozen_samples`)
        self.frozen_samples = (0 if not config.frozen else int(config.frozen_samples) if config.frozen_samples
                               else frozen_samples(self.resolution, self.noise, config.false_alarm))

    @property
    def payload_mass(self) -> float:
        """kg, the payload allowance in use (declared, or the arm's moving mass)."""
        return self.moving_mass if self.config.payload_mass is None else float(self.config.payload_mass)

    def with_config(self, **changes) -> None:
        """:meth:`configure` with some fields of the current configuration changed."""
        self.configure(replace(self.config, **changes))

    def reset(self) -> None:
        """Forget the rate check's reference and the frozen check's count (e.g. after a clock jump)."""
        self._ref = None
        self._last = None
        self._same = 0
        self._q_start = None

    # ------------------------------------------------------------------ the checks
    def envelope(self, q, velocity=None) -> tuple[np.ndarray, np.ndarray]:
        """(c, half-width) (6,): the base wrenches the arm's own torques (|tau_i| <= e_i (1 + margin))
        can produce at (q, v) lie in c +- half-width (``ArmModel.base_wrench_affine``)."""
        c, K = self.model.base_wrench_affine(q, velocity)
        return c, np.abs(K) @ (self.effort * (1.0 + self.config.effort_margin))

    def payload_allowance(self) -> np.ndarray:
        """(6,) N, N·m: the external tool force allowed on every force axis and its moment about the
        sensor centre on every moment axis (a bound in every configuration: arm = ``reach``)."""
        f = self.payload_force
        return np.array([f] * 3 + [f * self.reach] * 3)

    def check_range(self, wrench) -> Verdict:
        return _worst("range", AXES, wrench, self.range, UNITS)

    def check_rate(self, t: float, wrench, half_width=None) -> Verdict | None:
        """None when there is no reference yet (first sample) or time did not advance."""
        if self._ref is None or not t > self._ref[0]:
            return None
        dt = t - self._ref[0]
        rate = (np.asarray(wrench, dtype=float) - self._ref[1]) / dt
        # the shorter of slew_time and SLEW_SAMPLES sample periods: a fast (1 ms) torque loop on an
        # electric drive moves its torque by a fifth of its effort range in one sample (measured on the
        # PUMA's joint 1 at 1 ms), which 25 ms of slew would reject
        slew = min(self.config.slew_time, SLEW_SAMPLES * dt)
        limit = None if half_width is None else half_width / slew
        if self.config.rate is not None:
            given = np.asarray(self.config.rate, dtype=float)
            limit = given if limit is None else np.where(given > 0, given, limit)
        return _worst("rate", AXES, rate, limit, tuple(u + "/s" for u in UNITS))

    def check_model(self, wrench, c, half_width) -> Verdict:
        limit = half_width + self.payload_allowance() + self.tolerance
        return _worst("model", AXES, np.asarray(wrench, dtype=float) - c, limit, UNITS)

    def check_torque(self, q, wrench, velocity=None, acceleration=None, terms: SampleTerms | None = None) -> Verdict:
        moving = velocity is not None and acceleration is not None
        terms = SampleTerms(self.model, np.asarray(q, dtype=float)) if terms is None else terms
        tau = terms.transmitted(
            wrench, velocity if moving else None, acceleration if moving else None)
        return _worst("torque", self.model.joint_names, tau, self.effort * (1.0 + self.config.effort_margin), "N·m")

    def check_frozen(self, wrench, q=None) -> Verdict | None:
        """The number of samples in a row, this one included, bit-identical on all six axes against
        ``frozen_samples`` - 1 (no limit while the joint positions ``q`` are those of the run's first
        sample: the arm at rest); None when the check is off or there is no sample before."""
        if not self.frozen_samples or self._last is None:
            return None
        same = np.array_equal(wrench, self._last)
        run = self._same + 2 if same else 1
        at_rest = (same and q is not None and self._q_start is not None
                   and np.array_equal(np.asarray(q, dtype=float), self._q_start))
        if at_rest:
            return Verdict("frozen", "all axes (arm at rest)", float(run), math.inf, "samples")
        return Verdict("frozen", "all axes", float(run), float(self.frozen_samples - 1), "samples")

    def check(self, t: float, q, wrench, velocity=None, acceleration=None,
              terms: SampleTerms | None = None) -> Result:
        """Every enabled check of one sample (t s, q rad, calibrated wrench (6,), optional velocity
        rad/s and acceleration rad/s²); the checker is not changed. An empty Result (ok) when
        ``enabled`` is off. ``terms``: the model at q already evaluated (shared with the estimator)."""
        cfg = self.config
        if not cfg.enabled:
            return Result()
        wrench = np.asarray(wrench, dtype=float)
        if not np.all(np.isfinite(wrench)):
            k = int(np.flatnonzero(~np.isfinite(wrench))[0])
            return Result((Verdict("finite", AXES[k], float(wrench[k]), math.inf, UNITS[k]),))
        verdicts = [self.check_range(wrench)]
        c = half = None
        if cfg.model or cfg.rate is None or not all(r > 0 for r in cfg.rate):
            c, half = self.envelope(q, velocity)
        rate = self.check_rate(float(t), wrench, half)
        if rate is not None:
            verdicts.append(rate)
        if cfg.model:
            verdicts.append(self.check_model(wrench, c, half))
        if cfg.torque:
            verdicts.append(self.check_torque(q, wrench, velocity, acceleration, terms))
        frozen = self.check_frozen(wrench, q)
        if frozen is not None:
            verdicts.append(frozen)
        return Result(tuple(verdicts))

    def observe(self, wrench, q=None) -> None:
        """Count (calibrated) ``wrench``, taken at joint positions ``q``, for the frozen check: call it for
        every sample checked, plausible or not (a frozen reading stays frozen while it is rejected)."""
        wrench = np.asarray(wrench, dtype=float)
        if not np.all(np.isfinite(wrench)):
            return  # never checked as a reading (the finite check): neither breaks nor extends a run
        same = self._last is not None and np.array_equal(wrench, self._last)
        self._same = self._same + 1 if same else 0
        if not same:
            self._q_start = None if q is None else np.array(q, dtype=float)
        self._last = wrench.copy()

    def accept(self, t: float, wrench) -> None:
        """Make (t, wrench) the rate check's reference (call it for plausible samples only)."""
        self._ref = (float(t), np.array(wrench, dtype=float))

    def update(self, t: float, q, wrench, velocity=None, acceleration=None,
               terms: SampleTerms | None = None) -> Result:
        """:meth:`check`, :meth:`observe`, then :meth:`accept` if the sample is plausible."""
        result = self.check(t, q, wrench, velocity, acceleration, terms)
        if self.config.enabled:
            self.observe(wrench, q)
        if result.ok:
            self.accept(t, wrench)
        return result



class Monitor:
    """The plausibility state of a stream of samples, as a node reports it: :class:`Plausibility` on
    each sample, the count of implausible ones, the last failed verdict, and ``faulted`` -- set by an
    implausible sample, cleared only once the samples have been plausible for ``window`` s of stamp
    time since the first plausible one after it (the plausibility window). The ft_estimator node's
    diagnostics are this state; force_control's contact estimate can hold the same.

    ``update`` returns the sample's :class:`Result`; ``changed`` tells whether ``faulted`` flipped on it.
    """

    def __init__(self, checker: Plausibility, window: float = 1.0):
        self.checker = checker
        self.window = float(window)
        self.invalid = 0
        self.fault: Verdict | None = None
        self.faulted = False
        self.valid_since: float | None = None  # s, first plausible sample after the last implausible one
        self.last_time: float | None = None
        self.changed = False

    def update(self, t: float, q, wrench, velocity=None, acceleration=None,
               terms: SampleTerms | None = None) -> Result:
        """Check one sample (t in s of stamp time; see :meth:`Plausibility.check`) and update the state."""
        result = self.checker.update(t, q, wrench, velocity, acceleration, terms)
        was = self.faulted
        self.last_time = float(t)
        if not result.ok:
            self.invalid += 1
            self.fault = result.failed
            self.faulted = True
            self.valid_since = None
        elif self.faulted:
            if self.valid_since is None or t < self.valid_since:
                self.valid_since = float(t)
            if t - self.valid_since >= self.window - 1e-12:
                self.faulted = False
        self.changed = self.faulted != was
        return result

    @property
    def plausible_for(self) -> float | None:
        """s of plausible samples since the last implausible one while ``faulted`` (None otherwise)."""
        if not self.faulted or self.valid_since is None or self.last_time is None:
            return None
        return self.last_time - self.valid_since

    def reset(self) -> None:
        """A clock jump: the rate reference and the window restart (a fault stays until a window passes)."""
        self.checker.reset()
        self.valid_since = None



@dataclass(frozen=True)
class Screen:
    """The plausibility of a whole run (:func:`screen`): ``valid`` (N,) bool, and the failed verdict
    of every implausible sample as (index, Verdict)."""

    valid: np.ndarray
    failures: tuple[tuple[int, Verdict], ...]

    @property
    def invalid(self) -> int:
        return int(self.failures.__len__())

    def summary(self, limit: int = 3) -> str:
        """How many samples are implausible and the first ``limit`` reasons, in words."""
        if not self.failures:
            return f"all {self.valid.size} samples plausible"
        first = "; ".join(f"sample {k}: {v.message}" for k, v in self.failures[:limit])
        return f"{self.invalid} of {self.valid.size} samples implausible (first: {first})"


def screen(checker: Plausibility, t, Q, W) -> Screen:
    """Check the samples of a run in order, as the ft_estimator node does (at rest: no velocities;
    the rate check against the last plausible sample): t (N,) s, Q (N, n) rad, calibrated wrenches
    W (N, 6). The checker's rate reference is left at the run's last plausible sample."""
    t, Q, W = np.asarray(t, dtype=float), np.asarray(Q, dtype=float), np.asarray(W, dtype=float)
    valid = np.ones(len(t), dtype=bool)
    failures = []
    for k in range(len(t)):
        result = checker.update(t[k], Q[k], W[k])
        if not result.ok:
            valid[k] = False
            failures.append((k, result.failed))
    return Screen(valid, tuple(failures))


# ------------------------------------------------------------------ node parameters
def plausibility_params(model: ArmModel) -> list[Param]:
    """The ``plausibility.*`` parameters of a node that checks wrenches (the ft_estimator node; the same
    names for force_control's contact estimate), all live; the payload allowance's default is
    ``model``'s moving mass. :func:`plausibility_config` turns their values into the configuration."""
    d = PlausibilityConfig()
    moving = float(model.link_masses().sum())
    return [
        Param("plausibility.enabled", d.enabled, "check every base_wrench sample; an implausible one gives "
              "an estimate with every effort NaN and ERROR diagnostics naming the check"),
        Param("plausibility.range.force", [0.0] * 3, "the sensor's rated range on Fx, Fy, Fz; 0 = "
              "range.factor x the largest static load (arm + payload allowance)", 0.0, 1e9, length=3, unit="N"),
        Param("plausibility.range.moment", [0.0] * 3, "the sensor's rated range on Mx, My, Mz; 0 = "
              "range.factor x the largest static moment (arm + payload allowance at the arm's reach)",
              0.0, 1e9, length=3, unit="N·m"),
        Param("plausibility.range.factor", d.range_factor, "default rated range as a multiple of the "
              "largest static load", 1.0, 1000.0),
        Param("plausibility.rate.force", [0.0] * 3, "maximum rate of change of Fx, Fy, Fz since the last "
              "plausible sample; 0 = the arm's torque envelope crossed in rate.slew_time", 0.0, 1e12,
              length=3, unit="N/s"),
        Param("plausibility.rate.moment", [0.0] * 3, "maximum rate of change of Mx, My, Mz; 0 = the arm's "
              "torque envelope crossed in rate.slew_time", 0.0, 1e12, length=3, unit="N·m/s"),
        Param("plausibility.rate.slew_time", d.slew_time, "shortest time in which the actuators go from "
              "zero to full effort (default rate limits)", 1e-4, 10.0, unit="s"),
        Param("plausibility.payload_mass", moving, "payload allowance: the largest tool load (payload or "
              "contact force / g) the wrench may carry beyond the arm's model; default the arm's moving mass",
              0.0, 1e5, unit="kg"),
        Param("plausibility.effort_margin", d.effort_margin, "fraction above the URDF effort limits the "
              "joint torques may reach (friction, unmodelled loads)", 0.0, 10.0),
        Param("plausibility.accuracy", d.accuracy, "sensor error allowed in the model check, as a fraction "
              "of the rated range", 0.0, 1.0),
        Param("plausibility.model_check", d.model, "check the wrench against what the arm's torques, the "
              "payload allowance and the accuracy explain"),
        Param("plausibility.torque_check", d.torque, "check the joint torques the wrench implies against "
              "the effort limits"),
        Param("plausibility.frozen_check", d.frozen, "reject a reading bit-identical on all six axes over "
              "frozen.samples consecutive samples (a live sensor's noise changes some axis)"),
        Param("plausibility.frozen.samples", d.frozen_samples, "N of the frozen check; 0 = the smallest N whose "
              "false-alarm probability per sample is at most frozen.false_alarm for the sensor's resolution and "
              "noise (4 at the defaults)", 0, 1000000, unit="samples"),
        Param("plausibility.frozen.resolution.force", [0.0] * 3, "the sensor's count on Fx, Fy, Fz; 0 = the "
              "rated range / 2^16 (a 16-bit converter)", 0.0, 1e6, length=3, unit="N"),
        Param("plausibility.frozen.resolution.moment", [0.0] * 3, "the sensor's count on Mx, My, Mz; 0 = the "
              "rated range / 2^16", 0.0, 1e6, length=3, unit="N·m"),
        Param("plausibility.frozen.noise.force", [0.0] * 3, "the sensor's noise (standard deviation) on Fx, Fy, "
              "Fz; 0 = one count (the resolution)", 0.0, 1e6, length=3, unit="N"),
        Param("plausibility.frozen.noise.moment", [0.0] * 3, "the sensor's noise on Mx, My, Mz; 0 = one count",
              0.0, 1e6, length=3, unit="N·m"),
        Param("plausibility.frozen.false_alarm", d.false_alarm, "false-alarm probability per sample of the "
              "derived frozen.samples", 1e-300, 0.5),
        Param("plausibility.window", 1.0, "diagnostics stay at ERROR until the wrench has been plausible "
              "for this long (stamp time) after the last implausible sample", 0.0, 3600.0, unit="s"),
    ]


def plausibility_config(values: dict) -> PlausibilityConfig:
    """The typed plausibility configuration of the node's parameter ``values`` (0 entries = defaults)."""
    rng = tuple(values["plausibility.range.force"]) + tuple(values["plausibility.range.moment"])
    rate = tuple(values["plausibility.rate.force"]) + tuple(values["plausibility.rate.moment"])
    resolution = (tuple(values["plausibility.frozen.resolution.force"])
                  + tuple(values["plausibility.frozen.resolution.moment"]))
    noise = tuple(values["plausibility.frozen.noise.force"]) + tuple(values["plausibility.frozen.noise.moment"])
    return PlausibilityConfig(
        enabled=values["plausibility.enabled"], range=rng if any(rng) else None,
        range_factor=values["plausibility.range.factor"], rate=rate if any(rate) else None,
        slew_time=values["plausibility.rate.slew_time"], payload_mass=values["plausibility.payload_mass"],
        effort_margin=values["plausibility.effort_margin"], accuracy=values["plausibility.accuracy"],
        model=values["plausibility.model_check"], torque=values["plausibility.torque_check"],
        frozen=values["plausibility.frozen_check"], frozen_samples=int(values["plausibility.frozen.samples"]),
        resolution=resolution if any(resolution) else None, noise=noise if any(noise) else None,
        false_alarm=values["plausibility.frozen.false_alarm"])
