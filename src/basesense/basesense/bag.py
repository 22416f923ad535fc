"""``basesense bag info|reindex <bag>``: what a rosbag2 bag holds (like ``ros2 bag info``), and
recovering one whose recording was killed (like ``ros2 bag reindex``; :mod:`basesense_io.reindex`).

Reads the bag with the ``rosbags`` library (MCAP or sqlite3 storage) and prints files, size,
storage, duration, start and end, the message count, and per topic its type, count and
serialization format. :func:`read_bag_info` gives the same as a :class:`BagInfo`.
"""

from __future__ import annotations

import argparse
import datetime as _dt
import sys
from dataclasses import dataclass, field
from pathlib import Path


@dataclass
class TopicInfo:
    """One topic of a bag: name, message type, message count, serialization format."""
    name: str
    type: str
    count: int
    serialization_format: str = "cdr"


@dataclass
class BagInfo:
    """What ``basesense bag info`` shows of a bag: its files, size, storage, time span and topics."""
    path: Path
    storage: str
    files: list[str]
    size: int
    start_ns: int
    end_ns: int
    message_count: int
    ros_distro: str | None
    version: int
    topics: list[TopicInfo] = field(default_factory=list)

    @property
    def duration_ns(self) -> int:
        """Time from the first message to the last (ns); 0 for an empty bag."""
        return max(0, self.end_ns - self.start_ns) if self.message_count else 0

    def topic(self, name: str) -> TopicInfo:
        """The topic named ``name`` (KeyError if the bag has none)."""
        for t in self.topics:
            if t.name == name:
                return t
        raise KeyError(name)


def read_bag_info(path: Path | str) -> BagInfo:
    """Summary of the rosbag2 bag folder ``path``; :class:`basesense_io.InputError` if it is not a
    readable one (an unfinished recording is pointed to ``basesense bag reindex``)."""
    from basesense_io.bag import check_bag, open_bag

    path = Path(path)
    meta = check_bag(path)
    with open_bag(path) as reader:
        topics = [TopicInfo(c.topic, c.msgtype, c.msgcount, getattr(c.ext, "serialization_format", "cdr"))
                  for c in reader.connections]
        count = reader.message_count
        # rosbags' end_time is just after the last message; ros2 bag info shows the last one
        start, end = (reader.start_time, reader.end_time - 1) if count else (0, 0)
        files = list(meta.get("relative_file_paths", [path.name]))
        try:
            version = int(meta.get("version", 0))
        except (TypeError, ValueError):
            version = 0
        return BagInfo(
            path=path, storage=str(meta.get("storage_identifier", "")), files=files,
            size=sum(f.stat().st_size for f in path.iterdir() if f.is_file()),
            start_ns=start, end_ns=end, message_count=count,
            ros_distro=reader.ros_distro, version=version, topics=sorted(topics, key=lambda t: t.name))


def _size(n: int) -> str:
    for unit in ("B", "KiB", "MiB", "GiB"):
        if n < 1024 or unit == "GiB":
            return f"{n:.1f} {unit}" if unit != "B" else f"{n} B"
        n /= 1024
    return f"{n} B"


def _seconds(ns: int) -> str:
    sec, nsec = divmod(int(ns), 1_000_000_000)
    return f"{sec}.{nsec:09d}"


def _stamp(ns: int) -> str:
    t = _dt.datetime.fromtimestamp(ns / 1e9)
    return f"{t.strftime('%b %d %Y %H:%M:%S')}.{ns % 1_000_000_000:09d} ({_seconds(ns)})"


def format_bag_info(info: BagInfo) -> str:
    """``info`` in the layout of ``ros2 bag info``."""
    lines = [
        f"Files:             {info.files[0] if info.files else ''}",
        *[f"                   {f}" for f in info.files[1:]],
        f"Bag size:          {_size(info.size)}",
        f"Storage id:        {info.storage}",
        f"ROS Distro:        {info.ros_distro or 'unknown'}",
        f"Duration:          {_seconds(info.duration_ns)}s",
        f"Start:             {_stamp(info.start_ns) if info.message_count else '-'}",
        f"End:               {_stamp(info.end_ns) if info.message_count else '-'}",
        f"Messages:          {info.message_count}",
    ]
    label = "Topic information: "
    if not info.topics:
        lines.append(label)
    for i, t in enumerate(info.topics):
        lines.append(f"{label if i == 0 else ' ' * len(label)}Topic: {t.name} | Type: {t.type} | "
                     f"Count: {t.count} | Serialization Format: {t.serialization_format}")
    return "\n".join(lines)


def _info(args: argparse.Namespace) -> int:
    print(format_bag_info(read_bag_info(args.bag)))
    return 0


def _reindex(args: argparse.Namespace) -> int:
    from basesense_io.outputs import check_outputs
    from basesense_io.reindex import reindex

    source = Path(args.bag)
    output = Path(args.output) if args.output else source.with_name(source.name.rstrip("/") + "_reindexed")
    check_outputs({"--output": output}, [source])
    result = reindex(source, output)
    topics = ", ".join(f"{t}: {n}" for t, n in sorted(result.per_topic.items())) or "no topics"
    state = ("the file was complete" if result.complete else
             f"{result.bytes_lost} bytes at the end were cut off or unreadable ({result.stopped})")
    print(f"[bag reindex] recovered {result.messages} messages ({topics}) from {source} into {output}; "
          f"{state}; {source} is unchanged", file=sys.stderr)
    return 0


def add_parser(subparsers) -> None:
    """The ``bag`` command (info, reindex) on ``subparsers``."""
    parser = subparsers.add_parser("bag", help="inspect and recover rosbag2 bags (like ros2 bag info, reindex)",
                                   description=__doc__,
                                   formatter_class=argparse.RawDescriptionHelpFormatter)
    verbs = parser.add_subparsers(dest="verb", metavar="<verb>", required=True)
    p = verbs.add_parser("info", help="duration, start/end, message counts per topic, storage")
    p.add_argument("bag", help="bag folder")
    p.set_defaults(func=_info)
    p = verbs.add_parser(
        "reindex", help="recover an MCAP bag whose recording was killed: a new bag with metadata.yaml",
        description="Read every complete message of the bag's MCAP file(s) front to back (the mcap "
                    "library's stream reader, which needs no summary) and write them to a new bag with "
                    "a proper summary and metadata.yaml. The original bag is only read.")
    p.add_argument("bag", help="bag folder (or .mcap file) to recover")
    p.add_argument("--output", "-o", help="new bag folder to create (default: <bag>_reindexed)")
    p.set_defaults(func=_reindex)
