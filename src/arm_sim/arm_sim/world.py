"""The PyBullet world: an arm from its URDF standing on a base force/torque sensor.

Physics per step (semi-implicit Euler at ``physics_dt``):
- actuator torque and joint friction act together: friction is a PyBullet velocity motor with target
  0 whose force limit is the friction magnitude F(|v|), so a joint at rest stays at rest until the
  torque that would move it exceeds F(0) (true stiction), and a sliding joint feels exactly F(|v|);
- reflected rotor inertia J (URDF <transmission>) sits on the actuator side of the joint: the torque
  transmitted to the links is tau_act - friction - J·qdd. It is applied by solving
  (M + J) qdd = tau_act - h - friction for the sliding joints before the step (joints at rest are
  held by stiction, qdd = 0), which is exact whenever the stick/slip state does not change in the step;
- the base wrench is the wrench the support must transmit for the step's motion: RNEA of PyBullet's
  own inverse dynamics on a twin of the arm in which the sensor's fixed joint is replaced by six
  virtual joints (Px, Py, Pz, Rx, Ry, Rz at the sensor centre). PyBullet 3.2.7's own joint reaction
  readout (enableJointForceTorqueSensor) is wrong for moving links (bullet3 issues #4451, #2966:
  about 0.5 % error at 1 rad/s here), so it is not used.
Everything returned is in the sensor frame: positions m, forces N, moments N·m about the sensor centre.
"""
from __future__ import annotations

import tempfile
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pybullet as pb
from numpy.linalg import _umath_linalg

SENSOR_JOINT = "base_ft_sensor_joint"
HOLD_SPEED = 1e-6  # rad/s: below this a joint counts as held by stiction for the rotor-inertia solve
_Z6 = [0.0] * 6  # the six virtual joints of the twin are held at 0
_ZERO3 = np.zeros(3)
_ZERO3.flags.writeable = False
_VIRTUAL = (("px", "prismatic", "1 0 0"), ("py", "prismatic", "0 1 0"), ("pz", "prismatic", "0 0 1"),
            ("rx", "revolute", "1 0 0"), ("ry", "revolute", "0 1 0"), ("rz", "revolute", "0 0 1"))


@dataclass(frozen=True)
class StepResult:
    """Ground truth of one physics step, taken at the state the step started from."""

    q: np.ndarray  # rad, state after the step
    v: np.ndarray  # rad/s, state after the step
    a: np.ndarray  # rad/s², acceleration during the step
    base_wrench: np.ndarray  # (F, M) the arm exerts on the sensor during the step
    transmitted: np.ndarray  # N·m, torque each joint transmitted to its link (actuator - friction - J·qdd)
    friction: np.ndarray  # N·m, friction torque acting on each joint (signed)
    contact_force: np.ndarray  # N, force the surface applied to the contact point


def _solve(A: np.ndarray, b: np.ndarray) -> np.ndarray:
    """x with A x = b for one vector: the LAPACK gufunc ``np.linalg.solve`` calls, without its ~8 us
    of Python wrapping per call (same routine, so the same bits; A is never singular here)."""
    return _umath_linalg.solve1(A, b, signature="dd->d")


def _cross(a, b) -> np.ndarray:
    """3-vector cross product (np.cross costs ~30 us per call, too slow per physics step)."""
    return np.array([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]])


def _twin_urdf(root: ET.Element, sensor_joint: str) -> str:
    """The same URDF with the sensor's fixed joint replaced by six virtual joints (no mass)."""
    root = ET.fromstring(ET.tostring(root))
    joint = next((j for j in root.findall("joint") if j.get("name") == sensor_joint), None)
    if joint is None or joint.get("type") != "fixed":
        raise ValueError(f"URDF has no fixed joint '{sensor_joint}' between the world plate and the robot")
    parent, child = joint.find("parent").get("link"), joint.find("child").get("link")
    origin = joint.find("origin")
    root.remove(joint)
    prev = parent
    for k, (name, kind, axis) in enumerate(_VIRTUAL):
        link = child if k == len(_VIRTUAL) - 1 else f"_virtual_{name}"
        if link != child:
            inertial = ET.SubElement(ET.SubElement(root, "link", name=link), "inertial")
            ET.SubElement(inertial, "mass", value="0")
            ET.SubElement(inertial, "inertia", ixx="0", iyy="0", izz="0", ixy="0", ixz="0", iyz="0")
        vj = ET.SubElement(root, "joint", name=f"_virtual_{name}_joint", type=kind)
        ET.SubElement(vj, "parent", link=prev)
        ET.SubElement(vj, "child", link=link)
        if k == 0 and origin is not None:
            vj.append(origin)
        ET.SubElement(vj, "axis", xyz=axis)
        ET.SubElement(vj, "limit", lower="-1", upper="1", effort="0", velocity="0")
        prev = link
    return ET.tostring(root, encoding="unicode")


