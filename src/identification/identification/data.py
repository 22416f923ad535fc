"""Samples for identification: the :class:`Dataset`, CSV files, rosbag2 bags, a :class:`SampleLog` for nodes.

Files are read through basesense_io (:mod:`basesense_io.samples`, :mod:`basesense_io.bag`): the checks
and the errors (:class:`basesense_io.InputError`) are those of every command. CSV convention (one row per sample, header line, unknown extra columns ignored):

- ``time``: s;
- per joint ``<joint>.position`` (rad), optionally ``<joint>.velocity`` (rad/s) and
  ``<joint>.effort`` (N·m);
- the wrench the arm exerts on the sensor, sensor frame: ``force.x force.y force.z`` (N)
  ``torque.x torque.y torque.z`` (N·m).

Bags: ``sensor_msgs/msg/JointState`` (default topic ``joint_states``) and
``geometry_msgs/msg/WrenchStamped`` (default ``base_wrench``), matched by header stamp; read with
rosbags (``Stores.ROS2_JAZZY``).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from basesense_io.bag import bag_folder, messages, open_bag, stamp_ns
from basesense_io.samples import WRENCH_COLUMNS, read_samples_csv


class DataError(ValueError):
    """Input data that cannot be used, with a message saying why."""


@dataclass
class Dataset:
    time: np.ndarray  # (N,) s
    joint_names: list[str]
    position: np.ndarray  # (N, n) rad
    wrench: np.ndarray  # (N, 6) the arm on the sensor, N and N·m
    velocity: np.ndarray | None = None  # (N, n) rad/s
    effort: np.ndarray | None = None  # (N, n) N·m
    source: str = "<memory>"
    extra: dict = field(default_factory=dict)

    def __post_init__(self):
        self.time = np.asarray(self.time, float).reshape(-1)
        N = self.time.size
        self.position = np.asarray(self.position, float).reshape(N, -1)
        self.wrench = np.asarray(self.wrench, float).reshape(N, 6)
        if self.position.shape[1] != len(self.joint_names):
            raise DataError(f"{self.position.shape[1]} position columns for joints {self.joint_names}")
        for name in ("velocity", "effort"):
            value = getattr(self, name)
            if value is not None:
                setattr(self, name, np.asarray(value, float).reshape(N, -1))

    def __len__(self) -> int:
        return self.time.size

    @property
    def span(self) -> tuple[float, float]:
        return (float(self.time[0]), float(self.time[-1])) if len(self) else (0.0, 0.0)

    def select(self, index) -> "Dataset":
        pick = lambda a: None if a is None else a[index]
        return Dataset(self.time[index], list(self.joint_names), self.position[index], self.wrench[index],
                       pick(self.velocity), pick(self.effort), self.source,
                       {k: v[index] for k, v in self.extra.items()})

    def reorder(self, joint_names: list[str]) -> "Dataset":
        """The dataset with its joint columns in ``joint_names`` order (missing joints: DataError)."""
        missing = [j for j in joint_names if j not in self.joint_names]
        if missing:
            raise DataError(f"{self.source} has no data for joints {missing} (it has {self.joint_names})")
        idx = [self.joint_names.index(j) for j in joint_names]
        pick = lambda a: None if a is None else a[:, idx]
        return Dataset(self.time, list(joint_names), self.position[:, idx], self.wrench,
                       pick(self.velocity), pick(self.effort), self.source, dict(self.extra))

    def summary(self) -> dict:
        t0, t1 = self.span
        return {"source": self.source, "samples": len(self), "time_span": [t0, t1], "duration": t1 - t0}


class SampleLog:
    """Collects samples one at a time (e.g. from a node's callbacks), then gives a :class:`Dataset`."""

    def __init__(self, joint_names: list[str]):
        self.joint_names = list(joint_names)
        self._t, self._q, self._w, self._v, self._e = [], [], [], [], []

    def add(self, time: float, position, wrench, velocity=None, effort=None) -> None:
        self._t.append(float(time))
        self._q.append(np.asarray(position, float))
        self._w.append(np.asarray(wrench, float))
        self._v.append(None if velocity is None else np.asarray(velocity, float))
        self._e.append(None if effort is None else np.asarray(effort, float))

    def __len__(self) -> int:
        return len(self._t)

    def dataset(self, source: str = "<recorder>") -> Dataset:
        if not self._t:
            raise DataError("no samples recorded")
        vel = np.array(self._v) if all(v is not None for v in self._v) else None
        eff = np.array(self._e) if all(e is not None for e in self._e) else None
        return Dataset(np.array(self._t), self.joint_names, np.array(self._q), np.array(self._w), vel, eff, source)


# ----------------------------------------------------------------------------------------- CSV
def read_csv(path: str | Path, joint_names: list[str], extra_columns=()) -> Dataset:
    """A samples CSV (:func:`basesense_io.samples.read_samples_csv`: the convention and its checks
    are shared with ``basesense estimate``); ``extra_columns`` kept in ``Dataset.extra`` when present."""
    cols = read_samples_csv(path, joint_names, extra_columns)
    return Dataset(cols.time, list(joint_names), cols.position, cols.wrench, cols.velocity, cols.effort,
                   str(path), dict(cols.extra))


def write_csv(path: str | Path, ds: Dataset, extra: dict[str, np.ndarray] | None = None) -> None:
    cols = ["time"] + [f"{j}.position" for j in ds.joint_names] + list(WRENCH_COLUMNS)
    parts = [ds.time[:, None], ds.position, ds.wrench]
    if ds.velocity is not None:
        cols += [f"{j}.velocity" for j in ds.joint_names]
        parts.append(ds.velocity)
    if ds.effort is not None:
        cols += [f"{j}.effort" for j in ds.joint_names]
        parts.append(ds.effort)
    for name, values in (extra or {}).items():
        cols.append(name)
        parts.append(np.asarray(values, float).reshape(len(ds), -1)[:, :1])
    from basesense_io.outputs import atomic_output

    with atomic_output(path, "w") as f:
        np.savetxt(f, np.hstack(parts), delimiter=",", header=",".join(cols), comments="", fmt="%.17g")


# ----------------------------------------------------------------------------------------- bags
def _typestore():
    from basesense_io.bag import jazzy_typestore

    return jazzy_typestore()


def _pick(connections, msgtype: str, topic: str | None, default: str, path) -> list:
    cands = [c for c in connections if c.msgtype == msgtype]
    if topic:
        want = topic if topic.startswith("/") else "/" + topic
        chosen = [c for c in cands if c.topic == want or c.topic == topic]
    else:
        chosen = [c for c in cands if c.topic.rstrip("/").split("/")[-1] == default
                  and "/sim/" not in c.topic + "/" and not c.topic.startswith("sim/")]
    if not chosen:
        have = sorted({f"{c.topic} ({c.msgtype})" for c in connections})
        raise DataError(f"bag {path} has no {msgtype} topic {topic or default!r}; topics: {have}")
    topics = sorted({c.topic for c in chosen})
    if len(topics) > 1:
        raise DataError(f"bag {path}: several {msgtype} topics {topics}; choose one with --*-topic")
    return chosen


def read_bag(path: str | Path, joint_names: list[str], joint_states_topic: str | None = None,
             wrench_topic: str | None = None) -> Dataset:
    """joint_states + base_wrench from a rosbag2 directory, matched by header stamp."""
    path = Path(path)
    store = _typestore()
    js: dict[int, tuple] = {}
    wr: dict[int, np.ndarray] = {}
    with open_bag(path) as reader:
        cjs = _pick(reader.connections, "sensor_msgs/msg/JointState", joint_states_topic, "joint_states", path)
        cwr = _pick(reader.connections, "geometry_msgs/msg/WrenchStamped", wrench_topic, "base_wrench", path)
        for conn, _, msg in messages(reader, cjs + cwr, path, store):
            stamp = stamp_ns(msg)
            if conn.msgtype.endswith("JointState"):
                index = {n: i for i, n in enumerate(msg.name)}
                missing = [j for j in joint_names if j not in index]
                if missing:
                    raise DataError(f"bag {path}: joint_states lacks joints {missing} (it has {list(msg.name)})")
                idx = [index[j] for j in joint_names]
                pos = np.asarray(msg.position, float)[idx]
                vel = np.asarray(msg.velocity, float)[idx] if len(msg.velocity) == len(msg.name) else None
                eff = np.asarray(msg.effort, float)[idx] if len(msg.effort) == len(msg.name) else None
                js[stamp] = (pos, vel, eff)
            else:
                f, m = msg.wrench.force, msg.wrench.torque
                wr[stamp] = np.array([f.x, f.y, f.z, m.x, m.y, m.z])
    if not js or not wr:
        raise DataError(f"bag {path}: {len(js)} joint_states and {len(wr)} base_wrench messages")
    stamps = sorted(set(js) & set(wr))
    if len(stamps) < 0.5 * min(len(js), len(wr)):
        # not stamped together: match each joint state to the nearest wrench in time
        wt = np.array(sorted(wr))
        stamps = []
        pairs = []
        for s in sorted(js):
            k = int(np.clip(np.searchsorted(wt, s), 1, len(wt) - 1))
            k = k if abs(wt[k] - s) < abs(wt[k - 1] - s) else k - 1
            pairs.append((s, int(wt[k])))
        period = np.median(np.diff(sorted(js))) if len(js) > 1 else 0
        pairs = [(a, b) for a, b in pairs if abs(a - b) <= 0.5 * period]
        if not pairs:
            raise DataError(f"bag {path}: joint_states and base_wrench stamps do not match")
        stamps = [a for a, _ in pairs]
        wr = {a: wr[b] for a, b in pairs}
    t = np.array(stamps, float) * 1e-9
    pos = np.array([js[s][0] for s in stamps])
    vel = np.array([js[s][1] for s in stamps]) if all(js[s][1] is not None for s in stamps) else None
    eff = np.array([js[s][2] for s in stamps]) if all(js[s][2] is not None for s in stamps) else None
    return Dataset(t, list(joint_names), pos, np.array([wr[s] for s in stamps]), vel, eff, str(path))


def write_bag(path: str | Path, ds: Dataset, joint_states_topic: str = "/joint_states",
              wrench_topic: str = "/base_wrench", frame: str = "base_ft_sensor") -> None:
    """A rosbag2 (sqlite3, version 8) bag of a dataset (tests and tools)."""
    from rosbags.rosbag2 import Writer

    store = _typestore()
    JointState = store.types["sensor_msgs/msg/JointState"]
    WrenchStamped = store.types["geometry_msgs/msg/WrenchStamped"]
    Header = store.types["std_msgs/msg/Header"]
    Time = store.types["builtin_interfaces/msg/Time"]
    Wrench = store.types["geometry_msgs/msg/Wrench"]
    Vector3 = store.types["geometry_msgs/msg/Vector3"]
    with Writer(Path(path), version=8) as writer:
        cj = writer.add_connection(joint_states_topic, JointState.__msgtype__, typestore=store)
        cw = writer.add_connection(wrench_topic, WrenchStamped.__msgtype__, typestore=store)
        for k in range(len(ds)):
            ns = int(round(ds.time[k] * 1e9))
            stamp = Time(sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000)
            vel = ds.velocity[k] if ds.velocity is not None else np.zeros(0)
            eff = ds.effort[k] if ds.effort is not None else np.zeros(0)
            msg = JointState(header=Header(stamp=stamp, frame_id=""), name=list(ds.joint_names),
                             position=np.asarray(ds.position[k], float), velocity=np.asarray(vel, float),
                             effort=np.asarray(eff, float))
            writer.write(cj, ns, store.serialize_cdr(msg, JointState.__msgtype__))
            w = ds.wrench[k]
            wmsg = WrenchStamped(header=Header(stamp=stamp, frame_id=frame),
                                 wrench=Wrench(force=Vector3(x=w[0], y=w[1], z=w[2]),
                                               torque=Vector3(x=w[3], y=w[4], z=w[5])))
            writer.write(cw, ns, store.serialize_cdr(wmsg, WrenchStamped.__msgtype__))


def read_input(path: str | Path, joint_names: list[str], joint_states_topic=None, wrench_topic=None) -> Dataset:
    """A CSV file or a rosbag2 directory (or .mcap/.db3 file inside one)."""
    path = Path(path)
    if path.is_dir() or path.suffix in (".mcap", ".db3"):
        return read_bag(bag_folder(path), joint_names, joint_states_topic, wrench_topic)
    return read_csv(path, joint_names)
