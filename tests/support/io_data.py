"""Small good inputs for the reading-layer and command tests: a samples CSV and an MCAP bag of an
arm at rest, written here (numbers not tuned to anything: the tests check the reading, not results)."""
from __future__ import annotations

from pathlib import Path

import numpy as np

WRENCH = ("force.x", "force.y", "force.z", "torque.x", "torque.y", "torque.z")
TESTARM_JOINTS = ["joint_1", "joint_2", "joint_3", "joint_4"]


def samples_csv(path: Path, joints=TESTARM_JOINTS, n: int = 5, extra: str = "") -> Path:
    """``n`` rows at 8 ms of the samples CSV convention; ``extra`` appended to the header (with a 0 per row)."""
    cols = ["time"] + [f"{j}.position" for j in joints] + list(WRENCH)
    rows = [",".join(cols) + ("," + extra if extra else "")]
    rng = np.random.default_rng(0)
    for k in range(n):
        values = [k * 0.008] + list(0.1 * rng.standard_normal(len(joints))) + [0.0, 0.0, -50.0, 0.1, 0.2, 0.0]
        rows.append(",".join(repr(float(v)) for v in values) + (",0" if extra else ""))
    path.write_text("\n".join(rows) + "\n")
    return path


def mcap_bag(path: Path, joints=TESTARM_JOINTS, n: int = 20, flush_every: int = 0, keep_open: bool = False):
    """A rosbag2 MCAP bag with ``n`` joint_states + base_wrench pairs (stamps 8 ms apart). With
    ``flush_every``, :func:`basesense_io.bag.flush_mcap_writer` after every that many pairs; with
    ``keep_open`` the writer is returned open (as a killed recorder leaves it: no summary, no
    metadata.yaml), else the bag is closed. Returns the writer."""
    from rosbags.rosbag2 import StoragePlugin, Writer
    from rosbags.typesys import Stores, get_typestore

    from basesense_io.bag import flush_mcap_writer

    store = get_typestore(Stores.ROS2_JAZZY)
    T = store.types
    writer = Writer(path, version=9, storage_plugin=StoragePlugin.MCAP)
    writer.open()
    cj = writer.add_connection("/joint_states", "sensor_msgs/msg/JointState", typestore=store)
    cw = writer.add_connection("/base_wrench", "geometry_msgs/msg/WrenchStamped", typestore=store)
    for k in range(n):
        ns = 1_000_000_000 + k * 8_000_000
        header = T["std_msgs/msg/Header"](stamp=T["builtin_interfaces/msg/Time"](sec=ns // 10**9, nanosec=ns % 10**9),
                                          frame_id="base_ft_sensor")
        js = T["sensor_msgs/msg/JointState"](header=header, name=list(joints), position=np.full(len(joints), 0.1),
                                             velocity=np.zeros(len(joints)), effort=np.zeros(0))
        V = T["geometry_msgs/msg/Vector3"]
        ws = T["geometry_msgs/msg/WrenchStamped"](header=header, wrench=T["geometry_msgs/msg/Wrench"](
            force=V(x=0.0, y=0.0, z=-50.0), torque=V(x=0.1, y=0.2, z=0.0)))
        writer.write(cj, ns, store.serialize_cdr(js, "sensor_msgs/msg/JointState"))
        writer.write(cw, ns, store.serialize_cdr(ws, "geometry_msgs/msg/WrenchStamped"))
        if flush_every and (k + 1) % flush_every == 0:
            assert flush_mcap_writer(writer)
    if not keep_open:
        writer.close()
    return writer


def killed_copy(bag: Path, writer, dest: Path) -> Path:
    """``dest``: the bag folder as a SIGKILL would leave it now, its MCAP file as written so far (what
    the writer handed to the operating system) and no metadata.yaml."""
    dest.mkdir()
    (mcap,) = bag.glob("*.mcap")
    (dest / mcap.name.replace(bag.name, dest.name)).write_bytes(mcap.read_bytes())
    return dest
