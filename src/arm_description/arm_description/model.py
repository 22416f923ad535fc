"""One URDF -> Pinocchio model of an arm standing on a base force/torque sensor.

This package (this module and :mod:`arm_description.chain`) is the only place where basesense
computes kinematics and rigid-body dynamics. Everything is expressed in the sensor frame (the URDF
link ``base_ft_sensor`` by default): positions in m, wrenches as (force [N], moment [N·m]) about the
sensor centre, joint torques in N·m.

Conventions (thesis chapter 2.2.2):
- ``base_wrench`` is the wrench the arm exerts ON the sensor, W_b of eq 2.5; the sensor exerts -W_b
  on the arm (eq 2.7, w_0->1 = -w_base).
- A serial chain of revolute joints from the sensor to the tip; fixed joints are merged into their
  parent bodies (Pinocchio does this), so frames such as ``tool0`` stay available.

Per sample the model is Pinocchio's; over N samples at once (``*_batch``, :meth:`ArmModel.chain`) the
same chain is evaluated by the vectorised numpy recursions of :mod:`arm_description.chain`.
"""
from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pinocchio as pin

from arm_description.chain import Chain
from basesense_io import InputError
from basesense_io.urdf import parse_urdf, read_urdf

SENSOR_FRAME = "base_ft_sensor"


@dataclass(frozen=True)
class JointInfo:
    """One actuated revolute joint of the chain, with its URDF limits and reflected rotor inertia."""

    name: str
    lower: float  # rad
    upper: float  # rad
    effort: float  # N·m
    velocity: float  # rad/s
    rotor_inertia: float  # kg·m², reflected to the joint side (rotorInertia · reduction²)


def _rotor_inertias(root: ET.Element) -> dict[str, float]:
    """Reflected rotor inertia per joint from standard URDF <transmission> elements."""
    out: dict[str, float] = {}
    for trans in root.iter("transmission"):
        joint = trans.find("joint")
        actuator = trans.find("actuator")
        if joint is None or actuator is None:
            continue
        reduction = float(actuator.findtext("mechanicalReduction", "1"))
        inertia = float(actuator.findtext("rotorInertia", "0"))
        out[joint.get("name")] = inertia * reduction**2
    return out


def _strip_below(root: ET.Element, sensor_link: str) -> ET.Element:
    """The URDF tree re-rooted at ``sensor_link``: links and joints not above it are removed."""
    children: dict[str, list[ET.Element]] = {}
    for joint in root.findall("joint"):
        children.setdefault(joint.find("parent").get("link"), []).append(joint)
    keep_links, keep_joints, stack = {sensor_link}, set(), [sensor_link]
    while stack:
        for joint in children.get(stack.pop(), []):
            child = joint.find("child").get("link")
            keep_joints.add(joint.get("name"))
            keep_links.add(child)
            stack.append(child)
    new = ET.Element("robot", root.attrib)
    for elem in root:
        if elem.tag == "link" and elem.get("name") in keep_links:
            new.append(elem)
        elif elem.tag == "joint" and elem.get("name") in keep_joints:
            new.append(elem)
    return new


