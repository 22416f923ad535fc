"""The fault injector: a :class:`~fault_injection.scenario.Scenario` applied to a stream of wrench
samples, one sample at a time (pure, no ROS; the ``fault_injector`` node is a thin wrapper).

Each input sample (its stamp in integer nanoseconds and its six values) gives one :class:`Step`: the
sample to relay (or none, for a dropout), the stray commands due at it and the faults that started
or ended with it. Everything is a function of the samples in order -- their stamps, never the wall
clock -- so a lockstep run with faults is bit-identical from run to run: time is the stamp minus the
first sample's stamp, and a noise burst draws from a generator seeded by (scenario seed, fault
index, sample stamp), independent of how many samples came before.

A stamp older than the previous one is a clock restart (a simulator reset, a bag replayed): the
scenario starts again from that sample.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .scenario import Fault, Scenario

NS = 1_000_000_000


def _ns(seconds: float) -> int:
    return int(round(seconds * NS))


@dataclass(frozen=True)
class Step:
    """What the injector does with one input sample.

    ``stamp`` (ns) and ``wrench`` are the sample to relay; ``stamp`` is None when it is dropped.
    ``commands`` are the stray commands due at this sample, to publish on the command topic after it.
    ``active`` are the faults acting on it, ``started`` / ``ended`` those that became active with it /
    were active on the sample before and are not any more; ``t`` is its time (s since the first sample).
    """

    t: float
    stamp: int | None
    wrench: np.ndarray
    commands: tuple[np.ndarray, ...]
    active: tuple[Fault, ...]
    started: tuple[Fault, ...]
    ended: tuple[Fault, ...]

    @property
    def dropped(self) -> bool:
        """True if the sample was not relayed (a dropout)."""
        return self.stamp is None


class FaultInjector:
    """Applies ``scenario`` to a wrench stream sample by sample (module docstring).

    ``command_length``: entries of a stray command whose fault gives no ``length`` (the length of the
    commands on the topic); a stray command that knows neither is not sent.
    """

    def __init__(self, scenario: Scenario, command_length: int | None = None):
        self.scenario = scenario
        self.command_length = command_length
        faults = scenario.faults
        self._onset = [_ns(f.onset) for f in faults]
        self._end = [None if math.isinf(f.end) else _ns(f.end) for f in faults]
        self.reset()

    def reset(self) -> None:
        """Forget the stream: the next sample is the first (time 0) and every fault is pending."""
        n = len(self.scenario.faults)
        self.origin: int | None = None
        self.last_stamp: int | None = None
        self._was_active = [False] * n
        self._single_done = [False] * n
        self._prev_in: list[tuple[int, np.ndarray] | None] = [None] * n  # what fault i saw last sample
        self._frozen: list[tuple[int, np.ndarray] | None] = [None] * n
        self._sent = [0] * n  # stray commands sent

    # ------------------------------------------------------------------ activity
    def _active(self, i: int, rel: int) -> bool:
        """Whether fault i acts on the sample at ``rel`` ns since the first sample."""
        if rel < self._onset[i]:
            return False
        if self.scenario.faults[i].duration == 0:
            return not self._single_done[i]
        end = self._end[i]
        return end is None or rel < end

    # ------------------------------------------------------------------ one sample
    def step(self, stamp: int, wrench) -> Step:
        """The :class:`Step` for the input sample stamped ``stamp`` (ns) reading ``wrench`` (6 values)."""
        stamp = int(stamp)
        if self.last_stamp is not None and stamp < self.last_stamp:
            self.reset()
        if self.origin is None:
            self.origin = stamp
        self.last_stamp = stamp
        rel = stamp - self.origin
        faults = self.scenario.faults
        active = [self._active(i, rel) for i in range(len(faults))]
        started = tuple(f for f, a, w in zip(faults, active, self._was_active) if a and not w)
        ended = tuple(f for f, a, w in zip(faults, active, self._was_active) if w and not a)
        out_stamp: int | None = stamp
        values = np.array(wrench, dtype=float).reshape(6)
        commands = []
        for i, fault in enumerate(faults):
            if fault.kind == "stray_command":
                commands += self._stray(i, fault, rel)
                continue
            if out_stamp is None or fault.kind == "kill_node":
                continue  # a dropped sample reaches no later fault
            seen = (out_stamp, values.copy())
            if active[i]:
                if self._frozen[i] is None:  # onset: what the sample before it read (or this one)
                    self._frozen[i] = self._prev_in[i] or seen
                out_stamp, values = self._apply(i, fault, rel, stamp, out_stamp, values)
            else:
                self._frozen[i] = None
            self._prev_in[i] = seen
        for i, fault in enumerate(faults):
            if active[i] and fault.duration == 0:
                self._single_done[i] = True
        self._was_active = active
        return Step(rel * 1e-9, out_stamp, values, tuple(commands),
                    tuple(f for f, a in zip(faults, active) if a), started, ended)

    def _apply(self, i: int, fault: Fault, rel: int, stamp: int, out_stamp: int,
               values: np.ndarray) -> tuple[int | None, np.ndarray]:
        axes = list(fault.axes)
        kind = fault.kind
        if kind in ("spike", "offset"):
            values[axes] += fault.size
        elif kind == "drift":
            values[axes] += fault.size * (rel - self._onset[i]) * 1e-9
        elif kind == "stuck":
            values[axes] = self._frozen[i][1][axes]
        elif kind == "nan":
            values[axes] = fault.value
        elif kind == "out_of_range":
            values[axes] = fault.size
        elif kind == "noise":
            rng = np.random.default_rng([self.scenario.seed, i, stamp % 2**64])  # a seed word is unsigned
            values[axes] += rng.normal(0.0, fault.size, len(axes))
        elif kind == "dropout":
            return None, values
        elif kind == "stale_stamp":
            out_stamp -= _ns(fault.size)
        elif kind == "duplicate_stamp":
            out_stamp = self._frozen[i][0]
        return out_stamp, values

    def _stray(self, i: int, fault: Fault, rel: int) -> list[np.ndarray]:
        """The stray commands of fault i due by ``rel`` and not sent yet: one at onset, then every 1/rate s
        before its end (those due after the last sample of the window go out with the next one)."""
        if rel < self._onset[i]:
            return []
        length = fault.length if fault.length is not None else self.command_length
        out = []
        while True:
            k = self._sent[i]
            due = self._onset[i] + _ns(k / fault.rate)
            if due > rel or (k > 0 and (fault.duration == 0 or (self._end[i] is not None and due >= self._end[i]))):
                break
            self._sent[i] += 1
            if length is None or fault.joint >= length:
                continue  # the command's length is not known yet: nothing a receiver could read
            command = np.zeros(length)
            command[fault.joint] = fault.size
            out.append(command)
        return out
