"""The links' collision geometry from the URDF, and where a line meets it.

Every ``<collision>`` of a URDF link is read as a primitive shape in the link frame: ``box``,
``cylinder`` (along the local z axis, as URDF defines it), ``sphere``, and ``mesh`` as its axis-aligned
bounding box (ASCII or binary STL, or OBJ, ``scale`` applied; a mesh that cannot be read is an error
naming the link and the file). Links joined by fixed joints are carried by one moving body
(Pinocchio merges them, :class:`arm_description.model.ArmModel`): each shape is stored with its
placement in that body's joint frame, so that one forward kinematics (``ArmModel.body_placements_batch``)
places all of them in the sensor frame. Shapes on the pedestal (the sensor's own body, joint 0) are
kept apart: a force there reaches the sensor too, but it is not on the arm.

Ray queries are exact for the primitives (slab test for boxes, quadratics for cylinders and spheres):
:func:`line_interval` gives the parameter interval [s_in, s_out] where the line p0 + s u is inside a
shape, :func:`distance_to_point` the distance from a point to a shape (0 inside), used to find the
shape nearest to a line that misses every shape (a noisy line of action).
"""
from __future__ import annotations

import struct
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

import numpy as np

KINDS = ("box", "cylinder", "sphere")


@dataclass(frozen=True)
class Shape:
    """One collision primitive: ``kind`` in :data:`KINDS`, ``size`` the box's full extents (3,), or
    (radius, length, 0) for a cylinder along local z, or (radius, 0, 0) for a sphere; ``rotation``
    (3, 3) and ``origin`` (3,) its placement in the frame of ``body`` (joint index, 1-based; 0 = the
    pedestal); ``link`` the URDF link it belongs to."""

    link: str
    body: int
    kind: str
    size: np.ndarray
    rotation: np.ndarray
    origin: np.ndarray

    def surface_area(self) -> float:
        """Area of the shape's surface, m² (for sampling points uniformly over the arm)."""
        if self.kind == "box":
            a, b, c = self.size
            return float(2 * (a * b + b * c + a * c))
        r = self.size[0]
        if self.kind == "cylinder":
            return float(2 * np.pi * r * self.size[1] + 2 * np.pi * r * r)
        return float(4 * np.pi * r * r)


def _rpy(rpy) -> np.ndarray:
    """URDF roll-pitch-yaw to a rotation matrix, R = Rz(yaw) Ry(pitch) Rx(roll)."""
    r, p, y = rpy
    cr, sr, cp, sp, cy, sy = np.cos(r), np.sin(r), np.cos(p), np.sin(p), np.cos(y), np.sin(y)
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])


def _floats(text: str | None, n: int, what: str, default: str) -> np.ndarray:
    try:
        values = np.array([float(x) for x in (text if text is not None else default).split()])
    except ValueError:
        raise ValueError(f"{what}: expected {n} numbers, got '{text}'") from None
    if values.size != n or not np.all(np.isfinite(values)):
        raise ValueError(f"{what}: expected {n} finite numbers, got '{text}'")
    return values


def mesh_bounds(path: Path) -> tuple[np.ndarray, np.ndarray]:
    """(min, max) corners (3,) of the vertices of an STL (ASCII or binary) or OBJ mesh file."""
    data = path.read_bytes()
    if path.suffix.lower() == ".obj":
        rows = [line.split()[1:4] for line in data.decode(errors="replace").splitlines() if line.startswith("v ")]
        verts = np.array(rows, dtype=float)
    elif data[:5].lower() == b"solid" and b"facet" in data[:1024]:
        rows = [line.split()[1:4] for line in data.decode(errors="replace").splitlines()
                if line.strip().startswith("vertex")]
        verts = np.array(rows, dtype=float)
    else:
        if len(data) < 84:
            raise ValueError("not an STL file (shorter than its 84-byte header)")
        count = struct.unpack("<I", data[80:84])[0]
        if len(data) < 84 + 50 * count:
            raise ValueError(f"binary STL truncated: {count} triangles announced")
        tri = np.frombuffer(data, dtype=np.dtype([("n", "<f4", 3), ("v", "<f4", (3, 3)), ("a", "<u2")]),
                            count=count, offset=84)
        verts = tri["v"].reshape(-1, 3).astype(float)
    if verts.size == 0:
        raise ValueError("the mesh has no vertices")
    return verts.min(axis=0), verts.max(axis=0)


