"""The contact estimator per sample: residual, detection, isolation, identification, reaction.

``ContactEstimator.update(t, q, wrench)`` runs the residual (:mod:`contact_sensing.residual`) and
its test (:mod:`contact_sensing.detection`) on every sample. While a contact is detected, the
residual minus the baseline (the mean residual just before the onset: what the model error was
there) is averaged over the last ``window`` samples of the contact (fewer at its start), and the
average is isolated on the collision geometry and identified (:mod:`contact_sensing.isolation`) on
every sample, at the configuration of the middle of the averaged samples (where the mean wrench's
point was on a moving arm), then carried by its link to the current configuration: the first
estimate comes with the detection, later ones have less noise and follow a force that changes (the
arm's response to the push, which the lagging derivative filter first misses, dies out of the window).

Reaction (in the spirit of ISO/TS 15066's body-region limits): ``reaction`` ``stop`` asks for a
stop on every detection, ``compliant`` for the controller's switch to a compliant law (the node
carries it out: zero stiffness, gravity compensation); ``limit`` asks for a stop only when the
identified force exceeds the limit of the link it is on (``limits``: link -> N, ``default_limit`` for
the others); ``none`` reports only. The request is latched (``stop_requested``) until
:meth:`ContactEstimator.clear_stop`.
"""
from __future__ import annotations

from collections import deque
from dataclasses import dataclass, field

import numpy as np

from contact_sensing.detection import Detector, DetectorConfig, chi2_6_survival
from contact_sensing.geometry import ArmGeometry
from contact_sensing.isolation import Isolation, isolate, moved
from contact_sensing.residual import ResidualModel

REACTIONS = ("stop", "compliant", "limit", "none")


@dataclass(frozen=True)
class ContactConfig:
    """Settings of :class:`ContactEstimator` besides the band and the filter (module docstring)."""

    detector: DetectorConfig = DetectorConfig()
    window: int = 16  # samples of the contact averaged for isolation and identification
    baseline: int = 25  # samples before the onset whose mean residual is the baseline (0: none)
    guard: int = 0  # the newest samples before the onset left out of the baseline (the test's own delay)
    max_miss: float = 0.05  # m: a line missing every shape by more is "no link"
    reaction: str = "stop"
    limits: dict = field(default_factory=dict)  # link -> force limit, N
    default_limit: float = 140.0  # N, ISO/TS 15066 Table A.2: quasi-static limit of the chest and the hands

    def validate(self) -> None:
        """ValueError with the reason if a setting is out of range."""
        self.detector.validate()
        if self.window < 1:
            raise ValueError(f"window must be >= 1 sample, got {self.window}")
        if self.baseline < 0:
            raise ValueError(f"baseline must be >= 0 samples, got {self.baseline}")
        if self.guard < 0:
            raise ValueError(f"guard must be >= 0 samples, got {self.guard}")
        if self.reaction not in REACTIONS:
            raise ValueError(f"reaction '{self.reaction}' is not one of {list(REACTIONS)}")
        for name, value in {**self.limits, "default_limit": self.default_limit}.items():
            if not value > 0:
                raise ValueError(f"force limit of {name} must be > 0 N, got {value}")

    def limit(self, link: str | None) -> float:
        """The force limit (N) of ``link``."""
        return float(self.limits.get(link, self.default_limit))


@dataclass(frozen=True)
class ContactState:
    """One sample's result. ``detected``/``onset`` from the test, ``statistic``/``threshold`` its
    numbers and ``confidence`` 1 - P(D >= statistic | no contact); ``residual`` (6,) and ``sigma`` (6,)
    the residual and its band; ``isolation`` the contact (None while none is detected);
    ``peak_force`` (N) the largest identified force of the current contact; ``limit_exceeded`` and
    ``stop`` the reaction (``stop`` True on the sample a stop is first requested)."""

    t: float
    detected: bool
    onset: bool
    statistic: float
    threshold: float
    confidence: float
    residual: np.ndarray
    sigma: np.ndarray
    isolation: Isolation | None = None
    peak_force: float = 0.0
    limit_exceeded: bool = False
    stop: bool = False


