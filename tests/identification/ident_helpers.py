"""Helpers of the identification tests: models and (slow) simulator experiments, cached."""
from __future__ import annotations

import numpy as np

from arm_description import urdf_path
from arm_description.model import ArmModel

_CACHE: dict = {}


def model_of(robot: str) -> ArmModel:
    return ArmModel.from_urdf(urdf_path(robot))


def inertial_data(friction: bool):
    """The thesis inertial experiment on the simulator (cached per friction setting)."""
    key = ("inertial", friction)
    if key not in _CACHE:
        from experiments.ident_thesis import inertial_experiment

        _CACHE[key] = inertial_experiment(friction=friction)
    return _CACHE[key]


def rel(a, b) -> float:
    a, b = np.asarray(a, float), np.asarray(b, float)
    return float(np.abs(a - b).max() / max(np.abs(b).max(), 1e-300))


def synthetic_motion(model, traj, duration: float, T: float = 0.008, noise=None, seed: int = 0,
                     offset=None):
    """Point samples of the exact base wrench (Pinocchio RNEA on the URDF) along an analytic
    trajectory, with seeded white sensor noise (per axis) and a sensor offset: (dataset, truth)."""
    from identification.data import Dataset

    t = np.arange(0.0, duration, T)
    q, qd, qdd = traj(t)
    W = np.array([model.base_wrench(a, b, c) for a, b, c in zip(q, qd, qdd)])
    truth = W.copy()
    if offset is not None:
        W = W + np.asarray(offset, float)
    if noise is not None:
        W = W + np.random.default_rng(seed).normal(0.0, 1.0, W.shape) * np.asarray(noise, float)
    return Dataset(t, model.joint_names, q, W, qd, source="synthetic"), truth


def oracle_model(urdf: str, links: dict, sensor_frame: str = "base_ft_sensor"):
    """An independent Pinocchio model of the part of ``urdf`` above the sensor, every link's
    <inertial> replaced by the ``links`` of a written parameter file (mass, COM, inertia about the
    COM in link axes: the URDF form), rooted at the sensor on a free flyer. Built from the XML with
    ElementTree and Pinocchio only, none of the identification code."""
    import xml.etree.ElementTree as ET

    import pinocchio as pin

    root = ET.fromstring(open(urdf).read())
    parent = {j.find("child").get("link"): j for j in root.findall("joint")}
    keep = {sensor_frame}
    changed = True
    while changed:
        changed = False
        for j in root.findall("joint"):
            child = j.find("child").get("link")
            if j.find("parent").get("link") in keep and child not in keep:
                keep.add(child)
                changed = True
    for link in list(root.findall("link")):
        if link.get("name") not in keep:
            root.remove(link)
    for j in list(root.findall("joint")):
        if j.find("child").get("link") not in keep or j is parent.get(sensor_frame):
            root.remove(j)
    for link in root.findall("link"):
        entry = links.get(link.get("name"))
        if entry is None:
            continue
        for old in link.findall("inertial"):
            link.remove(old)
        inertial = ET.SubElement(link, "inertial")
        ET.SubElement(inertial, "origin", xyz=" ".join(repr(float(x)) for x in entry["com"]), rpy="0 0 0")
        ET.SubElement(inertial, "mass", value=repr(float(entry["mass"])))
        ixx, ixy, ixz, iyy, iyz, izz = (repr(float(x)) for x in entry["inertia"])
        ET.SubElement(inertial, "inertia", ixx=ixx, ixy=ixy, ixz=ixz, iyy=iyy, iyz=iyz, izz=izz)
    return pin.buildModelFromXML(ET.tostring(root, encoding="unicode"), pin.JointModelFreeFlyer())


def oracle_wrench(pmodel, q, qd, qdd) -> np.ndarray:
    """(N, 6) wrench the arm exerts on the sensor (the opposite of RNEA's free-flyer wrench)."""
    import pinocchio as pin

    data = pmodel.createData()
    out = np.empty((len(q), 6))
    for k in range(len(q)):
        qf = np.concatenate([[0, 0, 0, 0, 0, 0, 1.0], q[k]])
        vf = np.concatenate([np.zeros(6), qd[k]])
        af = np.concatenate([np.zeros(6), qdd[k]])
        out[k] = -np.asarray(pin.rnea(pmodel, data, qf, vf, af)[:6])
    return out