def _resolve_mesh(filename: str, base_dir: Path | None) -> Path:
    if filename.startswith("file://"):
        return Path(filename[len("file://"):])
    if filename.startswith("package://"):
        raise ValueError(f"mesh '{filename}': package:// URIs are not resolved here; use a file path")
    path = Path(filename)
    return path if path.is_absolute() or base_dir is None else base_dir / path


def parse_collisions(urdf_xml: str, source: str = "<urdf>", base_dir: Path | None = None) -> dict[str, list]:
    """Each URDF link's collision primitives in its own link frame: {link: [(kind, size, R, p)]}.

    ValueError naming ``source``, the link and the field for a malformed or unsupported element.
    """
    root = ET.fromstring(urdf_xml)
    out: dict[str, list] = {}
    for link in root.findall("link"):
        name = link.get("name")
        for k, col in enumerate(link.findall("collision")):
            what = f"{source}: link '{name}' collision {k}"
            origin = col.find("origin")
            xyz = _floats(origin.get("xyz") if origin is not None else None, 3, f"{what} origin xyz", "0 0 0")
            rpy = _floats(origin.get("rpy") if origin is not None else None, 3, f"{what} origin rpy", "0 0 0")
            R = _rpy(rpy)
            geom = col.find("geometry")
            if geom is None or len(geom) == 0:
                raise ValueError(f"{what}: no <geometry>")
            g = geom[0]
            if g.tag == "box":
                size = _floats(g.get("size"), 3, f"{what} box size", "")
                kind = "box"
            elif g.tag == "cylinder":
                size = np.array([float(g.get("radius", "nan")), float(g.get("length", "nan")), 0.0])
                kind = "cylinder"
            elif g.tag == "sphere":
                size = np.array([float(g.get("radius", "nan")), 0.0, 0.0])
                kind = "sphere"
            elif g.tag == "mesh":
                scale = _floats(g.get("scale"), 3, f"{what} mesh scale", "1 1 1")
                path = _resolve_mesh(g.get("filename", ""), base_dir)
                try:
                    lo, hi = mesh_bounds(path)
                except (OSError, ValueError) as err:
                    raise ValueError(f"{what}: mesh {path}: {err}") from None
                lo, hi = np.minimum(lo * scale, hi * scale), np.maximum(lo * scale, hi * scale)
                xyz = xyz + R @ (0.5 * (lo + hi))
                size, kind = hi - lo, "box"
            else:
                raise ValueError(f"{what}: geometry <{g.tag}> is not one of box, cylinder, sphere, mesh")
            if not (np.all(np.isfinite(size)) and np.all(size[: {"box": 3, "cylinder": 2, "sphere": 1}[kind]] > 0)):
                raise ValueError(f"{what}: {kind} dimensions must be finite and > 0, got {size.tolist()}")
            out.setdefault(name, []).append((kind, size, R, xyz))
    return out


