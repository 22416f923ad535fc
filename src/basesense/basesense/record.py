"""``basesense record -o <bag> (<topic>... | --all)``: record topics to a rosbag2 bag.

Like ``ros2 bag record``: each topic is subscribed generically (``raw=True``: the serialized CDR
bytes are written as received, never re-serialized) with a QoS adapted to its publishers, and
written with the ``rosbags`` library as a rosbag2 version-9 bag (MCAP by default, ``--storage
sqlite3`` on request) that ``ros2 bag info`` / ``ros2 bag play`` read: full type names
(``sensor_msgs/msg/JointState``), message definitions and RIHS01 type hashes (from the rosbags
Jazzy typestore, else the ``.msg`` files installed with the package), and the publishers'
``offered_qos_profiles``. Timestamps are receive times (ns since the epoch).

``--all`` records every topic that has a publisher and keeps discovering new ones. Named topics
are subscribed as soon as they have a publisher. SIGINT (Ctrl-C), SIGTERM or ``--duration``
(counted from the first subscription, so discovery time does not shorten the recording) stop the
recording; the bag is then closed with every received message in it. A recorder killed without a
chance to close (SIGKILL, power loss) leaves an MCAP file without summary and no metadata.yaml:
every 0.25 s (:data:`basesense_io.bag.FLUSH_PERIOD`) the messages received since the last time are
written out as a closed MCAP chunk, so such a kill loses at most the last 0.25 s of messages, and
``basesense bag reindex <bag>`` recovers the rest into a new, complete bag.
"""

from __future__ import annotations

import argparse
import datetime as _dt
import os
import re
import signal
import sys
import threading
import time
from collections.abc import Callable, Iterable
from pathlib import Path

from .ros_env import CommandError, RosSession, full_topic_name

STORAGE_CHOICES = ("mcap", "sqlite3")
DISCOVERY_PERIOD = 0.5
PRIMITIVE_TYPES = {"bool", "byte", "char", "float32", "float64", "int8", "uint8", "int16",
                   "uint16", "int32", "uint32", "int64", "uint64", "string", "wstring"}


def default_bag_name() -> str:
    """``rosbag2_<date>-<time>``, the default bag name of ``ros2 bag record``."""
    return _dt.datetime.now().strftime("rosbag2_%Y_%m_%d-%H_%M_%S")


def check_new_bag_path(path: Path | str) -> Path:
    """``path`` as a Path if nothing is there yet (a recording never overwrites), else CommandError."""
    path = Path(path)
    if path.exists():
        raise CommandError(f"bag path {str(path)!r} already exists; choose another -o/--output "
                           "or remove it")
    return path


# -- message definitions ------------------------------------------------------------------------
class MessageDefinitions:
    """Message definition text and RIHS01 hash for a type name, as rosbag2 stores them.

    Types come from the rosbags ``ROS2_JAZZY`` typestore; a type it does not know is read from
    ``<prefix>/share/<pkg>/msg/<Type>.msg`` (ament prefixes, then this Python's prefix).
    """

    def __init__(self, search_prefixes: Iterable[Path | str] | None = None):
        from rosbags.typesys import Stores, get_typestore

        self.store = get_typestore(Stores.ROS2_JAZZY)
        if search_prefixes is None:
            ament = [p for p in os.environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep) if p]
            search_prefixes = [*ament, sys.prefix]
        self.prefixes = [Path(p) for p in search_prefixes]

    def get(self, type_name: str) -> tuple[str, str]:
        """``(msgdef, rihs01)``; :class:`CommandError` if no definition can be found."""
        if type_name not in self.store.fielddefs:
            self._register(type_name, set())
        msgdef, _ = self.store.generate_msgdef(type_name, ros_version=2)
        return msgdef, self.store.hash_rihs01(type_name)

    def _msg_file(self, type_name: str) -> Path:
        package, _, name = type_name.split("/")
        for prefix in self.prefixes:
            path = prefix / "share" / package / "msg" / f"{name}.msg"
            if path.is_file():
                return path
        raise CommandError(f"no definition for message type {type_name}: not in the rosbags "
                           f"typestore, and no share/{package}/msg/{name}.msg under "
                           f"{', '.join(map(str, self.prefixes))}")

    def _register(self, type_name: str, visiting: set[str]) -> None:
        from rosbags.typesys import get_types_from_msg

        if type_name in self.store.fielddefs or type_name in visiting:
            return
        visiting.add(type_name)
        text = self._msg_file(type_name).read_text()
        for dep in self.dependencies(text, type_name.split("/")[0]):
            self._register(dep, visiting)
        self.store.register(get_types_from_msg(text, type_name))

    @staticmethod
    def dependencies(text: str, package: str) -> list[str]:
        """Message types a ``.msg`` text refers to, as ``pkg/msg/Type``."""
        deps = []
        for line in text.splitlines():
            line = line.split("#", 1)[0].strip()
            if not line or line.startswith("---"):
                continue
            base = re.sub(r"(<=\d+)?(\[[^\]]*\])?$", "", line.split()[0])
            base = re.sub(r"<=\d+$", "", base)
            if base in PRIMITIVE_TYPES:
                continue
            if base == "Header":
                deps.append("std_msgs/msg/Header")
            elif "/" in base:
                pkg, name = base.split("/")[0], base.split("/")[-1]
                deps.append(f"{pkg}/msg/{name}")
            else:
                deps.append(f"{package}/msg/{base}")
        return deps


