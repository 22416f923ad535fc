"""External contacts on any link of the simulated arm: scripted forces and a placed obstacle.

- A scripted contact is a force (N, sensor frame) at a point of a link (m, in the URDF link frame)
  from ``start`` for ``duration`` s (the point moves with the link, the force stays in the sensor
  frame): someone pushing on the arm.
- An obstacle is a sphere fixed in the sensor frame; where it penetrates a link's collision geometry
  (the URDF's ``<collision>`` shapes, :class:`contact_sensing.geometry.ArmGeometry`) by d > 0, it
  pushes the link out along the line from its centre through the link's nearest point, with a
  spring-damper force K d + b ḋ (>= 0, as the force-control surface of eq 3.1), applied at that point.

The file (``contacts_file`` of the arm_sim node)::

    contacts:                      # scripted
      - {link: link_3, point: [0.05, -0.1, -0.2], force: [-20, 0, 0], start: 1.0, duration: 0.5}
    obstacles:
      - {centre: [0.4, 0.3, 0.9], radius: 0.05, stiffness: 20000, damping: 50}

Every contact's force is applied to its link in PyBullet and its wrench (F, p x F) about the sensor
centre is added to the base wrench (:meth:`arm_sim.world.ArmWorld.advance`), so the sensor sees it;
the ground truth is published on ``sim/external_wrench`` and ``sim/external_contacts``.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from contact_sensing.geometry import ArmGeometry, closest_point, distance_to_point


@dataclass(frozen=True)
class ScriptedContact:
    """A force ``force`` (3,) N in the sensor frame at ``point`` (3,) m in ``link``'s frame."""

    link: str
    point: np.ndarray
    force: np.ndarray
    start: float = 0.0
    duration: float = float("inf")


@dataclass(frozen=True)
class Obstacle:
    """A sphere fixed in the sensor frame (centre (3,) m, radius m), spring-damper K (N/m), b (N·s/m)."""

    centre: np.ndarray
    radius: float
    stiffness: float = 20e3
    damping: float = 50.0


@dataclass(frozen=True)
class Applied:
    """One contact acting now: link, point (3,) and force (3,) in the sensor frame, its ``source``."""

    link: str
    point: np.ndarray
    force: np.ndarray
    source: str


def _vector(entry: dict, key: str, where: str) -> np.ndarray:
    value = entry.get(key)
    try:
        v = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        v = np.array([])
    if v.shape != (3,) or not np.all(np.isfinite(v)):
        raise ValueError(f"{where}.{key}: expected 3 finite numbers, got {value!r}")
    return v


def _number(entry: dict, key: str, where: str, default=None, low: float = 0.0) -> float:
    value = entry.get(key, default)
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{where}.{key}: expected a number, got {value!r}") from None
    if not x >= low:
        raise ValueError(f"{where}.{key}: must be >= {low}, got {x}")
    return x


def parse_contacts(doc, source: str, links) -> tuple[list[ScriptedContact], list[Obstacle]]:
    """The contacts of a loaded YAML document; ValueError naming ``source`` and the field."""
    if doc is None:
        doc = {}
    if not isinstance(doc, dict):
        raise ValueError(f"{source}: expected a mapping with 'contacts' and/or 'obstacles'")
    unknown = sorted(set(doc) - {"contacts", "obstacles"})
    if unknown:
        raise ValueError(f"{source}: unknown keys {unknown} (expected 'contacts', 'obstacles')")
    scripted, obstacles = [], []
    for k, entry in enumerate(doc.get("contacts") or []):
        where = f"{source}: contacts[{k}]"
        if not isinstance(entry, dict):
            raise ValueError(f"{where}: expected a mapping with link, point, force, start, duration")
        if entry.get("link") not in links:
            raise ValueError(f"{where}.link: {entry.get('link')!r} is not a link of the arm; links: {sorted(links)}")
        scripted.append(ScriptedContact(entry["link"], _vector(entry, "point", where), _vector(entry, "force", where),
                                        _number(entry, "start", where, 0.0),
                                        _number(entry, "duration", where, float("inf"))))
    for k, entry in enumerate(doc.get("obstacles") or []):
        where = f"{source}: obstacles[{k}]"
        if not isinstance(entry, dict):
            raise ValueError(f"{where}: expected a mapping with centre, radius, stiffness, damping")
        radius = _number(entry, "radius", where)
        if radius <= 0:
            raise ValueError(f"{where}.radius: must be > 0 m, got {radius}")
        obstacles.append(Obstacle(_vector(entry, "centre", where), radius, _number(entry, "stiffness", where, 20e3),
                                  _number(entry, "damping", where, 50.0)))
    return scripted, obstacles


def load_contacts(path: str | Path, links) -> tuple[list[ScriptedContact], list[Obstacle]]:
    """The contacts file at ``path`` (FileNotFoundError, or ValueError naming the file and field)."""
    import yaml

    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"contacts file not found: {path}")
    try:
        doc = yaml.safe_load(path.read_text())
    except yaml.YAMLError as err:
        raise ValueError(f"{path}: not valid YAML: {err}") from None
    return parse_contacts(doc, str(path), links)


@dataclass
class ExternalContacts:
    """The scripted contacts and obstacles of a run, evaluated per physics step: :meth:`at`."""

    model: object  # ArmModel (placement of the links)
    scripted: list = field(default_factory=list)
    obstacles: list = field(default_factory=list)

    def __post_init__(self):
        self.geometry = ArmGeometry(self.model) if self.obstacles else None
        self._depth: dict = {}

    def reset(self) -> None:
        """Forget the obstacles' previous penetrations (their rate)."""
        self._depth = {}

    def at(self, t: float, q, dt: float) -> list[Applied]:
        """The contacts acting at time t (s) with the arm at q."""
        out = []
        for k, c in enumerate(self.scripted):
            if c.start <= t < c.start + c.duration:
                X = self.model.frame_placement(q, c.link)
                point = np.asarray(X.translation) + np.asarray(X.rotation) @ c.point
                out.append(Applied(c.link, point, c.force.copy(), f"contacts[{k}]"))
        if self.obstacles:
            placed = self.geometry.place(q)
            depth = {}
            for i, ob in enumerate(self.obstacles):
                for j, (shape, R, c) in enumerate(placed):
                    d = float(distance_to_point(shape, R, c, ob.centre[None])[0])
                    if not 1e-9 < d < ob.radius:
                        continue
                    pen = ob.radius - d
                    rate = (pen - self._depth.get((i, j), pen)) / dt
                    depth[(i, j)] = pen
                    point = closest_point(shape, R, c, ob.centre)
                    magnitude = max(0.0, ob.stiffness * pen + ob.damping * rate)
                    out.append(Applied(shape.link, point, magnitude * (point - ob.centre) / d, f"obstacles[{i}]"))
            self._depth = depth
        return out
