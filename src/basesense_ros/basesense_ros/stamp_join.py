"""Joining the messages of several named streams by stamp (pure: no ROS here).

One stream is the *sample* stream (the first name given): every message of it is one sample, and
the join releases each sample at most once, as a :class:`Joined` stamped with the sample's stamp,
carrying the message of every other stream whose stamp lies within ``tolerance_ns`` of it (the
closest one; the earlier on a tie). The ft_estimator joins ``base_wrench`` samples with
``joint_states``; the controllers join ``joint_states`` samples with their inputs (exact stamps,
``tolerance_ns`` = 0: the inputs carry the stamp of the sample they were computed from).

Contract (stamps are integer nanoseconds):

* **Required streams.** A sample is released *complete* once every required stream (all of them
  unless :meth:`StampJoin.require` says otherwise) has a message for it, whatever the arrival
  order. Streams not required are attached when a message for the sample is there, never waited for.
* **Order.** Samples come out in stamp order. When a later sample completes while earlier ones
  still wait, the earlier ones can never be released in order: they are dropped (counted as
  unpaired, their stamps listed in :attr:`Offer.lost`). Each stream is expected in stamp order (one
  publisher, reliable DDS, a bag read in order), but a message ahead of its sample may be followed by
  one for an earlier sample that is still waiting.
* **Used once.** A message joins at most one sample. Once a stream's message is taken, its earlier
  messages can never be taken and are dropped; once a sample is released, a message too old for every
  later sample (stamp + tolerance <= the released stamp) is dropped on arrival as *late* -- e.g. an
  input arriving after its sample was released without it.
* **Duplicates.** A message whose stamp equals one its stream still holds, the last one it gave, or
  the one it last contributed to a released sample is a duplicate: dropped, the first one kept.
* **Restart.** A message earlier than its stream's newest one and not later than the last released
  sample means that time went back (a simulator ~/reset, a bag replayed from the start): the join
  starts a new *run* -- every held message dropped, :attr:`Offer.restarted` set so that the caller
  restarts its filters, tare or controllers. The streams that have not gone back yet are still in
  the old run: their messages are dropped as *stale* until they too go back (a stamp not later than
  their newest one), whichever stream goes back first. Before anything is released a stamp going back
  is only a message arriving out of order.
* **Bounded.** Each stream holds at most ``capacity`` messages (:data:`CAPACITY`); beyond that the
  oldest is dropped (unpaired).
* **Timeout.** :meth:`StampJoin.expire` releases every sample that has waited ``timeout`` (in the
  caller's clock, given as ``now`` to :meth:`StampJoin.offer`) with what it has: an *incomplete*
  :class:`Joined` whose ``missing`` names the required streams it lacks.

Every drop is counted in :class:`Counters`; :meth:`StampJoin.offer` says why the offered message
was dropped, if it was.
"""
from __future__ import annotations

import bisect
from dataclasses import dataclass, field
from typing import Any, Iterable, Mapping, Sequence

#: Messages held per stream. Equal to the depth of the loop's reliable QoS
#: (:data:`basesense_ros.qos.LOOP_DEPTH`): DDS keeps at most that many samples of one topic for a
#: reader, so a stream that falls further behind another has lost samples anyway; a bag reader
#: sees the topics of one stamp within that many messages of each other.
CAPACITY = 1000

DUPLICATE, STALE, LATE = "duplicate", "stale", "late"


@dataclass(frozen=True)
class Joined:
    """One released sample: ``stamp`` (ns, the sample stream's), ``values`` (payload per stream; the
    sample stream's always, others when they had a message for it) and ``missing`` (the required
    streams it was released without: non-empty only after a timeout)."""

    stamp: int
    values: Mapping[str, Any]
    missing: tuple[str, ...] = ()

    @property
    def complete(self) -> bool:
        """True when every required stream took part."""
        return not self.missing


@dataclass(frozen=True)
class Offer:
    """What offering one message did: the samples it ``joined`` (in stamp order), why the message was
    ``dropped`` (a sentence, None if it was kept) and of which ``kind`` (:data:`DUPLICATE`,
    :data:`STALE`, :data:`LATE`), whether it ``restarted`` the join (time went back), and the stamps
    of the samples it made impossible to release (``lost``: superseded by a later complete sample,
    or pushed out of a full buffer)."""

    joined: list[Joined] = field(default_factory=list)
    dropped: str | None = None
    kind: str | None = None
    restarted: bool = False
    lost: tuple[int, ...] = ()


