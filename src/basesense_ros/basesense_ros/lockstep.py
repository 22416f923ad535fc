"""Lockstep answering: the contract a controller node keeps with the sample stream (pure: no ROS here).

arm_sim in lockstep advances one control period per command it receives, so a controller must
answer every ``joint_states`` sample exactly once, and never twice for one stamp, or the loop
deadlocks or runs ahead. :class:`Lockstep` is that contract, shared by joint_controller and
force_controller, over a :class:`~basesense_ros.stamp_join.StampJoin` with exact stamps (every
input carries the stamp of the sample it belongs to):

* A sample is answered when it arrives if it needs no input (:meth:`Lockstep.require`), otherwise
  once every needed input with its stamp has arrived too, in any order.
* A repeated sample (a stamp already answered or waiting) is dropped; :attr:`Step.warning` says so,
  for the node to log and count. An input for a sample already answered (a repeat, or one that came
  after its sample's timeout) is ignored silently.
* Safety net: a sample still missing inputs ``timeout`` s after it arrived is answered by
  :meth:`Lockstep.expire` with what it has (:attr:`Answer.missing` names the rest); the node decides
  what stands in for them (the torque integral held, the last inputs used). A late input is then
  ignored. This unblocks the loop when an input was lost -- typically the first sample, published
  before the estimator's subscriptions had matched.
* Time going back (arm_sim ~/reset) on the sample stream or an input restarts the answering
  (:attr:`Step.restarted`): the node restarts its controllers; the messages of the finished run
  still in flight are dropped.
* A sample that can no longer be answered in order (a later one got all its inputs first, or more
  than :data:`~basesense_ros.stamp_join.CAPACITY` wait) is never answered: :attr:`Step.lost`.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Iterable, Mapping, Sequence

from basesense_ros.stamp_join import DUPLICATE, Joined, StampJoin

SAMPLE = "joint_states"


@dataclass(frozen=True)
class Answer:
    """A sample to answer: ``stamp`` (ns), its ``sample`` payload, the ``inputs`` it has (payload per
    input stream), the needed inputs it is ``missing`` (after a timeout) and the payload of the
    ``previous`` sample received in this run (None for the first: a backward difference starts at rest)."""

    stamp: int
    sample: Any
    inputs: Mapping[str, Any]
    missing: tuple[str, ...] = ()
    previous: Any = None


@dataclass(frozen=True)
class Step:
    """What one message did: the samples to ``answer`` now (stamp order), a ``warning`` for the node
    when a sample was dropped (repeated or from a finished run), whether time went back
    (``restarted``: restart the controllers before answering) and the stamps ``lost`` (never answered)."""

    answers: list[Answer] = field(default_factory=list)
    warning: str | None = None
    restarted: bool = False
    lost: tuple[int, ...] = ()


class Lockstep:
    """One answer per sample of ``sample`` once its needed ``inputs`` are in; see the module docstring."""

    def __init__(self, inputs: Sequence[str], sample: str = SAMPLE):
        self.join = StampJoin((sample, *inputs), tolerance_ns=0)
        self.sample = sample
        self.answered = 0
        self.timeouts = 0
        self.lost = 0
        self._previous: Any = None
        self._before: dict[int, Any] = {}  # stamp of a waiting sample -> the sample received before it

    @property
    def waiting(self) -> int:
        """Samples received and not answered yet."""
        return self.join.waiting

    @property
    def oldest_waiting(self) -> int | None:
        """The stamp (ns) of the oldest sample received and not answered yet, or None."""
        return self.join.oldest()

    def require(self, inputs: Iterable[str]) -> list[Answer]:
        """Make ``inputs`` the ones a sample waits for; returns the samples this completes."""
        return self._answers(self.join.require(inputs))

    def offer(self, stream: str, stamp: int, payload: Any, now: float) -> Step:
        """Offer one message (``now``: the wall clock, seconds, for the timeout)."""
        previous = self._previous
        res = self.join.offer(stream, stamp, payload, now)
        if res.restarted:
            self._previous = previous = None
            self._before.clear()
        for s in res.lost:
            self._before.pop(s, None)
        self.lost += len(res.lost)
        warning = None
        if stream == self.sample:
            if res.dropped is None:
                self._before[int(stamp)] = previous
                self._previous = payload
            else:
                t = int(stamp) * 1e-9
                warning = (f"dropped a repeated {self.sample} sample at {t:.6f} s (already answered or waiting "
                           "for its inputs)" if res.kind == DUPLICATE else f"dropped {self.sample} at {t:.6f} s: "
                           f"{res.dropped}")
        return Step(self._answers(res.joined), warning, res.restarted, res.lost)

    def expire(self, now: float, timeout: float) -> list[Answer]:
        """The samples waiting ``timeout`` s or more at ``now``, answered without their missing inputs
        (none when ``timeout`` <= 0: wait for ever)."""
        if timeout <= 0:
            return []
        answers = self._answers(self.join.expire(now, timeout))
        self.timeouts += len(answers)
        return answers

    def _answers(self, joined: list[Joined]) -> list[Answer]:
        out = []
        for j in joined:
            inputs = {k: v for k, v in j.values.items() if k != self.sample}
            out.append(Answer(j.stamp, j.values[self.sample], inputs, j.missing, self._before.pop(j.stamp, None)))
        for s in [s for s in self._before if out and s < out[-1].stamp]:  # superseded by the answers
            del self._before[s]
        self.answered += len(out)
        return out