def rosbags_qos(profile):
    """An rclpy QoSProfile (e.g. a publisher's offer) as a rosbags ``Qos``."""
    from rosbags.interfaces import (Qos, QosDurability, QosHistory, QosLiveliness,
                                    QosReliability, QosTime)

    def span(duration) -> QosTime:
        ns = int(duration.nanoseconds)
        return QosTime(ns // 1_000_000_000, ns % 1_000_000_000)

    def enum(kind, value):
        try:
            return kind(int(value))
        except ValueError:
            return kind.UNKNOWN

    return Qos(history=enum(QosHistory, profile.history), depth=int(profile.depth),
               reliability=enum(QosReliability, profile.reliability),
               durability=enum(QosDurability, profile.durability),
               deadline=span(profile.deadline), lifespan=span(profile.lifespan),
               liveliness=enum(QosLiveliness, profile.liveliness),
               liveliness_lease_duration=span(profile.liveliness_lease_duration),
               avoid_ros_namespace_conventions=bool(profile.avoid_ros_namespace_conventions))


# -- the recorder -------------------------------------------------------------------------------
class Recorder:
    """Records topics of the graph ``session`` sees into a new rosbag2 bag.

    Args:
        path: the bag folder to create (must not exist).
        topics: topic names to record, or None for every topic (kept discovering).
        storage: ``"mcap"`` or ``"sqlite3"``.
        session: an open :class:`~basesense.ros_env.RosSession`.
        log: where progress lines go.

    Call :meth:`open`, then :meth:`discover` now and then while spinning the session, then
    :meth:`close` (always: it writes the index and ``metadata.yaml``).
    """

    def __init__(self, path: Path | str, topics: Iterable[str] | None, *, storage: str = "mcap",
                 session: RosSession, log: Callable[[str], None] | None = None, depth: int = 1000):
        if storage not in STORAGE_CHOICES:
            raise CommandError(f"storage {storage!r} unknown; choose one of "
                               f"{', '.join(STORAGE_CHOICES)}")
        self.path = check_new_bag_path(path)
        self.topics = None if topics is None else [full_topic_name(t) for t in topics]
        self.storage = storage
        self.session = session
        self.depth = int(depth)  # reader history per topic: how far the bag may fall behind DDS
        self.log = log or (lambda text: print(text, file=sys.stderr, flush=True))
        self.definitions = MessageDefinitions()
        self.writer = None
        self.connections: dict[str, object] = {}
        self.counts: dict[str, int] = {}
        self._subscriptions = []
        self._skipped: set[str] = set()
        self._last_flush = time.monotonic()

    @property
    def message_count(self) -> int:
        """Messages written so far, all topics."""
        return sum(self.counts.values())

    @property
    def waiting_for(self) -> list[str]:
        """Named topics not subscribed yet (always [] with --all)."""
        return [t for t in (self.topics or []) if t not in self.connections]

    def open(self) -> None:
        """Create the bag's writer (MCAP or SQLite 3) at the new path."""
        from rosbags.rosbag2 import StoragePlugin, Writer
        from rosbags.rosbag2.errors import WriterError

        plugin = StoragePlugin.MCAP if self.storage == "mcap" else StoragePlugin.SQLITE3
        try:
            self.writer = Writer(self.path, version=9, storage_plugin=plugin)
            self.writer.open()
        except WriterError as exc:
            raise CommandError(f"cannot create bag {str(self.path)!r}: {exc}") from None

    def discover(self) -> list[str]:
        """Subscribe to the wanted topics that now have a publisher; returns those added."""
        added = []
        for topic, types in sorted(self.session.topic_types().items()):
            if topic in self.connections or topic in self._skipped:
                continue
            if self.topics is not None and topic not in self.topics:
                continue
            own = self.session.node.get_name()
            publishers = [p for p in self.session.node.get_publishers_info_by_topic(topic)
                          if p.node_name != own]
            if not publishers:
                continue
            if self._subscribe(topic, types[0], publishers):
                added.append(topic)
        return added

    def _subscribe(self, topic: str, type_name: str, publishers) -> bool:
        from .topic import adapted_qos, import_message_type

        try:
            msg_class = import_message_type(type_name)
            msgdef, rihs01 = self.definitions.get(type_name)
        except CommandError as exc:
            self.log(f"[record] skipping {topic}: {exc}")
            self._skipped.add(topic)
            return False
        connection = self.writer.add_connection(
            topic, type_name, msgdef=msgdef, rihs01=rihs01, serialization_format="cdr",
            offered_qos_profiles=[rosbags_qos(p.qos_profile) for p in publishers])
        self.connections[topic] = connection
        self.counts[topic] = 0

        def on_message(data: bytes, info) -> None:
            stamp = info.get("received_timestamp") if isinstance(info, dict) else None
            self.writer.write(connection, int(stamp) if stamp else time.time_ns(), data)
            self.counts[topic] += 1
            self.flush_if_due()

        self._subscriptions.append(self.session.node.create_subscription(
            msg_class, topic, on_message, adapted_qos(self.session.node, topic, depth=self.depth),
            raw=True))
        self.log(f"[record] subscribed to {topic} [{type_name}]")
        return True

    def flush_if_due(self) -> None:
        """Every :data:`basesense_io.bag.FLUSH_PERIOD` s, the messages written since the last time go to
        the file as a closed MCAP chunk (:func:`basesense_io.bag.flush_mcap_writer`): a SIGKILL loses at
        most the messages of that period, ``basesense bag reindex`` recovers the rest."""
        from basesense_io.bag import FLUSH_PERIOD, flush_mcap_writer

        now = time.monotonic()
        if self.writer is not None and now - self._last_flush >= FLUSH_PERIOD:
            self._last_flush = now
            flush_mcap_writer(self.writer)

    def drain(self, seconds: float = 0.3) -> None:
        """Let messages already received by DDS reach the bag."""
        self.session.spin_for(seconds)

    def close(self) -> None:
        """Stop subscribing and close the bag with its metadata (a bag then reads without reindex)."""
        if self.writer is not None:
            for sub in self._subscriptions:
                self.session.node.destroy_subscription(sub)
            self._subscriptions.clear()
            writer, self.writer = self.writer, None
            writer.close()


def record(args: argparse.Namespace) -> int:
    """Record the topics of ``args`` into a new bag until SIGINT/SIGTERM; the exit status."""
    if not args.all and not args.topics:
        raise CommandError("name the topics to record, or give --all")
    path = check_new_bag_path(args.output or default_bag_name())
    stop = threading.Event()
    received: list[int] = []

    def on_signal(signum, _frame):
        received.append(signum)
        stop.set()

    previous = {s: signal.signal(s, on_signal) for s in (signal.SIGINT, signal.SIGTERM)}
    try:
        with RosSession("record", args.domain_id) as session:
            recorder = Recorder(path, None if args.all else args.topics, storage=args.storage,
                                session=session)
            recorder.open()
            print(f"[record] recording to {path} ({args.storage}) on ROS domain "
                  f"{session.domain_id}: {'all topics' if args.all else ' '.join(args.topics)}",
                  file=sys.stderr, flush=True)
            try:
                opened = time.monotonic()
                started = None  # the first subscription: --duration counts from there
                next_discovery = opened
                while not stop.is_set():
                    now = time.monotonic()
                    if started is not None and args.duration is not None \
                            and now - started >= args.duration:
                        break
                    if now >= next_discovery and (args.all or recorder.waiting_for):
                        if recorder.discover() and started is None:
                            started = time.monotonic()
                        next_discovery = now + DISCOVERY_PERIOD
                    if started is None and args.timeout and now - opened > args.timeout:
                        raise CommandError(
                            f"no publisher on {'any topic' if args.all else ' '.join(args.topics)}"
                            f" within {args.timeout:g} s (ROS domain {session.domain_id}); "
                            f"the empty bag {path} was closed")
                    session.spin_once(0.05)
                    recorder.flush_if_due()
                recorder.drain()
            finally:
                recorder.close()
    finally:
        for s, handler in previous.items():
            signal.signal(s, handler)
    why = f"{signal.Signals(received[0]).name} received" if received else "duration reached"
    counts = ", ".join(f"{t}: {n}" for t, n in recorder.counts.items()) or "no topics"
    print(f"[record] {why}; wrote {recorder.message_count} messages to {path} ({counts})",
          file=sys.stderr, flush=True)
    if recorder.waiting_for:
        print(f"[record] warning: never saw a publisher on {', '.join(recorder.waiting_for)}",
              file=sys.stderr)
    return 0


def add_parser(subparsers) -> None:
    """The ``record`` command on ``subparsers``."""
    parser = subparsers.add_parser(
        "record", help="record topics to a rosbag2 bag (like ros2 bag record)",
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("topics", nargs="*", help="topics to record")
    parser.add_argument("--all", "-a", action="store_true",
                        help="record every topic, including ones that appear later")
    parser.add_argument("--output", "-o", help="bag folder to create (default rosbag2_<stamp>)")
    parser.add_argument("--storage", "-s", choices=STORAGE_CHOICES, default="mcap",
                        help="storage format (default mcap)")
    parser.add_argument("--duration", "-d", type=float, default=None,
                        help="stop this many seconds after the first topic is subscribed "
                             "(default: run until Ctrl-C)")
    parser.add_argument("--timeout", type=float, default=60.0,
                        help="fail if no wanted topic has a publisher within this many seconds "
                             "(default 60; 0 waits forever)")
    parser.add_argument("--domain-id", type=int, default=None,
                        help="ROS domain id (default: $ROS_DOMAIN_ID, else 0)")
    parser.set_defaults(func=record)
