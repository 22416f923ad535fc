"""Message <-> numpy conversions shared by the basesense nodes (the only place they are written).

Wrenches are numpy arrays (Fx, Fy, Fz, Mx, My, Mz) in N and N·m; times are seconds of ROS time.
"""
from __future__ import annotations

from array import array

import numpy as np
from builtin_interfaces.msg import Time
from geometry_msgs.msg import WrenchStamped
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray, MultiArrayDimension

from basesense_ros.stamps import NS, to_ns


def to_time(seconds: float) -> Time:
    """The stamp of sim time ``seconds`` (whole nanoseconds, :func:`basesense_ros.stamps.to_ns`)."""
    ns = to_ns(seconds)
    return Time(sec=ns // NS, nanosec=ns % NS)


def time_from_ns(ns: int) -> Time:
    """A stamp from integer nanoseconds, exactly (no float rounding of large stamps)."""
    ns = int(ns)
    return Time(sec=ns // NS, nanosec=ns % NS)


def from_time(stamp: Time) -> float:
    """The stamp in seconds (float: use :func:`stamp_ns` where stamps are compared)."""
    return stamp.sec + stamp.nanosec * 1e-9


def stamp_ns(stamp: Time) -> int:
    """The stamp in integer nanoseconds (exact: stamps are compared and joined as these)."""
    return stamp.sec * NS + stamp.nanosec


def doubles(values) -> array:
    """``values`` as the array.array('d') a float64[] message field holds: assigned, it is taken as
    it is, where a list is checked element by element (the bits are the same; this is the fast path
    of every per-sample message)."""
    return array("d", np.ascontiguousarray(values, dtype=float).tobytes())


def set_stamp(stamp: Time, ns: int) -> None:
    """Set ``stamp`` (a message's own Time, reused from sample to sample) to integer nanoseconds."""
    stamp.sec, stamp.nanosec = divmod(int(ns), NS)


def joint_state(names, stamp: Time, position=(), velocity=(), effort=()) -> JointState:
    """A sensor_msgs/JointState of ``names`` (empty fields stay empty)."""
    msg = JointState()
    msg.header.stamp = stamp
    msg.name = list(names)
    msg.position = doubles(position)
    msg.velocity = doubles(velocity)
    msg.effort = doubles(effort)
    return msg


def wrench_stamped(wrench: np.ndarray, frame: str, stamp: Time) -> WrenchStamped:
    """A geometry_msgs/WrenchStamped of ``wrench`` (Fx, Fy, Fz, Mx, My, Mz) in ``frame``."""
    msg = WrenchStamped()
    msg.header.stamp = stamp
    msg.header.frame_id = frame
    f, m = msg.wrench.force, msg.wrench.torque
    f.x, f.y, f.z, m.x, m.y, m.z = (float(x) for x in wrench)
    return msg


def wrench_array(msg: WrenchStamped) -> np.ndarray:
    """(Fx, Fy, Fz, Mx, My, Mz) of ``msg`` [N, N·m]."""
    f, m = msg.wrench.force, msg.wrench.torque
    return np.array([f.x, f.y, f.z, m.x, m.y, m.z])


def multiarray(values, label: str = "joints") -> Float64MultiArray:
    """A one-dimensional std_msgs/Float64MultiArray of ``values``, its dimension labelled ``label``."""
    msg = Float64MultiArray()
    data = doubles(values)
    msg.layout.dim = [MultiArrayDimension(label=label, size=len(data), stride=len(data))]
    msg.data = data
    return msg


_SELECTIONS: dict[tuple, np.ndarray] = {}  # (msg names, wanted names) -> indices; a graph has a few


def select(msg: JointState, field: str, names: list[str]) -> np.ndarray:
    """``field`` ('position', 'velocity' or 'effort') of ``msg`` for ``names``, matched by name.

    Raises ValueError naming the missing joints or the short field. The name matching is done once
    per pair of name lists (every sample of a stream carries the same names).
    """
    key = (tuple(msg.name), tuple(names))
    indices = _SELECTIONS.get(key)
    if indices is None:
        index = {n: i for i, n in enumerate(msg.name)}
        missing = [n for n in names if n not in index]
        if missing:
            raise ValueError(f"joint_states lacks joints {missing} (it has {list(msg.name)})")
        indices = np.array([index[n] for n in names], dtype=np.intp)
        if len(_SELECTIONS) < 256:
            _SELECTIONS[key] = indices
    values = getattr(msg, field)
    if len(values) != len(msg.name):
        raise ValueError(f"joint_states.{field} has {len(values)} values for {len(msg.name)} names")
    return np.asarray(values, dtype=float)[indices]


def actuator_state(msg, now: float) -> tuple[str, float, str]:
    """(state, since s, reason) of an actuator's ``safety_state`` (diagnostic_msgs/DiagnosticStatus with
    values ``state`` and ``since``, as arm_sim and a hardware bridge publish it); ``since`` is ``now``
    when the message gives none readable."""
    values = {kv.key: kv.value for kv in msg.values}
    try:
        since = float(values.get("since", ""))
    except ValueError:
        since = now
    return values.get("state", ""), since, msg.message