class ArmGeometry:
    """The collision shapes of an arm, placed on the bodies of its :class:`ArmModel`.

    ``shapes`` lists every primitive of a moving body (pedestal shapes in ``pedestal``); ``links``
    the URDF links that have any, in chain order; ``end_effector`` the links carried by the last
    joint (a wrench there is the virtual wrist sensor's).
    """

    def __init__(self, model, base_dir: Path | None = None):
        self.model = model
        source = getattr(model, "source", "<urdf>")
        if base_dir is None and source not in ("<string>", "<urdf>"):
            base_dir = Path(source).parent
        per_link = parse_collisions(model.urdf_xml, source, base_dir)
        pin_model = model.model
        shapes, pedestal = [], []
        for link, prims in per_link.items():
            fid = pin_model.getFrameId(link)
            if fid >= len(pin_model.frames):
                continue  # a link outside the chain (e.g. below the sensor)
            frame = pin_model.frames[fid]
            Rf, pf = np.asarray(frame.placement.rotation), np.asarray(frame.placement.translation)
            body = int(frame.parentJoint)
            for kind, size, R, p in prims:
                shape = Shape(link, body, kind, np.asarray(size, float), Rf @ R, pf + Rf @ p)
                (shapes if body > 0 else pedestal).append(shape)
        if not shapes:
            raise ValueError(f"{source}: no <collision> geometry on the arm's moving links")
        self.shapes = shapes
        self.pedestal = pedestal
        self.links = sorted({s.link for s in shapes}, key=lambda name: (
            next(s.body for s in shapes if s.link == name), name))
        self.end_effector = [name for name in self.links if self.link_body(name) == model.nq]

    def link_body(self, link: str) -> int:
        """The moving body (joint index, 1-based) that carries ``link``."""
        return next(s.body for s in self.shapes if s.link == link)

    def place(self, q) -> list[tuple[Shape, np.ndarray, np.ndarray]]:
        """Every shape with its rotation (3, 3) and centre (3,) in the sensor frame at q."""
        Rs, ps = self.body_frames(q)
        out = []
        for s in self.shapes:
            Rb, pb = Rs[s.body - 1], ps[s.body - 1]
            out.append((s, Rb @ s.rotation, pb + Rb @ s.origin))
        return out

    def body_frames(self, q) -> tuple[np.ndarray, np.ndarray]:
        """Rotations (n, 3, 3) and origins (n, 3) of the moving bodies in the sensor frame at q
        (``ArmModel.body_placements``)."""
        return self.model.body_placements(q)


# ------------------------------------------------------------------ queries in the shape's frame
def line_interval(shape: Shape, R: np.ndarray, c: np.ndarray, p0: np.ndarray, u: np.ndarray):
    """[s_in, s_out] where the line p0 + s u (sensor frame, u a unit vector) is inside ``shape``
    placed at (R, c), or None if it misses."""
    o = R.T @ (p0 - c)
    d = R.T @ u
    lo, hi = -np.inf, np.inf
    if shape.kind == "box":
        half = 0.5 * shape.size
        for k in range(3):
            if abs(d[k]) < 1e-12:
                if abs(o[k]) > half[k]:
                    return None
                continue
            a, b = (-half[k] - o[k]) / d[k], (half[k] - o[k]) / d[k]
            lo, hi = max(lo, min(a, b)), min(hi, max(a, b))
        return (lo, hi) if lo <= hi else None
    r = shape.size[0]
    if shape.kind == "sphere":
        b, cc = o @ d, o @ o - r * r
        disc = b * b - cc
        if disc < 0:
            return None
        root = np.sqrt(disc)
        return (-b - root, -b + root)
    # cylinder along z: the caps' slab, then the infinite cylinder's quadratic
    half = 0.5 * shape.size[1]
    if abs(d[2]) < 1e-12:
        if abs(o[2]) > half:
            return None
    else:
        a, b = (-half - o[2]) / d[2], (half - o[2]) / d[2]
        lo, hi = min(a, b), max(a, b)
    A = d[0] ** 2 + d[1] ** 2
    B = o[0] * d[0] + o[1] * d[1]
    C = o[0] ** 2 + o[1] ** 2 - r * r
    if A < 1e-15:
        if C > 0:
            return None
    else:
        disc = B * B - A * C
        if disc < 0:
            return None
        root = np.sqrt(disc)
        lo, hi = max(lo, (-B - root) / A), min(hi, (-B + root) / A)
    return (lo, hi) if lo <= hi else None


