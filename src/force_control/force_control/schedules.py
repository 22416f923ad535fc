"""Desired-force schedules f_des(t) (N, task time t in s from the end of the tare), no ROS.

Every schedule is a frozen dataclass with ``__call__(t) -> f_des`` and ``rate(t) -> df_des/dt``
(N/s, the feed-forward of the laws that use it). The node's ``force.schedule`` parameter names
the first three (:data:`SCHEDULES`); the others serve the thesis' experiments (chapter 3.5):

- :class:`ConstantSchedule`: one value;
- :class:`StepSchedule`: before -> after at ``start`` (Figs 3.7-3.9);
- :class:`StaircaseSchedule`: resolution ladders of several sizes back to back (Figs 3.15-3.17);
- :class:`LadderSchedule`: one resolution ladder (base, base + size, base, ...);
- :class:`SequenceSchedule`: piecewise-constant levels;
- :class:`TrialSchedule`: the force tuning's trial (step, sine while the joint slides, two steps).
"""
from __future__ import annotations

import math
from dataclasses import dataclass


SCHEDULES = ("constant", "step", "staircase")


@dataclass(frozen=True)
class ConstantSchedule:
    """f_des = ``value`` (N) at all times."""

    value: float = 0.0

    def __call__(self, t: float) -> float:
        return self.value

    def rate(self, t: float) -> float:
        """df_des/dt = 0 (N/s)."""
        return 0.0


# ------------------------------------------------------------------------------ schedules
@dataclass(frozen=True)
class StepSchedule:
    """f_des = before for t < start, after from then on (N)."""

    after: float = 10.0
    start: float = 0.1
    before: float = 0.0

    def __call__(self, t: float) -> float:
        return self.after if t >= self.start - 1e-9 else self.before

    def rate(self, t: float) -> float:
        """df_des/dt = 0 (N/s): the step is not differentiated."""
        return 0.0


@dataclass(frozen=True)
class StaircaseSchedule:
    """Resolution ladders back to back: ramp 0 -> ``base`` (N) over ``ramp`` s, hold ``base`` until
    ``start``; then for each size s of ``sizes`` (in the given order) ``holds`` holds of ``hold`` s,
    alternating base (first), base + s, base, ... With one size it is
    :class:`LadderSchedule`."""

    sizes: tuple[float, ...]
    base: float = 5.0
    ramp: float = 1.0
    start: float = 3.0
    hold: float = 5.0
    holds: int = 8

    def __post_init__(self):
        if not self.sizes or any(not (math.isfinite(s) and s > 0) for s in self.sizes):
            raise ValueError(f"staircase sizes must be positive N, got {list(self.sizes)}")
        if self.holds < 2 or not self.hold > 0 or self.ramp < 0 or self.start < self.ramp:
            raise ValueError("staircase needs holds >= 2, hold > 0 s and 0 <= ramp <= start")

    @property
    def segment(self) -> float:
        """Duration of one ladder, ``holds`` · ``hold`` (s)."""
        return self.hold * self.holds

    @property
    def duration(self) -> float:
        """Task time of the whole staircase: ``start`` plus one segment per size (s)."""
        return self.start + self.segment * len(self.sizes)

    def __call__(self, t: float) -> float:
        if t < self.ramp:
            return self.base * t / self.ramp
        if t < self.start:
            return self.base
        i = min(int((t - self.start) // self.segment), len(self.sizes) - 1)
        k = min(int((t - self.start - i * self.segment) // self.hold), self.holds - 1)
        return self.base + (self.sizes[i] if k % 2 == 1 else 0.0)

    def rate(self, t: float) -> float:
        """df_des/dt (N/s): base/ramp during the ramp, 0 elsewhere."""
        return self.base / self.ramp if 0 <= t < self.ramp else 0.0

    def windows(self, i: int) -> list[tuple[float, float, float]]:
        """(t_begin, t_end, level) of every hold of size ``sizes[i]`` (force_measures.ladder_result)."""
        t0 = self.start + i * self.segment
        return [(t0 + k * self.hold, t0 + (k + 1) * self.hold, self.base + (self.sizes[i] if k % 2 else 0.0))
                for k in range(self.holds)]


@dataclass(frozen=True)
class LadderSchedule:
    """Resolution ladder: ramp to ``base`` (N) over ``ramp`` s, settle until ``start``, then
    alternate base + size / base every ``hold`` s for ``holds`` holds (the first hold is the base).
    """

    size: float
    base: float = 5.0
    ramp: float = 1.0
    start: float = 4.0
    hold: float = 5.0
    holds: int = 8

    @property
    def duration(self) -> float:
        """Task time of the ladder: ``start`` + ``holds`` · ``hold`` (s)."""
        return self.start + self.hold * self.holds

    def level(self, k: int) -> float:
        """Desired force of hold k (N): base for even k, base + size for odd k."""
        return self.base + (self.size if k % 2 == 1 else 0.0)

    def __call__(self, t: float) -> float:
        if t < self.ramp:
            return self.base * t / self.ramp
        if t < self.start:
            return self.base
        k = min(int((t - self.start) // self.hold), self.holds - 1)
        return self.level(k)

    def rate(self, t: float) -> float:
        """df_des/dt (N/s): base/ramp during the ramp, 0 elsewhere."""
        return self.base / self.ramp if t < self.ramp else 0.0

    def windows(self) -> list[tuple[float, float, float]]:
        """(t_begin, t_end, level) of every hold."""
        return [(self.start + k * self.hold, self.start + (k + 1) * self.hold, self.level(k))
                for k in range(self.holds)]


@dataclass(frozen=True)
class SequenceSchedule:
    """Piecewise-constant f_des: ``points`` = ((t_i, f_i), ...) sorted by t; f = 0 before the first."""

    points: tuple[tuple[float, float], ...]

    def __call__(self, t: float) -> float:
        f = 0.0
        for ti, fi in self.points:
            if t >= ti - 1e-9:
                f = fi
        return f

    def rate(self, t: float) -> float:
        """df_des/dt = 0 (N/s): the levels are not differentiated."""
        return 0.0


@dataclass(frozen=True)
class TrialSchedule:
    """The tuning trial (force_tuning): 0 -> ``level`` N at 0.1 s; from ``sine_start`` a sine
    level + amplitude·sin(2π f (t − sine_start)) for ``sine_time`` s (the joint has to keep sliding,
    which is when the torque loop is closed through the moving joint); then steps to level/2 and
    1.5·level one second apart; ends one second later."""

    level: float = 10.0
    amplitude: float = 5.0
    frequency: float = 0.5
    sine_start: float = 2.0
    sine_time: float = 3.0

    @property
    def duration(self) -> float:
        """Task time of the trial: sine_start + sine_time + 2 s (the two steps, 1 s each)."""
        return self.sine_start + self.sine_time + 2.0

    def __call__(self, t: float) -> float:
        t1 = self.sine_start + self.sine_time
        if t < 0.1 - 1e-9:
            return 0.0
        if t < self.sine_start:
            return self.level
        if t < t1:
            return self.level + self.amplitude * math.sin(2 * math.pi * self.frequency * (t - self.sine_start))
        return 0.5 * self.level if t < t1 + 1.0 else 1.5 * self.level

    def rate(self, t: float) -> float:
        """df_des/dt (N/s): the sine's derivative while it runs, 0 elsewhere."""
        if self.sine_start <= t < self.sine_start + self.sine_time:
            w = 2 * math.pi * self.frequency
            return self.amplitude * w * math.cos(w * (t - self.sine_start))
        return 0.0
