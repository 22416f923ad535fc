"""Standard parameters of an arm on a base sensor: names, true (URDF) values, per-link inertials.

The bodies are those the base sensor carries: body 0 is the pedestal (the sensor link, e.g.
``base_ft_sensor``, at rest), bodies 1..n move with joints 1..n. A body is the URDF link a joint
moves plus every link fixed to it (tool0, payload, ...), as in Pinocchio. Per body the standard
inertial parameters are, in Pinocchio's order (``pin.Inertia.toDynamicParameters``)::

    m, m*cx, m*cy, m*cz, Ixx, Ixy, Iyy, Ixz, Iyz, Izz

with the centre of mass c in the body (link) frame and the rotational inertia about the link frame
origin, link axes (thesis eq 4.11: "expressed with respect to the joint, not the centre of mass").
Mass identification uses the first four only (thesis eq 4.3 plus the mass). Optional sensor offset
columns (``offset_fx`` .. ``offset_mz``) follow the bodies.
"""
from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

AXES = ("fx", "fy", "fz", "mx", "my", "mz")
OFFSET_NAMES = tuple(f"offset_{a}" for a in AXES)
KINDS = {"mass": 4, "inertial": 10}


def _kind_names(body: str, count: int) -> list[str]:
    names = [f"m_{body}", f"m_{body}*cx_{body}", f"m_{body}*cy_{body}", f"m_{body}*cz_{body}",
             f"Ixx_{body}", f"Ixy_{body}", f"Iyy_{body}", f"Ixz_{body}", f"Iyz_{body}", f"Izz_{body}"]
    return names[:count]


@dataclass(frozen=True)
class ParameterSpace:
    """The standard-parameter vector of one identification problem.

    ``kind`` 'mass' (4 per body) or 'inertial' (10 per body); ``offsets`` adds six sensor-offset
    columns at the end. ``bodies[0]`` is the pedestal, ``bodies[k]`` the body of joint k.
    """

    bodies: tuple[str, ...]
    joint_names: tuple[str, ...]
    kind: str
    offsets: bool

    @classmethod
    def from_model(cls, model, kind: str, offsets: bool = False) -> "ParameterSpace":
        """The parameter space of ``model``'s bodies: ``kind`` 'mass' or 'inertial', optional sensor offsets."""
        if kind not in KINDS:
            raise ValueError(f"parameter kind must be one of {list(KINDS)}, got {kind!r}")
        return cls(tuple(body_links(model)), tuple(model.joint_names), kind, bool(offsets))

    @property
    def per_body(self) -> int:
        """Standard parameters per body (4 mass, 10 inertial)."""
        return KINDS[self.kind]

    @property
    def n_bodies(self) -> int:
        """Bodies carried by the sensor (the pedestal and one per joint)."""
        return len(self.bodies)

    @property
    def n_physical(self) -> int:
        """Standard parameters of the bodies (without offsets)."""
        return self.per_body * self.n_bodies

    @property
    def size(self) -> int:
        """Length of the parameter vector (offsets included)."""
        return self.n_physical + (6 if self.offsets else 0)

    @property
    def names(self) -> list[str]:
        """Name of every standard parameter, in vector order."""
        out = []
        for body in self.bodies:
            out += _kind_names(body, self.per_body)
        return out + (list(OFFSET_NAMES) if self.offsets else [])

    def true_vector(self, model, offset=None) -> np.ndarray:
        """The standard parameters of ``model`` (its current inertias; offsets ``offset`` or 0)."""
        full = body_parameters(model)  # (n_bodies, 10)
        phi = full[:, : self.per_body].ravel()
        if self.offsets:
            phi = np.concatenate([phi, np.zeros(6) if offset is None else np.asarray(offset, float)])
        return phi

    def scales(self, model) -> np.ndarray:
        """Prior uncertainty scale of each standard parameter (for realisations; SI units)."""
        full = body_parameters(model)
        out = []
        for b in range(self.n_bodies):
            m = max(full[b, 0], 1e-3)
            length = max(np.linalg.norm(full[b, 1:4]) / m, 0.05)
            inertia = max(np.trace(_inertia_about_com(full[b])) / 3.0, 1e-4)
            s = [0.2 * m + 0.05, 0.2 * m * length + 0.01,  0.2 * m * length + 0.01,
                 0.2 * m * length + 0.01] + [0.5 * inertia + 0.5 * m * length**2] * 6
            out += s[: self.per_body]
        if self.offsets:
            out += [100.0] * 6
        return np.asarray(out)


def body_links(model) -> list[str]:
    """URDF link name of each body: the sensor link, then the child link of each joint."""
    root = ET.fromstring(model.urdf_xml)
    child = {j.get("name"): j.find("child").get("link") for j in root.findall("joint")}
    return [model.sensor_frame] + [child[name] for name in model.joint_names]


def body_parameters(model) -> np.ndarray:
    """(n+1, 10) dynamic parameters of the pedestal and the moving bodies (link-frame origin)."""
    fl = model.floating
    return np.array([fl.inertias[k].toDynamicParameters() for k in range(1, fl.njoints)])


def _inertia_about_com(p: np.ndarray) -> np.ndarray:
    """Rotational inertia about the centre of mass (parallel-axis theorem, I_c = I_o - m S(c)^T S(c))
    for any non-zero mass, negative ones included (the algebra does not care; physics does, see
    :func:`consistency`). With m = 0 there is no centre of mass: I_o is returned, exact only when
    the first moments are zero too."""
    m = p[0]
    I_o = np.array([[p[4], p[5], p[7]], [p[5], p[6], p[8]], [p[7], p[8], p[9]]])
    if m == 0:
        return I_o
    c = p[1:4] / m
    return I_o - m * (np.dot(c, c) * np.eye(3) - np.outer(c, c))


