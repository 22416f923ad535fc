"""Joint friction models (thesis chapter 2.3, eq 2.12).

Each model gives the friction *magnitude* F(|v|) >= 0 at joint speed |v| (rad/s) and its static value
F(0). The simulator applies it with true stiction: a joint at rest stays at rest until the torque
needed to hold it exceeds F(0), and while it slides friction opposes the motion with magnitude F(|v|).
Friction acts between the two links of the joint, so the base sensor never sees it (chapter 2.2.2).
"""
from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class LorentzianFriction:
    """Armstrong's Lorentzian model, thesis eq 2.12 (defaults are the thesis' PUMA values, N·m, rad/s):

    F(v) = coulomb + viscous·v + stribeck1 / (1 + (v/v1)²) + stribeck2 / (1 + (v/v2)²)
    """

    coulomb: float = 5.05
    viscous: float = 4.94
    stribeck1: float = 1.30
    v1: float = 0.0058
    stribeck2: float = 0.466
    v2: float = 0.068

    def magnitude(self, speed: float) -> float:
        """Friction magnitude at ``speed`` [rad/s], N·m (eq 2.12)."""
        s = abs(speed)
        return (
            self.coulomb
            + self.viscous * s
            + self.stribeck1 / (1.0 + (s / self.v1) ** 2)
            + self.stribeck2 / (1.0 + (s / self.v2) ** 2)
        )


@dataclass(frozen=True)
class CoulombViscousFriction:
    """Coulomb + viscous friction with a separate static (breakaway) value, N·m and N·m·s/rad."""

    coulomb: float
    viscous: float
    static: float

    def magnitude(self, speed: float) -> float:
        """Friction magnitude at ``speed`` [rad/s], N·m: the static value at rest."""
        s = abs(speed)
        return self.static if s == 0.0 else self.coulomb + self.viscous * s


@dataclass(frozen=True)
class NoFriction:
    """A frictionless joint."""
    def magnitude(self, speed: float) -> float:
        """Always 0 N·m."""
        return 0.0


FrictionModel = LorentzianFriction | CoulombViscousFriction | NoFriction

MODELS = ("lorentzian", "coulomb_viscous", "none")


def make_friction(model: str, values: list[float]) -> FrictionModel:
    """Build a friction model from its name and parameter list (the YAML form).

    lorentzian: [coulomb, viscous, stribeck1, v1, stribeck2, v2] (empty: the thesis' eq 2.12 values);
    coulomb_viscous: [coulomb, viscous, static]; none: [].
    """
    if model == "lorentzian":
        if not values:
            return LorentzianFriction()
        if len(values) != 6:
            raise ValueError(f"lorentzian friction takes 6 values, got {len(values)}: {values}")
        return LorentzianFriction(*values)
    if model == "coulomb_viscous":
        if len(values) != 3:
            raise ValueError(f"coulomb_viscous friction takes [coulomb, viscous, static], got {values}")
        return CoulombViscousFriction(*values)
    if model == "none":
        return NoFriction()
    raise ValueError(f"unknown friction model '{model}', expected one of {MODELS}")
