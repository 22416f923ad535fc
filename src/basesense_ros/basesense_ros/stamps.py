"""Sim time in seconds <-> ROS stamps in whole nanoseconds, pure (no ROS): the one rounding rule.

arm_sim stamps each sample with ``to_ns(time)``; the nodes compute times from those integers, and
the offline twin (experiments.twin) uses the same rule so that it computes what the nodes compute.
"""
from __future__ import annotations

NS = 1_000_000_000


def to_ns(seconds: float) -> int:
    """``seconds`` rounded to whole nanoseconds."""
    return int(round(seconds * NS))