class ContactEstimator:
    """Contact sensing of one arm from its base sensor, per sample (module docstring). ``residual``
    may be None for a user that computes the residuals itself and calls :meth:`step`."""

    def __init__(self, residual: ResidualModel | None, geometry: ArmGeometry, config: ContactConfig = ContactConfig()):
        self.residual = residual
        self.geometry = geometry
        self.detector = Detector(config.detector)
        self.configure(config)
        self.reset()

    def configure(self, config: ContactConfig) -> None:
        """New settings from the next sample on (live tuning)."""
        config.validate()
        self.config = config
        self.detector.configure(config.detector)

    def reset(self) -> None:
        """Forget everything (filter, tare, detection, the stop request)."""
        if self.residual is not None:
            self.residual.reset()
        self.detector.reset()
        self._history: deque = deque(maxlen=max(self.config.baseline + self.config.guard, 1))
        self._isolation: Isolation | None = None
        self._window: deque = deque(maxlen=self.config.window)
        self._baseline = np.zeros(6)
        self.peak_force = 0.0
        self.stop_requested = False
        self.last: ContactState | None = None

    def clear_stop(self) -> None:
        """Clear a latched stop request (after the operator re-armed the arm)."""
        self.stop_requested = False

    def update(self, t: float, q, wrench) -> ContactState:
        """One sample: t (s), q (n,) rad, the measured base wrench (6,)."""
        res = self.residual.update(t, q, wrench)
        return self.step(q, res, self.residual.tared)

    def step(self, q, res, tared: bool = True) -> ContactState:
        """One sample from its residual ``res`` (:class:`contact_sensing.residual.Residual`) at q: the
        detection, isolation and reaction part of :meth:`update`."""
        t = res.t
        if not tared:
            state = ContactState(t, False, False, 0.0, self.detector.threshold, 0.0, res.wrench, res.sigma)
            self.last = state
            return state
        det = self.detector.update(res.test, res.sigma)
        iso = None
        exceeded = stop = False
        if det.onset:
            # a test that sees the contact late (the matched residual, through H) leaves the contact's
            # first samples in the history: ``guard`` of them are not baseline
            kept = list(self._history)[:max(len(self._history) - self.config.guard, 0)]
            self._baseline = np.mean(kept, axis=0) if kept else np.zeros(6)
            self._window = deque(maxlen=self.config.window)
            self.peak_force = 0.0
        if det.detected:
            current = res.wrench - self._baseline
            if self._window.maxlen != self.config.window:
                self._window = deque(self._window, maxlen=self.config.window)
            self._window.append((current, np.asarray(q, dtype=float)))
            q_mid = self._window[len(self._window) // 2][1]  # where the mean wrench's point was
            mean = np.mean([w for w, _ in self._window], axis=0)
            self._isolation = isolate(self.geometry, q_mid, mean, self.config.max_miss)
            self._q_iso = q_mid
            iso = moved(self._isolation, self.geometry, self._q_iso, q) if self._isolation.candidates \
                else self._isolation
            self.peak_force = max(self.peak_force, float(np.linalg.norm(current[:3])))
            exceeded = self.peak_force > self.config.limit(iso.link)
            wants = self.config.reaction in ("stop", "compliant") or (self.config.reaction == "limit" and exceeded)
            if wants and not self.stop_requested:
                self.stop_requested = stop = True
        elif self.config.baseline > 0:
            if self._history.maxlen != self.config.baseline + self.config.guard:
                self._history = deque(self._history, maxlen=self.config.baseline + self.config.guard)
            self._history.append(res.wrench)
        state = ContactState(t, det.detected, det.onset, det.statistic, det.threshold,
                             1.0 - chi2_6_survival(det.statistic), res.wrench, res.sigma, iso,
                             self.peak_force, exceeded, stop)
        self.last = state
        return state
