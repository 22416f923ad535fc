"""Typed configuration of the estimator (shared by the node, the offline command and the tests)."""
from __future__ import annotations

from dataclasses import dataclass, field

from ft_estimator.differentiation import FilterConfig
from ft_estimator.modes import MODES


@dataclass(frozen=True)
class EstimatorConfig:
    """How joint torques are estimated from the base wrench (see :mod:`ft_estimator.modes`).

    ``joints``: names of the joints to report (None = all, URDF order). ``stamp_tolerance`` (s): a
    joint state and a wrench pair when their stamps differ by at most this (keep it below half the
    sample period; the node's join holds :data:`basesense_ros.stamp_join.CAPACITY` messages per topic).
    ``use_measured_velocity``: in ``dynamic`` mode take the velocity from the input (joint_states
    velocity / CSV ``<joint>.velocity``) instead of the filter; the acceleration always comes from
    the filter. ``retare_after`` (s, 0 = never): tare once more on the first sample at least this long
    after the first one (ch. 2.2.3: the tare is the wrench at rest just before the motion; for a run
    that holds the arm at rest first, e.g. while the loops take up a payload).
    """

    mode: str = "static"
    remove_gravity: bool = False
    joints: tuple[str, ...] | None = None
    filter: FilterConfig = field(default_factory=FilterConfig)
    use_measured_velocity: bool = False
    stamp_tolerance: float = 0.001
    retare_after: float = 0.0

    def validate(self, joint_names: list[str]) -> None:
        """Raise ValueError with the reason if this configuration does not fit ``joint_names``."""
        if self.mode not in MODES:
            raise ValueError(f"mode '{self.mode}' is not one of {list(MODES)}")
        if self.joints is not None:
            unknown = [j for j in self.joints if j not in joint_names]
            if unknown:
                raise ValueError(f"unknown joints {unknown}: the robot's joints are {list(joint_names)}")
            if len(set(self.joints)) != len(self.joints):
                raise ValueError(f"joints lists a joint twice: {list(self.joints)}")
            if not self.joints:
                raise ValueError("joints is empty: name at least one joint (or None for all)")
        if not 0.0 <= self.stamp_tolerance <= 1.0:
            raise ValueError(f"stamp_tolerance must be in [0, 1] s, got {self.stamp_tolerance}")
        if not 0.0 <= self.retare_after < float("inf"):
            raise ValueError(f"retare_after must be a finite time >= 0 s (0 = never), got {self.retare_after}")
        self.filter.validate()
