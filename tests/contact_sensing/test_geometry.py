"""Collision geometry from the URDF and the line queries of contact isolation."""
from __future__ import annotations

import struct

import numpy as np
import pytest

from arm_description import urdf_path
from arm_description.model import ArmModel
from contact_sensing.geometry import (ArmGeometry, Shape, distance_to_point, line_interval, mesh_bounds,
                                      parse_collisions, sample_surface, surface_normal)


def _shapes():
    rng = np.random.default_rng(3)
    for kind, size in (("box", [0.3, 0.1, 0.2]), ("cylinder", [0.05, 0.4, 0.0]), ("sphere", [0.07, 0, 0])):
        A = np.linalg.qr(rng.normal(size=(3, 3)))[0]
        R = A * np.sign(np.linalg.det(A))
        yield Shape("l", 1, kind, np.array(size, float), np.eye(3), np.zeros(3)), R, rng.normal(size=3) * 0.2


@pytest.mark.parametrize("index", [0, 1, 2])
def test_line_interval_matches_a_dense_scan_of_the_distance(index):
    shape, R, c = list(_shapes())[index]
    rng = np.random.default_rng(10 + index)
    hits = 0
    for _ in range(200):
        u = rng.normal(size=3)
        u /= np.linalg.norm(u)
        p0 = c + rng.normal(size=3) * 0.1
        s = np.linspace(-2, 2, 40001)
        inside = distance_to_point(shape, R, c, p0 + s[:, None] * u) == 0.0
        got = line_interval(shape, R, c, p0, u)
        if not inside.any():
            assert got is None
            continue
        hits += 1
        assert got is not None
        assert got[0] == pytest.approx(s[inside][0], abs=2e-4)
        assert got[1] == pytest.approx(s[inside][-1], abs=2e-4)
    assert hits > 20


@pytest.mark.parametrize("index", [0, 1, 2])
def test_surface_samples_lie_on_the_surface_with_an_outward_normal(index):
    shape, R, c = list(_shapes())[index]
    rng = np.random.default_rng(4)
    for _ in range(100):
        x = c + R @ sample_surface(shape, rng)  # shape.origin = 0, rotation = I: local = body frame
        n = surface_normal(shape, R, c, x)
        assert distance_to_point(shape, R, c, x[None])[0] < 1e-12
        assert distance_to_point(shape, R, c, (x + 1e-3 * n)[None])[0] == pytest.approx(1e-3, rel=1e-6)


def test_the_arms_urdfs_have_collision_geometry_on_every_moving_link():
    for robot, n in (("puma550", 5), ("titan2", 6)):
        model = ArmModel.from_urdf(urdf_path(robot))
        geometry = ArmGeometry(model)
        bodies = {geometry.link_body(link) for link in geometry.links}
        assert bodies == set(range(1, n + 1)), robot
        assert "tool0" in geometry.end_effector and f"link_{n}" in geometry.end_effector


def _binary_stl(path, triangles):
    with open(path, "wb") as f:
        f.write(b"\0" * 80 + struct.pack("<I", len(triangles)))
        for tri in triangles:
            f.write(struct.pack("<12fH", 0, 0, 0, *np.ravel(tri), 0))


def test_a_mesh_is_its_bounding_box_and_a_bad_one_is_named(tmp_path):
    tri = [[[0, 0, 0], [1, 0, 0], [0, 2, 0]], [[0, 0, -1], [0.5, 0.5, 3], [1, 2, 0]]]
    _binary_stl(tmp_path / "m.stl", tri)
    lo, hi = mesh_bounds(tmp_path / "m.stl")
    assert lo.tolist() == [0, 0, -1] and hi.tolist() == [1, 2, 3]
    urdf = f"""<robot name="r"><link name="a"><collision><origin xyz="1 0 0"/>
      <geometry><mesh filename="{tmp_path}/m.stl" scale="2 1 1"/></geometry></collision></link></robot>"""
    (kind, size, R, p), = parse_collisions(urdf)["a"]
    assert kind == "box" and size.tolist() == [2, 2, 4] and p.tolist() == [2, 1, 1]
    bad = urdf.replace("m.stl", "missing.stl")
    with pytest.raises(ValueError, match="link 'a' collision 0: mesh .*missing.stl"):
        parse_collisions(bad, "r.urdf")
    with pytest.raises(ValueError, match="box size"):
        parse_collisions('<robot name="r"><link name="a"><collision><geometry><box size="1 2"/></geometry>'
                         '</collision></link></robot>')
