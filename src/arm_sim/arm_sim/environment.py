"""The arm's environment: a stiff planar surface and a payload (thesis eq 3.1, chapter 2.5 III).

The surface is a spring-damper, F = K_env·d + b_env·ḋ along its normal while the contact point
penetrates it by d > 0 (it pushes, never pulls). It is fixed to the world, so its force reaches the
base sensor only through the arm.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass
class Surface:
    """A compliant plane the arm can touch (force-control experiments): spring K_env and damper b_env along its normal, thesis chapter 3."""
    point: np.ndarray  # a point of the plane, m, sensor frame
    normal: np.ndarray  # unit normal pointing out of the surface, towards the arm
    stiffness: float = 50e3  # K_env, N/m
    damping: float = 100.0  # b_env, N·s/m
    enabled: bool = False

    def __post_init__(self):
        self.point = np.asarray(self.point, dtype=float)
        n = np.asarray(self.normal, dtype=float)
        norm = np.linalg.norm(n)
        if norm == 0:
            raise ValueError("surface normal must be a nonzero vector")
        self.normal = n / norm
        if self.stiffness < 0 or self.damping < 0:
            raise ValueError(f"surface stiffness and damping must be >= 0, got {self.stiffness}, {self.damping}")

    def force(self, position: np.ndarray, velocity: np.ndarray) -> np.ndarray:
        """Force (N, sensor frame) the surface applies to a contact point at position, velocity."""
        if not self.enabled:
            return np.zeros(3)
        depth = float(np.dot(self.point - position, self.normal))
        if depth <= 0.0:
            return np.zeros(3)
        rate = -float(np.dot(velocity, self.normal))
        return max(0.0, self.stiffness * depth + self.damping * rate) * self.normal