def distance_to_point(shape: Shape, R: np.ndarray, c: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Distance (m) from the points x (..., 3) to ``shape`` placed at (R, c); 0 inside."""
    o = (np.asarray(x) - c) @ R  # local coordinates, R^T (x - c) row-wise
    if shape.kind == "box":
        excess = np.maximum(np.abs(o) - 0.5 * shape.size, 0.0)
        return np.linalg.norm(excess, axis=-1)
    r = shape.size[0]
    if shape.kind == "sphere":
        return np.maximum(np.linalg.norm(o, axis=-1) - r, 0.0)
    radial = np.maximum(np.hypot(o[..., 0], o[..., 1]) - r, 0.0)
    axial = np.maximum(np.abs(o[..., 2]) - 0.5 * shape.size[1], 0.0)
    return np.hypot(radial, axial)


def closest_point(shape: Shape, R: np.ndarray, c: np.ndarray, x: np.ndarray) -> np.ndarray:
    """The point of ``shape`` (placed at R, c) nearest to x (x itself when inside)."""
    o = R.T @ (np.asarray(x, dtype=float) - c)
    if shape.kind == "box":
        local = np.clip(o, -0.5 * shape.size, 0.5 * shape.size)
    elif shape.kind == "sphere":
        norm = np.linalg.norm(o)
        local = o if norm <= shape.size[0] else o / norm * shape.size[0]
    else:
        r, half = shape.size[0], 0.5 * shape.size[1]
        rho = np.hypot(o[0], o[1])
        scale = min(1.0, r / rho) if rho > 0 else 1.0
        local = np.array([o[0] * scale, o[1] * scale, np.clip(o[2], -half, half)])
    return c + R @ local


def surface_normal(shape: Shape, R: np.ndarray, c: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Outward unit normal (3,) of ``shape`` at (or nearest to) the surface point x (sensor frame)."""
    o = R.T @ (np.asarray(x) - c)
    if shape.kind == "box":
        half = 0.5 * shape.size
        k = int(np.argmax(np.abs(o) / half))
        n = np.zeros(3)
        n[k] = np.sign(o[k]) or 1.0
    elif shape.kind == "sphere":
        n = o / (np.linalg.norm(o) or 1.0)
    else:
        half, r = 0.5 * shape.size[1], shape.size[0]
        rho = np.hypot(o[0], o[1])
        if abs(o[2]) / half > rho / r:
            n = np.array([0.0, 0.0, np.sign(o[2]) or 1.0])
        else:
            n = np.array([o[0], o[1], 0.0]) / (rho or 1.0)
    return R @ n


def sample_surface(shape: Shape, rng: np.random.Generator) -> np.ndarray:
    """A point drawn uniformly over the surface of ``shape``, in its body's frame."""
    if shape.kind == "box":
        a, b, c = shape.size
        areas = np.array([b * c, b * c, a * c, a * c, a * b, a * b])
        face = rng.choice(6, p=areas / areas.sum())
        axis, sign = face // 2, (1.0 if face % 2 == 0 else -1.0)
        local = (rng.random(3) - 0.5) * shape.size
        local[axis] = sign * 0.5 * shape.size[axis]
    elif shape.kind == "sphere":
        v = rng.normal(size=3)
        local = shape.size[0] * v / np.linalg.norm(v)
    else:
        r, h = shape.size[0], shape.size[1]
        side, cap = 2 * np.pi * r * h, 2 * np.pi * r * r
        phi = rng.uniform(0, 2 * np.pi)
        if rng.random() < side / (side + cap):
            local = np.array([r * np.cos(phi), r * np.sin(phi), rng.uniform(-h / 2, h / 2)])
        else:
            rho = r * np.sqrt(rng.random())
            local = np.array([rho * np.cos(phi), rho * np.sin(phi), h / 2 * (1.0 if rng.random() < 0.5 else -1.0)])
    return shape.origin + shape.rotation @ local