@dataclass
class Counters:
    """``joined`` samples released complete, ``incomplete`` ones released by a timeout, ``unpaired``
    messages per stream that left without joining (late, too old, superseded, buffer full),
    ``duplicates``, ``stale`` messages of a finished run and ``restarts`` (time went back)."""

    joined: int = 0
    incomplete: int = 0
    unpaired: dict[str, int] = field(default_factory=dict)
    duplicates: int = 0
    stale: int = 0
    restarts: int = 0


@dataclass
class _Stream:
    run: int = 0
    newest: int | None = None  # the latest stamp received in its run
    last: int | None = None  # the stamp of the last message received
    taken: int | None = None  # the stamp of its last message in a released sample
    stamps: list[int] = field(default_factory=list)  # held, sorted
    held: dict[int, tuple[Any, float]] = field(default_factory=dict)  # stamp -> (payload, arrival time)


class StampJoin:
    """Joins ``streams`` (the first is the sample stream) by stamp; see the module docstring."""

    def __init__(self, streams: Sequence[str], tolerance_ns: int = 0, capacity: int = CAPACITY):
        if len(streams) < 1 or len(set(streams)) != len(streams):
            raise ValueError(f"StampJoin needs distinct stream names, got {list(streams)}")
        if int(tolerance_ns) < 0 or int(capacity) < 1:
            raise ValueError(f"tolerance_ns must be >= 0 and capacity >= 1, got {tolerance_ns}, {capacity}")
        self.sample = streams[0]
        self.names = tuple(streams)
        self.tolerance_ns = int(tolerance_ns)
        self.capacity = int(capacity)
        self.required: frozenset[str] = frozenset(streams[1:])
        self.counters = Counters(unpaired={s: 0 for s in streams})
        self.run = 0
        self.released: int | None = None  # stamp of the last sample released in this run
        self._streams = {s: _Stream() for s in streams}

    # ------------------------------------------------------------ queries
    @property
    def waiting(self) -> int:
        """Samples held, waiting for their required streams."""
        return len(self._streams[self.sample].stamps)

    def oldest(self) -> int | None:
        """The stamp of the oldest sample held (waiting for its required streams), or None."""
        stamps = self._streams[self.sample].stamps
        return stamps[0] if stamps else None

    def holds(self, stream: str, stamp: int) -> bool:
        """True if ``stream`` holds a message stamped ``stamp``."""
        return stamp in self._streams[stream].held

    # ------------------------------------------------------------ changes
    def require(self, streams: Iterable[str]) -> list[Joined]:
        """Make ``streams`` (besides the sample stream) the required ones; returns the samples that are
        complete under the new requirement (released now)."""
        wanted = frozenset(streams) - {self.sample}
        unknown = wanted - set(self.names)
        if unknown:
            raise ValueError(f"unknown streams {sorted(unknown)}; the join has {list(self.names)}")
        if wanted == self.required:
            return []
        self.required = wanted
        out: list[Joined] = []
        lost: list[int] = []
        for stamp in list(self._streams[self.sample].stamps):
            if stamp in self._streams[self.sample].held and self._complete(stamp):
                out.append(self._release(stamp, lost))
        return out

    def offer(self, stream: str, stamp: int, payload: Any, now: float = 0.0) -> Offer:
        """Offer one message of ``stream`` stamped ``stamp`` (ns), received at ``now`` (the caller's
        clock, for :meth:`expire`); returns what it did (:class:`Offer`)."""
        s = self._streams[stream]
        stamp = int(stamp)
        restarted = False
        if s.newest is not None and s.run < self.run:  # this stream is still in a finished run
            if stamp <= s.newest:  # it went back too: it enters the next run
                s.run += 1
                s.newest = s.last = s.taken = None
            if s.run < self.run:
                s.newest = stamp if s.newest is None else max(s.newest, stamp)
                s.last = stamp
                self.counters.stale += 1
                return Offer(dropped=f"stale {stream} from before time went back ({stamp * 1e-9:.9f} s)",
                             kind=STALE)
        if s.newest is None:
            s.run = self.run
        if stamp in s.held or stamp == s.last or stamp == s.taken:
            self.counters.duplicates += 1
            return Offer(dropped=f"duplicate stamp {stamp * 1e-9:.9f} s on {stream}", kind=DUPLICATE)
        elif (s.newest is not None and stamp < s.newest and self.released is not None
              and stamp + self.tolerance_ns <= self.released):
            s.run += 1
            s.newest = s.taken = None
            restarted = True
            self._restart()
        elif self.released is not None and stamp + self.tolerance_ns <= self.released:
            s.last = stamp
            self.counters.unpaired[stream] += 1
            return Offer(dropped=f"late {stream} ({stamp * 1e-9:.9f} s): its sample was released at "
                                 f"{self.released * 1e-9:.9f} s", kind=LATE)
        s.last = stamp
        s.newest = stamp if s.newest is None else max(s.newest, stamp)
        bisect.insort(s.stamps, stamp)
        s.held[stamp] = (payload, now)
        lost: list[int] = []
        if len(s.stamps) > self.capacity:
            old = s.stamps.pop(0)
            del s.held[old]
            self.counters.unpaired[stream] += 1
            if stream == self.sample:
                lost.append(old)
        joined = [self._release(c, lost) for c in self._candidates(stream, stamp) if self._complete(c)]
        return Offer(joined=joined, restarted=restarted, lost=tuple(lost))

    def expire(self, now: float, timeout: float) -> list[Joined]:
        """Release, incomplete, every sample received at or before ``now - timeout`` (stamp order)."""
        samples = self._streams[self.sample]
        due = [t for t in samples.stamps if now - samples.held[t][1] >= timeout]
        lost: list[int] = []
        return [self._release(t, lost) for t in due if t in samples.held]

    # ------------------------------------------------------------ internals
    def _restart(self) -> None:
        self.run += 1
        self.released = None
        self.counters.restarts += 1
        for st in self._streams.values():
            st.stamps.clear()
            st.held.clear()

    def _candidates(self, stream: str, stamp: int) -> list[int]:
        """The held samples the message of ``stream`` at ``stamp`` may have completed."""
        if stream == self.sample:
            return [stamp] if stamp in self._streams[stream].held else []
        stamps = self._streams[self.sample].stamps
        lo = bisect.bisect_left(stamps, stamp - self.tolerance_ns)
        hi = bisect.bisect_right(stamps, stamp + self.tolerance_ns)
        return stamps[lo:hi]

    def _match(self, stream: str, stamp: int) -> int | None:
        """The stamp of ``stream``'s held message closest to ``stamp`` within the tolerance (the
        earlier on a tie), or None."""
        stamps = self._streams[stream].stamps
        tol = self.tolerance_ns
        k = bisect.bisect_left(stamps, stamp - tol)
        best = None
        while k < len(stamps) and stamps[k] <= stamp + tol:
            if best is None or abs(stamps[k] - stamp) < abs(best - stamp):
                best = stamps[k]
            k += 1
        return best

    def _complete(self, stamp: int) -> bool:
        return all(self._match(s, stamp) is not None for s in self.required)

    def _release(self, stamp: int, lost: list[int]) -> Joined:
        """Release the held sample at ``stamp`` with the messages it has; earlier samples are dropped."""
        samples = self._streams[self.sample]
        while samples.stamps and samples.stamps[0] < stamp:  # superseded: never released in order
            old = samples.stamps.pop(0)
            del samples.held[old]
            self.counters.unpaired[self.sample] += 1
            lost.append(old)
        samples.stamps.remove(stamp)
        values = {self.sample: samples.held.pop(stamp)[0]}
        samples.taken = stamp
        missing = []
        for name in self.names[1:]:
            t = self._match(name, stamp)
            if t is None:
                if name in self.required:
                    missing.append(name)
                continue
            st = self._streams[name]
            values[name] = st.held.pop(t)[0]
            st.stamps.remove(t)
            st.taken = t
            self._drop(name, lambda x, t=t: x < t)  # used in stamp order: never taken now
        self.released = stamp
        for name in self.names[1:]:
            self._drop(name, lambda x: x + self.tolerance_ns <= stamp)  # too old for every later sample
        if missing:
            self.counters.incomplete += 1
        else:
            self.counters.joined += 1
        return Joined(stamp, values, tuple(missing))

    def _drop(self, name: str, old) -> None:
        st = self._streams[name]
        while st.stamps and old(st.stamps[0]):
            del st.held[st.stamps.pop(0)]
            self.counters.unpaired[name] += 1
