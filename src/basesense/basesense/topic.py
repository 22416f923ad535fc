"""``basesense topic list|echo|hz``: look at topics (like ``ros2 topic``).

The type of a topic comes from the graph (``get_topic_names_and_types``) unless ``--type
pkg/msg/Type`` is given, and is imported by name (``pkg.msg.Type``). The subscription's QoS is
adapted to the publishers' offers (reliable / transient-local only when every publisher offers
it), as ``ros2 topic echo`` and ``ros2 bag record`` do.

``echo`` prints each message as YAML followed by ``---``; ``hz`` prints the receive rate over a
sliding window once a second. Both fail with a clear message when the topic does not appear, or
no message arrives, within ``--timeout`` seconds.
"""

from __future__ import annotations

import argparse
import array
import importlib
import math
import sys
import time
from collections import deque
from typing import Any

import yaml

from .ros_env import CommandError, RosSession, add_ros_arguments, full_topic_name


# -- message types and contents ---------------------------------------------------------------
def import_message_type(type_name: str):
    """The Python class of ``pkg/msg/Type`` (``pkg/Type`` also accepted)."""
    parts = type_name.strip("/").split("/")
    if len(parts) == 2:
        parts = [parts[0], "msg", parts[1]]
    if len(parts) != 3 or not all(parts):
        raise CommandError(f"{type_name!r} is not a message type name like std_msgs/msg/Float64")
    package, kind, name = parts
    try:
        return getattr(importlib.import_module(f"{package}.{kind}"), name)
    except (ImportError, AttributeError):
        raise CommandError(f"cannot import message type {type_name!r}: is the Python package "
                           f"{package!r} installed in this environment?") from None


def type_name_of(msg_class) -> str:
    """``sensor_msgs.msg.JointState`` -> ``'sensor_msgs/msg/JointState'``."""
    package = msg_class.__module__.split(".")[0]
    return f"{package}/msg/{msg_class.__name__}"


def _plain(value: Any) -> Any:
    if hasattr(value, "get_fields_and_field_types"):
        return message_to_dict(value)
    if isinstance(value, (bytes, bytearray)):
        return value[0] if len(value) == 1 else list(value)
    if isinstance(value, array.array) or hasattr(value, "tolist"):
        return value.tolist()
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    return value


def message_to_dict(msg) -> dict[str, Any]:
    """A ROS message as nested dicts/lists of plain Python values, in field order."""
    return {name: _plain(getattr(msg, name)) for name in msg.get_fields_and_field_types()}


def select_field(data: Any, path: str | None) -> Any:
    """``data`` reduced to a dotted field path such as ``header.stamp`` or ``position``."""
    if not path:
        return data
    for part in path.split("."):
        if isinstance(data, dict) and part in data:
            data = data[part]
        elif isinstance(data, list) and part.isdigit() and int(part) < len(data):
            data = data[int(part)]
        else:
            raise CommandError(f"the message has no field {path!r}")
    return data


def format_message(msg, field: str | None = None) -> str:
    """YAML text of a message (or of one of its fields)."""
    data = select_field(message_to_dict(msg), field)
    return yaml.safe_dump(data, sort_keys=False, default_flow_style=False,
                          allow_unicode=True, width=100).rstrip("\n").removesuffix("\n...")


# -- graph helpers ---------------------------------------------------------------------------
def wait_for_topic(session: RosSession, topic: str, timeout: float) -> str:
    """The type of ``topic`` once it is in the graph; else a CommandError listing topics."""
    topic = full_topic_name(topic)
    if not session.spin_until(lambda: topic in session.topic_types(), timeout):
        topics = sorted(session.topic_types())
        raise CommandError(f"topic {topic!r} not found in ROS domain {session.domain_id} within "
                           f"{timeout:g} s; topics: {', '.join(topics) if topics else '(none)'}")
    types = session.topic_types()[topic]
    if len(types) > 1:
        print(f"warning: {topic} has several types {types}; using {types[0]}", file=sys.stderr)
    return types[0]


def adapted_qos(node, topic: str, depth: int = 10):
    """A subscription QoS compatible with every current publisher of ``topic``."""
    from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

    offers = [p.qos_profile for p in node.get_publishers_info_by_topic(topic)]
    reliable = bool(offers) and all(q.reliability == ReliabilityPolicy.RELIABLE for q in offers)
    latched = bool(offers) and all(q.durability == DurabilityPolicy.TRANSIENT_LOCAL
                                   for q in offers)
    return QoSProfile(
        history=HistoryPolicy.KEEP_LAST, depth=depth,
        reliability=ReliabilityPolicy.RELIABLE if reliable else ReliabilityPolicy.BEST_EFFORT,
        durability=DurabilityPolicy.TRANSIENT_LOCAL if latched else DurabilityPolicy.VOLATILE)


def _no_message(session: RosSession, topic: str, timeout: float) -> CommandError:
    publishers = session.node.get_publishers_info_by_topic(topic)
    who = ", ".join(sorted({f"{p.node_namespace.rstrip('/')}/{p.node_name}"
                            for p in publishers})) or "none"
    return CommandError(f"no message on {topic} within {timeout:g} s (publishers: {who})")