class ArmWorld:
    """One arm in a PyBullet DIRECT world, stepped by torque with friction, rotor inertia, contact."""

    def __init__(self, urdf_path: str | Path, joint_names: list[str], rotor_inertia: np.ndarray,
                 physics_dt: float = 1e-3, gravity: float = 9.81, tool_link: str = "tool0",
                 payload_link: str = "payload"):
        self.dt = physics_dt
        self.client = pb.connect(pb.DIRECT)
        # The twin lives in a world of its own that is never stepped: it only answers inverse dynamics.
        self.twin_client = pb.connect(pb.DIRECT)
        self._gravity = gravity
        for client in (self.client, self.twin_client):
            pb.setGravity(0, 0, -gravity, physicsClientId=client)
        # Residual threshold 0 runs every solver iteration: the stiction motors then hold a joint
        # still to 1e-11 rad over 5 s (the default 1e-7 lets it creep by 1e-3 rad).
        pb.setPhysicsEngineParameter(fixedTimeStep=physics_dt, solverResidualThreshold=0.0,
                                     physicsClientId=self.client)
        flags = pb.URDF_USE_INERTIA_FROM_FILE
        self.body = pb.loadURDF(str(urdf_path), useFixedBase=True, flags=flags, physicsClientId=self.client)
        self._twin_root = ET.fromstring(_twin_urdf(ET.parse(urdf_path).getroot(), SENSOR_JOINT))
        self.twin = None
        index = {pb.getJointInfo(self.body, i, physicsClientId=self.client)[1].decode(): i
                 for i in range(pb.getNumJoints(self.body, physicsClientId=self.client))}
        self.joint_index = [index[n] for n in joint_names]
        self.sensor_link = index[SENSOR_JOINT]
        self.tool_link = index[f"{tool_link}_joint"] if f"{tool_link}_joint" in index else self._link(tool_link)
        self.payload_link = self._link(payload_link)
        self.payload_urdf_mass = pb.getDynamicsInfo(self.body, self.payload_link, physicsClientId=self.client)[0]
        self.n = len(joint_names)
        self.rotor_inertia = np.asarray(rotor_inertia, dtype=float)
        self._has_rotor = bool(np.any(self.rotor_inertia > 0))
        self._rotor_diag = np.diag(self.rotor_inertia)
        self._zeros = [0.0] * self.n
        self._zero_vec = np.zeros(self.n)
        self._state: tuple[np.ndarray, np.ndarray] | None = None
        for link in range(-1, pb.getNumJoints(self.body, physicsClientId=self.client)):
            pb.changeDynamics(self.body, link, linearDamping=0.0, angularDamping=0.0, jointDamping=0.0,
                              physicsClientId=self.client)
        pb.setJointMotorControlArray(self.body, self.joint_index, pb.VELOCITY_CONTROL,
                                     forces=[0.0] * self.n, physicsClientId=self.client)
        self._sensor_pose()
        self._payload_name = payload_link
        self._load_twin(0.0)

    def _link(self, name: str) -> int:
        for i in range(pb.getNumJoints(self.body, physicsClientId=self.client)):
            if pb.getJointInfo(self.body, i, physicsClientId=self.client)[12].decode() == name:
                return i
        raise ValueError(f"URDF has no link '{name}'")

    def _load_twin(self, payload: float) -> None:
        """(Re)load the inverse-dynamics twin with ``payload`` kg added to the payload link.

        PyBullet caches the tree it uses for calculateInverseDynamics when first called, so a mass
        change needs a fresh body rather than changeDynamics.
        """
        if self.twin is not None:
            # a world of its own again: removeBody leaves PyBullet's inverse-dynamics cache (keyed by the
            # body's address) behind, and a new body built where the old one was is answered with the old
            # masses (seen: a payload attached after a garbage collection ignored); a new server has none
            pb.disconnect(self.twin_client)
            self.twin_client = pb.connect(pb.DIRECT)
            pb.setGravity(0, 0, -self._gravity, physicsClientId=self.twin_client)
        root = ET.fromstring(ET.tostring(self._twin_root))
        link = next(lk for lk in root.findall("link") if lk.get("name") == self._payload_name)
        link.find("inertial/mass").set("value", repr(self.payload_urdf_mass + payload))
        with tempfile.NamedTemporaryFile("w", suffix=".urdf", delete=False) as f:
            f.write(ET.tostring(root, encoding="unicode"))
        self.twin = pb.loadURDF(f.name, useFixedBase=True, flags=pb.URDF_USE_INERTIA_FROM_FILE,
                                physicsClientId=self.twin_client)
        Path(f.name).unlink()

    def _sensor_pose(self) -> None:
        state = pb.getLinkState(self.body, self.sensor_link, computeForwardKinematics=True,
                                physicsClientId=self.client)
        self._sensor_pos = np.array(state[4])
        self._sensor_rot = np.array(pb.getMatrixFromQuaternion(state[5])).reshape(3, 3)

    def close(self) -> None:
        for client in (self.client, self.twin_client):
            if pb.isConnected(client):
                pb.disconnect(client)

    # ------------------------------------------------------------------ state
    def reset(self, q: np.ndarray, v: np.ndarray | None = None) -> None:
        v = np.zeros(self.n) if v is None else v
        for k, j in enumerate(self.joint_index):
            pb.resetJointState(self.body, j, float(q[k]), float(v[k]), physicsClientId=self.client)
        self._state = None

    def state(self) -> tuple[np.ndarray, np.ndarray]:
        """Joint positions (rad) and velocities (rad/s) now (cached between steps)."""
        if self._state is None:
            states = pb.getJointStates(self.body, self.joint_index, physicsClientId=self.client)
            self._state = (np.array([s[0] for s in states]), np.array([s[1] for s in states]))
        return self._state

    def tool_state(self) -> tuple[np.ndarray, np.ndarray]:
        """Position (m) and velocity (m/s) of the tool frame origin, in the sensor frame."""
        st = pb.getLinkState(self.body, self.tool_link, computeLinkVelocity=True,
                             computeForwardKinematics=True, physicsClientId=self.client)
        com, origin, w = np.array(st[0]), np.array(st[4]), np.array(st[7])
        vel = np.array(st[6]) + _cross(w, origin - com)
        R = self._sensor_rot
        return R.T @ (origin - self._sensor_pos), R.T @ vel

    def set_payload(self, mass: float) -> None:
        """Add a point mass (kg) at the payload link's origin to its URDF mass; 0 detaches it."""
        pb.changeDynamics(self.body, self.payload_link, mass=self.payload_urdf_mass + mass,
                          physicsClientId=self.client)
        self._load_twin(mass)

    # ------------------------------------------------------------------ dynamics
    def _twin_id(self, q, v, a) -> np.ndarray:
        z = _Z6
        return np.array(pb.calculateInverseDynamics(self.twin, z + list(q), z + list(v), z + list(a),
                                                    physicsClientId=self.twin_client))

    def _rotor_correction(self, q, v, tau, friction_mag) -> np.ndarray | None:
        """J·qdd for the sliding joints, from (M + J) qdd = tau - h - friction (see module doc);
        None when there is none (no rotor inertia, or every joint held).

        Held joints (|v| < HOLD_SPEED) get qdd = 0: their rows and columns are replaced by identity.
        """
        if not self._has_rotor:
            return None
        held = [abs(s) < HOLD_SPEED for s in v.tolist()]
        if all(held):
            return None
        A = np.array(pb.calculateMassMatrix(self.body, q.tolist(), physicsClientId=self.client))
        A += self._rotor_diag
        rhs = tau - self._twin_id(q, v, self._zeros)[6:] - friction_mag * np.sign(v)
        if held.count(False) == 1:
            # One sliding joint i: (M_ii + J_i) qdd_i = rhs_i, a division. LAPACK's LU of the
            # masked system below does exactly this division (tests/arm_sim/test_models.py), so
            # the shortcut changes no bit of the motion.
            i = held.index(False)
            correction = np.zeros(self.n)
            correction[i] = self.rotor_inertia[i] * (rhs[i] / A[i, i])
            return correction
        if any(held):
            held = np.array(held)
            A[held, :] = 0.0
            A[:, held] = 0.0
            A[held, held] = 1.0
            rhs[held] = 0.0
        return self.rotor_inertia * _solve(A, rhs)

    def step_static(self, q: np.ndarray) -> StepResult:
        """The ground truth of the arm held at rest at q (no step is taken)."""
        ident = self._twin_id(q, self._zeros, self._zeros)
        zero = np.zeros(self.n)
        return StepResult(q=np.array(q, dtype=float), v=zero, a=zero, base_wrench=-ident[:6],
                          transmitted=ident[6:], friction=zero, contact_force=np.zeros(3))

    def step(self, actuator_torque: np.ndarray, friction_fn, contact_force_fn=None,
             need_wrench: bool = True) -> StepResult:
        """Advance one physics step.

        ``friction_fn(v) -> magnitudes`` (N·m, >= 0) gives each joint's friction at velocities v;
        ``contact_force_fn(pos, vel) -> F`` (sensor frame) or None. Without ``need_wrench`` the
        base wrench (one inverse-dynamics call) is not computed and is returned as None.
        """
        q1, v1, a, wrench, applied, friction, force = self.advance(
            np.asarray(actuator_torque, dtype=float), friction_fn, contact_force_fn, need_wrench)
        return StepResult(q=q1, v=v1, a=a, base_wrench=wrench, transmitted=applied + friction,
                          friction=friction, contact_force=force)

    def link_index(self, name: str) -> int:
        """PyBullet's index of URDF link ``name`` (cached)."""
        cache = self.__dict__.setdefault("_link_cache", {})
        if name not in cache:
            cache[name] = self._link(name)
        return cache[name]

    def advance(self, tau: np.ndarray, friction_fn, contact_force_fn=None, need_wrench: bool = True,
                external=None):
        """:meth:`step` without building its StepResult (the simulator's inner loop): the tuple
        (q, v, a, base wrench or None, applied actuator torque, friction torque, contact force).

        ``external``: contacts on any link (:class:`arm_sim.contacts.Applied`: link, point and force
        in the sensor frame) applied during this step, their wrenches added to the base wrench."""
        q, v = self._state or self.state()
        friction_mag = np.asarray(friction_fn(v), dtype=float)
        correction = self._rotor_correction(q, v, tau, friction_mag)
        applied = tau if correction is None else tau - correction
        force = _ZERO3
        point = _ZERO3
        client = self.client
        if contact_force_fn is not None:
            point, vel = self.tool_state()
            force = contact_force_fn(point, vel)
            if np.any(force):
                R = self._sensor_rot
                pb.applyExternalForce(self.body, self.tool_link, list(R @ force),
                                      list(R @ point + self._sensor_pos), pb.WORLD_FRAME,
                                      physicsClientId=client)
        if external:
            R = self._sensor_rot
            for c in external:
                pb.applyExternalForce(self.body, self.link_index(c.link), list(R @ c.force),
                                      list(R @ c.point + self._sensor_pos), pb.WORLD_FRAME, physicsClientId=client)
        pb.setJointMotorControlArray(self.body, self.joint_index, pb.VELOCITY_CONTROL,
                                     targetVelocities=self._zeros, forces=friction_mag.tolist(),
                                     physicsClientId=client)
        pb.setJointMotorControlArray(self.body, self.joint_index, pb.TORQUE_CONTROL,
                                     forces=applied.tolist(), physicsClientId=client)
        pb.stepSimulation(physicsClientId=client)
        positions, velocities, _, motor = zip(*pb.getJointStates(self.body, self.joint_index,
                                                                 physicsClientId=client))
        q1 = np.array(positions)
        v1 = np.array(velocities)
        friction = np.array(motor)
        self._state = (q1, v1)
        a = (v1 - v) / self.dt
        wrench = None
        if need_wrench:
            wrench = -self._twin_id(q, v, a)[:6]
            if contact_force_fn is not None:
                wrench += np.concatenate([force, _cross(point, force)])
            if external:
                for c in external:
                    wrench += np.concatenate([c.force, _cross(c.point, c.force)])
        return q1, v1, a, wrench, applied, friction, force