def to_link_inertial(p: np.ndarray) -> tuple[float, np.ndarray, np.ndarray]:
    """(mass, com (3,), inertia about the COM as [ixx, ixy, ixz, iyy, iyz, izz]) from 10 params
    (URDF <inertial> form). Exact for every non-zero mass, so that :func:`from_link_inertial` gives
    back the same 10 parameters; whether the link is physical is :func:`consistency`'s question."""
    m = float(p[0])
    c = p[1:4] / m if m != 0 else np.zeros(3)
    I = _inertia_about_com(p)
    return m, c, np.array([I[0, 0], I[0, 1], I[0, 2], I[1, 1], I[1, 2], I[2, 2]])


def link_parameters(mass: float, com, inertia) -> np.ndarray:
    """10 params (about the link origin) from mass, COM and [ixx, ixy, ixz, iyy, iyz, izz] about the
    COM, for any mass (the inverse of :func:`to_link_inertial`; pinocchio refuses negative masses)."""
    m = float(mass)
    c = np.asarray(com, float)
    ixx, ixy, ixz, iyy, iyz, izz = (float(x) for x in inertia)
    I_o = np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]]) + m * (np.dot(c, c) * np.eye(3) - np.outer(c, c))
    return np.array([m, *(m * c), I_o[0, 0], I_o[0, 1], I_o[1, 1], I_o[0, 2], I_o[1, 2], I_o[2, 2]])


def from_link_inertial(mass: float, com, inertia) -> np.ndarray:
    """10 params (about the link origin) from mass, COM and [ixx, ixy, ixz, iyy, iyz, izz] about the COM."""
    ixx, ixy, ixz, iyy, iyz, izz = (float(x) for x in inertia)
    tensor = np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])
    return pin.Inertia(float(mass), np.asarray(com, float), tensor).toDynamicParameters()


def urdf_link_parameters(model) -> dict[str, np.ndarray]:
    """Each URDF link's own <inertial> as 10 params about its link frame origin (zeros if absent)."""
    out = {}
    for link in ET.fromstring(model.urdf_xml).findall("link"):
        inertial = link.find("inertial")
        if inertial is None:
            out[link.get("name")] = np.zeros(10)
            continue
        origin = inertial.find("origin")
        xyz = np.array([float(x) for x in (origin.get("xyz", "0 0 0") if origin is not None else "0 0 0").split()])
        rpy = np.array([float(x) for x in (origin.get("rpy", "0 0 0") if origin is not None else "0 0 0").split()])
        node = inertial.find("inertia")
        a = {k: float(node.get(k, 0.0)) if node is not None else 0.0
             for k in ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")}
        tensor = np.array([[a["ixx"], a["ixy"], a["ixz"]], [a["ixy"], a["iyy"], a["iyz"]],
                           [a["ixz"], a["iyz"], a["izz"]]])
        R = pin.rpy.rpyToMatrix(rpy)
        mass = float(inertial.find("mass").get("value"))
        out[link.get("name")] = pin.Inertia(mass, xyz, R @ tensor @ R.T).toDynamicParameters()
    return out


def fixed_children(model) -> dict[str, list[tuple[str, pin.SE3]]]:
    """For each body link: the other URDF links merged into its body, with their placement in it."""
    out: dict[str, list[tuple[str, pin.SE3]]] = {}
    links = body_links(model)
    for fl, jid0 in ((model.floating, 1), (model.model, 0)):
        for f in fl.frames:
            if f.type != pin.FrameType.BODY:
                continue
            if fl is model.model and f.parentJoint == 0:
                continue  # fixed-base universe: handled by the floating model's root body
            if fl is model.floating and f.parentJoint != 1:
                continue
            body = links[0] if fl is model.floating else links[f.parentJoint]
            if f.name == body:
                continue
            out.setdefault(body, []).append((f.name, f.placement))
    return out


def body_to_link_params(model, body: str, body_params: np.ndarray) -> np.ndarray:
    """The share of body ``body``'s params that belongs to its own URDF link (fixed children removed)."""
    own = np.array(body_params, dtype=float)
    urdf = urdf_link_parameters(model)
    for name, placement in fixed_children(model).get(body, []):
        moved = placement.act(pin.Inertia.FromDynamicParameters(urdf[name])).toDynamicParameters()
        own = own - moved
    return own


def consistency(p: np.ndarray, tol: float = 0.0) -> dict:
    """Physical consistency of one link's 10 params: mass > 0, inertia about COM positive definite,
    triangle inequalities on its principal moments."""
    m, _, I6 = to_link_inertial(p)
    I = np.array([[I6[0], I6[1], I6[2]], [I6[1], I6[3], I6[4]], [I6[2], I6[4], I6[5]]])
    ev = np.linalg.eigvalsh(I)
    tri = [ev[0] + ev[1] - ev[2], ev[0] + ev[2] - ev[1], ev[1] + ev[2] - ev[0]]
    return {
        "mass_positive": bool(m > tol),
        "inertia_positive_definite": bool(ev.min() > tol),
        "triangle_inequalities": bool(min(tri) >= -1e-12 * max(abs(ev).max(), 1e-30)),
        "principal_moments": [float(x) for x in ev],
    }