# -- commands ---------------------------------------------------------------------------------
def _list(args: argparse.Namespace) -> int:
    with RosSession("topic", args.domain_id) as session:
        session.settle(args.spin_time)
        for name, types in sorted(session.topic_types().items()):
            print(f"{name} [{', '.join(types)}]")
    return 0


def _echo(args: argparse.Namespace) -> int:
    topic = full_topic_name(args.topic)
    limit = 1 if args.once else args.count
    with RosSession("topic", args.domain_id) as session:
        type_name = args.type or wait_for_topic(session, topic, args.timeout)
        msg_class = import_message_type(type_name)
        inbox: deque = deque()
        session.node.create_subscription(msg_class, topic, lambda m: inbox.append(m),
                                         adapted_qos(session.node, topic, depth=100))
        printed, last = 0, time.monotonic()
        while limit is None or printed < limit:
            session.spin_once(0.05)
            while inbox and (limit is None or printed < limit):
                print(format_message(inbox.popleft(), args.field))
                print("---", flush=True)
                printed, last = printed + 1, time.monotonic()
            if time.monotonic() - last > args.timeout:
                raise _no_message(session, topic, args.timeout)
    return 0


class RateWindow:
    """Receive times over a sliding window; ``ros2 topic hz``-style statistics."""

    def __init__(self, size: int = 10000):
        self.times: deque[float] = deque(maxlen=size + 1)

    def add(self, t: float) -> None:
        """A message arrived at ``t`` (s)."""
        self.times.append(t)

    def stats(self) -> dict[str, float] | None:
        """Average rate and min/max/std of the gaps between arrivals, as ``ros2 topic hz`` prints them; None
        before two arrivals."""
        if len(self.times) < 2:
            return None
        t = list(self.times)
        gaps = [b - a for a, b in zip(t, t[1:])]
        mean = sum(gaps) / len(gaps)
        std = math.sqrt(sum((g - mean) ** 2 for g in gaps) / len(gaps))
        return {"rate": 1.0 / mean if mean > 0 else math.inf, "min": min(gaps), "max": max(gaps),
                "std": std, "window": len(gaps)}


def _hz(args: argparse.Namespace) -> int:
    topic = full_topic_name(args.topic)
    with RosSession("topic", args.domain_id) as session:
        type_name = args.type or wait_for_topic(session, topic, args.timeout)
        msg_class = import_message_type(type_name)
        window = RateWindow(args.window)
        session.node.create_subscription(msg_class, topic, lambda _m: window.add(time.monotonic()),
                                         adapted_qos(session.node, topic, depth=100), raw=True)
        start = last_report = time.monotonic()
        while args.duration is None or time.monotonic() - start < args.duration:
            session.spin_once(0.02)
            now = time.monotonic()
            latest = window.times[-1] if window.times else start
            if now - latest > args.timeout:
                raise _no_message(session, topic, args.timeout)
            if now - last_report >= 1.0:
                last_report = now
                s = window.stats()
                if s:
                    print(f"average rate: {s['rate']:.3f}\n\tmin: {s['min']:.3f}s max: "
                          f"{s['max']:.3f}s std dev: {s['std']:.5f}s window: {s['window']}",
                          flush=True)
    return 0


def add_parser(subparsers) -> None:
    """The ``topic`` command (list, echo, hz) on ``subparsers``."""
    parser = subparsers.add_parser(
        "topic", help="list topics, echo messages, measure rates (like ros2 topic)",
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    verbs = parser.add_subparsers(dest="verb", metavar="<verb>", required=True)

    p = verbs.add_parser("list", help="topics in the graph, with their types")
    p.add_argument("--domain-id", type=int, default=None,
                   help="ROS domain id (default: $ROS_DOMAIN_ID, else 0)")
    p.add_argument("--spin-time", type=float, default=3.0,
                   help="at most this many seconds to let discovery settle (default 3)")
    p.set_defaults(func=_list)

    for name, func, help_text in (("echo", _echo, "print the messages on a topic as YAML"),
                                  ("hz", _hz, "print the rate of a topic")):
        p = verbs.add_parser(name, help=help_text)
        p.add_argument("topic", help="topic name, e.g. /joint_states")
        p.add_argument("--type", help="message type pkg/msg/Type (default: from the graph)")
        add_ros_arguments(p, timeout=10.0, timeout_help="seconds to wait for the topic to appear "
                          "and for each message")
        p.set_defaults(func=func)
        if name == "echo":
            p.add_argument("--once", action="store_true", help="print one message and exit")
            p.add_argument("--count", type=int, default=None, help="exit after N messages")
            p.add_argument("--field", help="print only this (dotted) field, e.g. header.stamp")
        else:
            p.add_argument("--window", type=int, default=10000,
                           help="number of intervals to average over (default 10000)")
            p.add_argument("--duration", type=float, default=None,
                           help="stop after this many seconds (default: until Ctrl-C)")