class ArmModel:
    """Kinematics and dynamics of a serial arm above a base F/T sensor, from its URDF.

    ``model`` is fixed-base (the URDF root is the world); ``floating`` is the part above the sensor on a
    free-flyer rooted at the sensor frame, used for the base wrench (an independent oracle for the sim).
    """

    def __init__(self, urdf_xml: str, sensor_frame: str = SENSOR_FRAME, source: str = "<string>"):
        self.source = source
        self.urdf_xml = urdf_xml
        self.sensor_frame = sensor_frame
        root = parse_urdf(urdf_xml, source)
        link_names = {link.get("name") for link in root.findall("link")}
        if sensor_frame not in link_names:
            raise ValueError(
                f"sensor frame '{sensor_frame}' is not a link of {source}; links: {sorted(link_names)}"
            )
        try:
            self.model = pin.buildModelFromXML(urdf_xml)
        except (RuntimeError, ValueError) as err:  # pinocchio's URDF parser: a URDF it cannot build
            raise InputError(source, "", f"not a URDF pinocchio can build ({err})") from None
        self.data = self.model.createData()
        self._sensor_id = self.model.getFrameId(sensor_frame)
        above = ET.tostring(_strip_below(root, sensor_frame), encoding="unicode")
        self.floating = pin.buildModelFromXML(above, pin.JointModelFreeFlyer())
        self.floating_data = self.floating.createData()
        self.joints = self._joint_infos(root)
        self._axes = [self._joint_axis(jid) for jid in range(1, self.model.njoints)]  # constant, local
        self.joint_names = [j.name for j in self.joints]
        self._check_chain()

    @classmethod
    def from_urdf(cls, path: str | Path, sensor_frame: str = SENSOR_FRAME) -> "ArmModel":
        """The model of the URDF file ``path`` (FileNotFoundError if there is none; an
        :class:`basesense_io.InputError` if it is not a URDF: not text, not well-formed XML, ...)."""
        path = Path(path)
        if not path.is_file():
            raise FileNotFoundError(f"URDF file not found: {path}")
        text, _ = read_urdf(path)
        return cls(text, sensor_frame, source=str(path))

    # ----------------------------------------------------------------- structure
    def _joint_infos(self, root: ET.Element) -> list[JointInfo]:
        rotor = _rotor_inertias(root)
        infos = []
        for jid in range(1, self.model.njoints):
            jmodel = self.model.joints[jid]
            name = self.model.names[jid]
            if jmodel.nq != 1 or not jmodel.shortname().startswith("JointModelR"):
                raise ValueError(
                    f"joint '{name}' of {self.source} is {jmodel.shortname()}: "
                    "basesense supports serial chains of revolute joints"
                )
            iq = jmodel.idx_q
            infos.append(
                JointInfo(
                    name=name,
                    lower=float(self.model.lowerPositionLimit[iq]),
                    upper=float(self.model.upperPositionLimit[iq]),
                    effort=float(self.model.effortLimit[jmodel.idx_v]),
                    velocity=float(self.model.velocityLimit[jmodel.idx_v]),
                    rotor_inertia=rotor.get(name, 0.0),
                )
            )
        return infos

    def _check_chain(self) -> None:
        for jid in range(2, self.model.njoints):
            if self.model.parents[jid] != jid - 1:
                raise ValueError(f"{self.source} is not a serial chain (joint '{self.model.names[jid]}')")

    @property
    def nq(self) -> int:
        """Number of joints (= configuration size: revolute joints only)."""
        return self.model.nq

    @property
    def gravity(self) -> np.ndarray:
        """(3,) m/s², gravity of the fixed-base model in world (URDF root) axes."""
        return np.array(self.model.gravity.linear)

    def link_masses(self) -> np.ndarray:
        """Mass of each moving body (fixed links merged), kg, in joint order."""
        return np.array([self.model.inertias[j].mass for j in range(1, self.model.njoints)])

    def total_mass(self) -> float:
        """Mass of everything the sensor carries (pedestal included), kg."""
        return float(sum(inertia.mass for inertia in self.floating.inertias))

    def set_body_inertia(self, joint_index: int, inertia: pin.Inertia) -> None:
        """Replace the inertia of moving body ``joint_index`` (0-based) in both models."""
        self.model.inertias[joint_index + 1] = inertia
        offset = self.floating.njoints - self.model.njoints
        self.floating.inertias[joint_index + 1 + offset] = inertia

    def add_point_mass(self, frame: str, mass: float, offset=(0.0, 0.0, 0.0)) -> None:
        """Add a point mass (a payload) rigidly to the body carrying ``frame``, in both models."""
        for model in (self.model, self.floating):
            fid = model.getFrameId(frame)
            f = model.frames[fid]
            point = f.placement.act(np.asarray(offset, dtype=float))
            model.inertias[f.parentJoint] += pin.Inertia(mass, point, np.zeros((3, 3)))
        self.data = self.model.createData()
        self.floating_data = self.floating.createData()

    def set_payload(self, mass: float, com=(0.0, 0.0, 0.0), frame: str = "tool0") -> None:
        """The load held by the body carrying ``frame`` as a point mass ``mass`` (kg) at ``com`` (m,
        ``frame`` axes), in both models; it replaces the previous call's load (0 kg: none). The
        inertias before the first call are kept, so identified parameters must be applied before it."""
        if not (np.isfinite(mass) and mass >= 0.0):
            raise ValueError(f"payload mass must be a finite value >= 0 kg, got {mass}")
        com = np.asarray(com, dtype=float).reshape(3)
        if not np.all(np.isfinite(com)):
            raise ValueError(f"payload com must be three finite values (m), got {com.tolist()}")
        if not self.model.existFrame(frame):
            raise ValueError(f"payload frame '{frame}' is not a frame of {self.source}")
        if getattr(self, "_unloaded", None) is None:
            self._unloaded = ([pin.Inertia(i) for i in self.model.inertias],
                              [pin.Inertia(i) for i in self.floating.inertias])
        for model, saved in zip((self.model, self.floating), self._unloaded):
            for k, inertia in enumerate(saved):
                model.inertias[k] = pin.Inertia(inertia)
        if mass > 0.0:
            self.add_point_mass(frame, mass, com)
        else:
            self.data = self.model.createData()
            self.floating_data = self.floating.createData()

    # ---------------------------------------------------------------- kinematics
    def _sensor_inverse(self) -> pin.SE3:
        # valid after any forward kinematics of self.data (the sensor does not move with q)
        return self.data.oMf[self._sensor_id].inverse()

    def joint_frames(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Origins (n,3) and unit axes (n,3) of every joint, in the sensor frame."""
        pin.forwardKinematics(self.model, self.data, np.asarray(q, dtype=float))
        pin.updateFramePlacements(self.model, self.data)
        s_inv = self._sensor_inverse()
        origins, axes = [], []
        for jid, axis_local in enumerate(self._axes, start=1):
            sMj = s_inv * self.data.oMi[jid]
            origins.append(sMj.translation.copy())
            axes.append(sMj.rotation @ axis_local)
        return np.array(origins), np.array(axes)

    def body_placements(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Rotations (n, 3, 3) and origins (n, 3) of every moving body's frame (the frame of its joint,
        as in ``joint_frames``) in the sensor frame, for one configuration (Pinocchio; N at once:
        ``body_placements_batch``)."""
        pin.forwardKinematics(self.model, self.data, np.asarray(q, dtype=float))
        pin.updateFramePlacements(self.model, self.data)
        s_inv = self._sensor_inverse()
        placements = [s_inv * self.data.oMi[jid] for jid in range(1, self.model.njoints)]
        return np.array([X.rotation for X in placements]), np.array([X.translation for X in placements])

    def _joint_axis(self, jid: int) -> np.ndarray:
        """Unit axis of revolute joint ``jid`` in its own frame (the angular part of its motion subspace)."""
        jmodel = self.model.joints[jid]
        jdata = jmodel.createData()
        jmodel.calc(jdata, np.zeros(1))
        return np.asarray(jdata.S).reshape(6)[3:].copy()

    def frame_placement(self, q: np.ndarray, frame: str) -> pin.SE3:
        """Placement of ``frame`` in the sensor frame."""
        pin.forwardKinematics(self.model, self.data, np.asarray(q, dtype=float))
        pin.updateFramePlacements(self.model, self.data)
        return self._sensor_inverse() * self.data.oMf[self.model.getFrameId(frame)]

    def frame_jacobian(self, q: np.ndarray, frame: str) -> np.ndarray:
        """6xn Jacobian of ``frame``'s origin, rows (linear, angular), axes of the sensor frame."""
        q = np.asarray(q, dtype=float)
        fid = self.model.getFrameId(frame)
        J = pin.computeFrameJacobian(self.model, self.data, q, fid, pin.LOCAL_WORLD_ALIGNED)
        R = self._sensor_inverse().rotation
        return np.vstack([R @ J[:3], R @ J[3:]])

    def sensor_from_world(self) -> pin.SE3:
        """The placement mapping world (URDF root) coordinates to sensor-frame coordinates (constant:
        the sensor is fixed to the world; e.g. gravity in sensor axes is its rotation times ``gravity``)."""
        pin.forwardKinematics(self.model, self.data, pin.neutral(self.model))
        pin.updateFramePlacements(self.model, self.data)
        return self._sensor_inverse()

    @property
    def joint_axes(self) -> np.ndarray:
        """(n, 3) unit axis of every joint in its own (URDF joint) frame, constant."""
        return np.array(self._axes)

    def chain(self) -> Chain:
        """The chain's constants for vectorised kinematics and Newton-Euler over N samples at once
        (:mod:`arm_description.chain`), read now: call it again after changing inertias or payloads."""
        return Chain.of(self)

    def body_placements_batch(self, Q: np.ndarray, soa: bool = False) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Vectorised forward kinematics for N configurations Q (N, n), in the sensor frame.

        Returns the rotation (N, n, 3, 3) and origin (N, n, 3) of every moving body's frame (the
        frame of its joint, as in ``joint_frames``) and the unit joint axes (N, n, 3): Pinocchio's
        forwardKinematics to rounding, without a Python loop over samples (:meth:`Chain.forward`).
        ``soa``: the same arrays with the sample index last, (n, 3, 3, N), (n, 3, N), (n, 3, N)
        (contiguous; the default layout is a transposed view of them).
        """
        Q = np.atleast_2d(np.asarray(Q, dtype=float))
        if Q.shape[1] != self.model.nq:
            raise ValueError(f"configurations need {self.model.nq} values per row, got {Q.shape[1]}")
        chain = self.chain()
        f = chain.forward(np.ascontiguousarray(Q.T), coms=False)
        Rs = np.stack([f.rotation(k, body.T) for k, body in enumerate(chain.bodies)])
        ps, axes = np.stack(f.origins), np.stack(f.axes)
        if soa:
            return Rs, ps, axes
        return Rs.transpose(3, 0, 1, 2), ps.transpose(2, 0, 1), axes.transpose(2, 0, 1)

    def joint_frames_batch(self, Q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``joint_frames`` for N configurations Q (N, n): origins (N, n, 3) and unit axes (N, n, 3),
        in the sensor frame (:meth:`Chain.forward`, no Python loop over samples)."""
        Q = np.atleast_2d(np.asarray(Q, dtype=float))
        if Q.shape[1] != self.model.nq:
            raise ValueError(f"configurations need {self.model.nq} values per row, got {Q.shape[1]}")
        f = self.chain().forward(np.ascontiguousarray(Q.T), coms=False)
        return np.stack(f.origins).transpose(2, 0, 1), np.stack(f.axes).transpose(2, 0, 1)

    # ------------------------------------------------------------------ dynamics
    def inverse_dynamics(self, q, v, a) -> np.ndarray:
        """Joint torques transmitted to the links, M(q)a + C(q,v)v + g(q) (no rotor inertia)."""
        return pin.rnea(self.model, self.data, *(np.asarray(x, dtype=float) for x in (q, v, a))).copy()

    def gravity_torque(self, q) -> np.ndarray:
        """g(q) (n,) N·m: the joint torques that hold the arm at rest in ``q`` (eq 2.6's gravity part)."""
        return pin.computeGeneralizedGravity(self.model, self.data, np.asarray(q, dtype=float)).copy()

    def mass_matrix(self, q) -> np.ndarray:
        """M(q) (n, n) kg·m², the joint-space inertia matrix (symmetric, no rotor inertia)."""
        M = pin.crba(self.model, self.data, np.asarray(q, dtype=float))
        return np.triu(M) + np.triu(M, 1).T

    def base_wrench(self, q, v, a, external: dict[str, np.ndarray] | None = None) -> np.ndarray:
        """Wrench (Fx,Fy,Fz,Mx,My,Mz) the arm exerts on the sensor, about the sensor centre.

        ``external`` maps a frame name to a force (3,) applied at that frame's origin, given in the
        sensor frame (e.g. a contact force the environment applies to the end effector).
        Computed by RNEA on a free-flyer rooted at the sensor (base at rest): the first six entries
        are the wrench the sensor applies to the arm, and the arm exerts its opposite (eq 2.7).
        """
        model, data = self.floating, self.floating_data
        qf = np.concatenate([[0, 0, 0, 0, 0, 0, 1.0], np.asarray(q, dtype=float)])
        vf = np.concatenate([np.zeros(6), np.asarray(v, dtype=float)])
        af = np.concatenate([np.zeros(6), np.asarray(a, dtype=float)])
        fext = None
        if external:
            pin.forwardKinematics(model, data, qf)
            pin.updateFramePlacements(model, data)
            fext = [pin.Force.Zero() for _ in range(model.njoints)]
            for frame, force in external.items():
                fid = model.getFrameId(frame)
                jid = model.frames[fid].parentJoint
                oMj = data.oMi[jid]
                point = data.oMf[fid].translation
                f_world = pin.Force(np.asarray(force, dtype=float), np.cross(point, force))
                fext[jid] += oMj.actInv(f_world)
        tau = pin.rnea(model, data, qf, vf, af) if fext is None else pin.rnea(model, data, qf, vf, af, fext)
        return -np.asarray(tau[:6]).copy()

    def base_wrench_affine(self, q, v=None) -> tuple[np.ndarray, np.ndarray]:
        """The base wrench as an affine function of the transmitted joint torques at (q, v): (c, K) with

            base_wrench(q, v, a(tau)) = c - K tau,   a(tau) = M(q)^-1 (tau - C(q, v) v - g(q)),

        c (6,) and K (6, n) about the sensor centre, sensor axes (v = None: at rest). From the free-flyer
        model rooted at the sensor (base at rest): its joint-space inertia couples the base and the joints,
        base wrench = -(M_bj a + h_b), and the joints obey M a + h_j = tau, so K = M_bj M^-1 and
        c = K h_j - h_b. With |tau_i| bounded (effort limits) this bounds what the arm's own motion can
        put on the sensor (ft_estimator.plausibility).
        """
        n = self.model.nq
        model, data = self.floating, self.floating_data
        qf = np.concatenate([[0, 0, 0, 0, 0, 0, 1.0], np.asarray(q, dtype=float)])
        vf = np.zeros(6 + n) if v is None else np.concatenate([np.zeros(6), np.asarray(v, dtype=float)])
        M = pin.crba(model, data, qf)  # upper triangle filled
        h = pin.nonLinearEffects(model, data, qf, vf)
        Mjj = np.array(M[6:, 6:])
        lower = np.tril_indices(n, -1)
        Mjj[lower] = Mjj.T[lower]  # the symmetric lower half
        K = np.linalg.solve(Mjj, M[:6, 6:].T).T  # M_bj M_jj^-1 (M_jj symmetric)
        return K @ h[6:] - h[:6], K

    def reach(self) -> float:
        """m, an upper bound of the distance from the sensor centre of any point of the arm's frames and
        centres of mass, in every configuration: the distance to joint 1's origin plus, body by body, the
        largest distance of that body's frames, centre of mass and next joint from its joint's origin
        (these are constant for a chain of revolute joints)."""
        model, data = self.model, self.data
        q0 = pin.neutral(model)
        pin.forwardKinematics(model, data, q0)
        pin.updateFramePlacements(model, data)
        origins = [data.oMi[j].translation for j in range(model.njoints)]
        extent = [0.0] * model.njoints  # per joint: its body's largest extent from its origin
        for j in range(1, model.njoints):
            extent[j] = float(np.linalg.norm(model.inertias[j].lever))
            if j + 1 < model.njoints:
                extent[j] = max(extent[j], float(np.linalg.norm(origins[j + 1] - origins[j])))
        for f in model.frames:
            j = f.parentJoint
            if j > 0:
                extent[j] = max(extent[j], float(np.linalg.norm(data.oMf[model.getFrameId(f.name)].translation
                                                                 - origins[j])))
        s = data.oMf[self._sensor_id].translation
        return float(np.linalg.norm(origins[1] - s) + sum(extent[1:]))

    # ------------------------------------------------- per-body loads (ft_estimator)
    def body_loads(self, q, v=None, a=None) -> np.ndarray:
        """Wrench each body loads its support with: its weight minus the rate of change of its momentum.

        Rows: 0 = the sensor's own body (pedestal, at rest), 1..n = the moving bodies in joint order;
        columns (F, M) about the sensor centre, sensor axes. Per body j this is m_j g - W_dyn_j of
        thesis eqs 2.6 and 2.8 (W_dyn_j = (m_j dV_Gj/dt, I_j dw_j/dt + w_j x I_j w_j) moved to the
        sensor centre). The rows sum to ``base_wrench(q, v, a)``; v = a = None means at rest (weights).
        """
        n = self.model.nq
        model, data = self.floating, self.floating_data
        qf = np.concatenate([[0, 0, 0, 0, 0, 0, 1.0], np.asarray(q, dtype=float)])
        vf = np.zeros(6 + n) if v is None else np.concatenate([np.zeros(6), np.asarray(v, dtype=float)])
        af = np.zeros(6 + n) if a is None else np.concatenate([np.zeros(6), np.asarray(a, dtype=float)])
        pin.forwardKinematics(model, data, qf, vf, af)
        gravity = model.gravity
        out = np.empty((model.njoints - 1, 6))
        for k in range(1, model.njoints):
            inertia, oMi, vk = model.inertias[k], data.oMi[k], data.v[k]
            f = inertia * (data.a[k] - oMi.actInv(gravity)) + vk.cross(inertia * vk)
            fw = oMi.act(f)
            out[k - 1, :3] = -fw.linear
            out[k - 1, 3:] = -fw.angular
        return out

    def set_link_inertia(self, link: str, mass: float, com, inertia) -> None:
        """Replace the URDF <inertial> of ``link`` by identified values, in both models.

        ``com`` (3,) m in the link frame; ``inertia`` (ixx, ixy, ixz, iyy, iyz, izz) kg·m² about the
        COM in link-frame axes. Fixed links are merged into the body that carries them, so the
        difference (new - old) is added to that body. ``link`` may be the pedestal ``base_ft_sensor``.
        """
        if not hasattr(self, "_link_inertias"):
            self._link_inertias = _urdf_link_inertias(ET.fromstring(self.urdf_xml))
        if link not in self._link_inertias:
            raise ValueError(f"'{link}' is not a link of {self.source}; links: {sorted(self._link_inertias)}")
        ixx, ixy, ixz, iyy, iyz, izz = (float(x) for x in inertia)
        tensor = np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])
        new = pin.Inertia(float(mass), np.asarray(com, dtype=float), tensor)
        delta = new.toDynamicParameters() - self._link_inertias[link].toDynamicParameters()
        for model in (self.model, self.floating):
            if not model.existFrame(link, pin.FrameType.BODY):
                continue
            frame = model.frames[model.getFrameId(link, pin.FrameType.BODY)]
            body = model.inertias[frame.parentJoint].toDynamicParameters()
            moved = frame.placement.act(pin.Inertia.FromDynamicParameters(delta)).toDynamicParameters()
            model.inertias[frame.parentJoint] = pin.Inertia.FromDynamicParameters(body + moved)
        self._link_inertias[link] = new


def _urdf_link_inertias(root: ET.Element) -> dict[str, pin.Inertia]:
    """Each URDF link's <inertial> as a Pinocchio inertia in the link frame (zero if absent)."""
    out = {}
    for link in root.findall("link"):
        inertial = link.find("inertial")
        if inertial is None:
            out[link.get("name")] = pin.Inertia.Zero()
            continue
        origin = inertial.find("origin")
        xyz = np.array([float(x) for x in (origin.get("xyz", "0 0 0") if origin is not None else "0 0 0").split()])
        rpy = np.array([float(x) for x in (origin.get("rpy", "0 0 0") if origin is not None else "0 0 0").split()])
        attrs = {k: float(inertial.find("inertia").get(k, 0.0)) for k in ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")}
        tensor = np.array([[attrs["ixx"], attrs["ixy"], attrs["ixz"]],
                           [attrs["ixy"], attrs["iyy"], attrs["iyz"]],
                           [attrs["ixz"], attrs["iyz"], attrs["izz"]]])
        R = pin.rpy.rpyToMatrix(rpy)
        out[link.get("name")] = pin.Inertia(float(inertial.find("mass").get("value")), xyz, R @ tensor @ R.T)
    return out
