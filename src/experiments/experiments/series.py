"""Time series out of a rosbag2 bag (MCAP or sqlite3), as numpy arrays, for metrics and plots.

``read(bag)`` returns one :class:`Series` per topic: the header stamps (s) when the message has a
header (else the receive time), and the numeric fields stacked per sample.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from basesense_io.bag import jazzy_typestore, messages, open_bag

TYPESTORE = jazzy_typestore()


@dataclass
class Series:
    """One topic of a bag: its type, the sample times (s, header stamps or receive time), the JointState joint names
    and the numeric fields stacked per sample (``series[name]``)."""

    topic: str
    msgtype: str
    time: np.ndarray = field(default_factory=lambda: np.zeros(0))  # s
    names: list[str] = field(default_factory=list)  # JointState joint names
    fields: dict[str, np.ndarray] = field(default_factory=dict)

    def __getitem__(self, name: str) -> np.ndarray:
        return self.fields[name]

    def column(self, name: str, joint: str) -> np.ndarray:
        """One joint's values of a JointState field."""
        return self.fields[name][:, self.names.index(joint)]

    def at(self, times: np.ndarray, name: str) -> np.ndarray:
        """Rows of field ``name`` whose stamps equal ``times`` (exact match on nanoseconds)."""
        index = {int(round(t * 1e9)): i for i, t in enumerate(self.time)}
        rows = [index.get(int(round(t * 1e9))) for t in times]
        missing = sum(r is None for r in rows)
        if missing:
            raise ValueError(f"{self.topic}: {missing} of {len(rows)} stamps have no sample")
        return self.fields[name][rows]


def _stamp(msg, received_ns: int) -> float:
    header = getattr(msg, "header", None)
    if header is None:
        return received_ns * 1e-9
    return header.stamp.sec + header.stamp.nanosec * 1e-9


def _values(msgtype: str, msg) -> dict[str, np.ndarray]:
    if msgtype == "sensor_msgs/msg/JointState":
        return {"position": np.asarray(msg.position, dtype=float), "velocity": np.asarray(msg.velocity, dtype=float),
                "effort": np.asarray(msg.effort, dtype=float)}
    if msgtype == "geometry_msgs/msg/WrenchStamped":
        f, m = msg.wrench.force, msg.wrench.torque
        return {"wrench": np.array([f.x, f.y, f.z, m.x, m.y, m.z])}
    if msgtype == "std_msgs/msg/Float64MultiArray":
        return {"data": np.asarray(msg.data, dtype=float)}
    if msgtype == "rosgraph_msgs/msg/Clock":
        return {"clock": np.array([msg.clock.sec + msg.clock.nanosec * 1e-9])}
    return {}


def read(bag: Path | str, topics: list[str] | None = None) -> dict[str, Series]:
    """Every (or the named) topic of ``bag`` as a Series; ValueError naming a topic that is absent."""
    out: dict[str, Series] = {}
    rows: dict[str, dict[str, list]] = {}
    with open_bag(bag) as reader:
        available = {c.topic: c for c in reader.connections}
        wanted = [t if t in available else "/" + t.lstrip("/") for t in topics] if topics is not None \
            else list(available)
        missing = [t for t in wanted if t not in available]
        if missing:
            raise ValueError(f"bag {bag} has no topic {missing}; it has {sorted(available)}")
        connections = [available[t] for t in wanted]
        for conn in connections:
            out[conn.topic] = Series(conn.topic, conn.msgtype)
            rows[conn.topic] = {"time": []}
        for conn, received, msg in messages(reader, connections, bag, TYPESTORE):
            series = out[conn.topic]
            if conn.msgtype == "sensor_msgs/msg/JointState" and not series.names:
                series.names = list(msg.name)
            rows[conn.topic]["time"].append(_stamp(msg, received))
            for key, value in _values(conn.msgtype, msg).items():
                rows[conn.topic].setdefault(key, []).append(value)
    for topic, cols in rows.items():
        series = out[topic]
        if topic.startswith("/"):
            out.setdefault(topic[1:], series)
        series.time = np.asarray(cols.pop("time"))
        order = np.argsort(series.time, kind="stable")
        series.time = series.time[order]
        for key, values in cols.items():
            series.fields[key] = np.asarray(values)[order]
    return out
