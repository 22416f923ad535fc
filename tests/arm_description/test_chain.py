"""arm_description.chain (the model vectorised over N samples) against the per-sample Pinocchio model:
forward kinematics, per-body loads, their sum (the base wrench) and the joint torques of the distal
loads (RNEA), for puma550, titan2 and testarm (skewed axes, offset joints), a payload and a tilted
world gravity included."""
import numpy as np
import pinocchio as pin
import pytest

from arm_description import urdf_path
from arm_description.model import ArmModel

ROBOTS = ["puma550", "titan2", "testarm"]


def _model(robot):
    return ArmModel.from_urdf(urdf_path(robot))


def _states(model, N=12, seed=0):
    rng = np.random.default_rng(seed)
    n = model.nq
    return rng.uniform(-2.5, 2.5, (N, n)), rng.normal(size=(N, n)) * 2, rng.normal(size=(N, n)) * 10


def _rel(a, b):
    return float(np.abs(np.asarray(a) - np.asarray(b)).max() / max(np.abs(np.asarray(b)).max(), 1e-300))


@pytest.mark.parametrize("robot", ROBOTS)
def test_forward_kinematics_is_pinocchios(robot):
    model = _model(robot)
    Q, _, _ = _states(model)
    chain = model.chain()
    f = chain.forward(np.ascontiguousarray(Q.T))
    s_inv = model.sensor_from_world()
    inertias = [model.model.inertias[k + 1] for k in range(model.nq)]
    for i, q in enumerate(Q):
        origins, axes = model.joint_frames(q)
        pin.forwardKinematics(model.model, model.data, q)
        for k, body in enumerate(chain.bodies):
            assert np.abs(f.origins[k][:, i] - origins[k]).max() < 1e-12
            assert np.abs(f.axes[k][:, i] - axes[k]).max() < 1e-12
            placement = s_inv * model.data.oMi[k + 1]
            assert np.abs(f.rotation(k, body.T)[:, :, i] - placement.rotation).max() < 1e-12
            assert np.abs(f.coms[k][:, i] - placement.act(inertias[k].lever)).max() < 1e-12
    # the public batch forms are the same kinematics, sample-first
    R, p, ax = model.body_placements_batch(Q)
    origins, axes = model.joint_frames_batch(Q)
    assert R.shape == (len(Q), model.nq, 3, 3) and p.shape == ax.shape == origins.shape == (len(Q), model.nq, 3)
    assert np.array_equal(origins, p) and np.array_equal(axes, ax)
    assert np.array_equal(R[:, 0], f.rotation(0, chain.bodies[0].T).transpose(2, 0, 1))
    with pytest.raises(ValueError, match=f"need {model.nq} values per row"):
        model.joint_frames_batch(np.zeros((3, model.nq + 1)))


@pytest.mark.parametrize("robot", ROBOTS)
def test_loads_base_wrench_and_joint_torques_are_pinocchios(robot):
    """Per body: weight and inertial load = ArmModel.body_loads; pedestal + all = base_wrench (eq 2.5);
    the distal loads projected on each joint (eq 2.10) + armature qdd = RNEA's torque."""
    model = _model(robot)
    model.add_point_mass(model.model.frames[-1].name, 0.8, (0.01, -0.02, 0.03))
    Q, V, A = _states(model, seed=1)
    chain = model.chain()
    f = chain.forward(np.ascontiguousarray(Q.T))
    weights = chain.weights(f, chain.g_sensor)
    inertial = chain.inertial(f, np.ascontiguousarray(V.T), np.ascontiguousarray(A.T))
    loads = [(w[0] + d[0], w[1] + d[1]) for w, d in zip(weights, inertial)]
    F = chain.pedestal[:3, None] + sum(l[0] for l in loads)
    M = chain.pedestal[3:, None] + sum(l[1] for l in loads)
    X, Fd, Md = [None] * chain.n, 0.0, 0.0
    for i in reversed(range(chain.n)):
        Fd, Md = Fd + loads[i][0], Md + loads[i][1]
        X[i] = (Fd, Md)
    tau = chain.joint_torques(f, X) + chain.armature[:, None] * A.T
    for i, (q, v, a) in enumerate(zip(Q, V, A)):
        expected = model.body_loads(q, v, a)
        assert _rel(chain.pedestal, expected[0]) < 1e-12
        got = np.array([np.concatenate([l[0][:, i], l[1][:, i]]) for l in loads])
        assert _rel(got, expected[1:]) < 1e-10
        assert _rel(np.concatenate([F[:, i], M[:, i]]), model.base_wrench(q, v, a)) < 1e-10
        assert _rel(tau[:, i], model.inverse_dynamics(q, v, a)) < 1e-10


def test_the_chain_is_read_from_the_model_at_call_time():
    """A tilted world gravity reaches g_fixed (RNEA's) but not g_sensor (base_wrench's), as in the
    per-sample model; a payload added after one chain() is in the next."""
    model = _model("testarm")
    before = model.chain()
    model.model.gravity = pin.Motion(np.array([1.5, -0.7, -9.6, 0.0, 0.0, 0.0]))
    model.add_point_mass("link_4", 0.7)
    after = model.chain()
    assert np.allclose(after.g_fixed, model.sensor_from_world().rotation @ model.gravity)
    assert np.array_equal(after.g_sensor, before.g_sensor)
    assert after.bodies[-1].mass == pytest.approx(before.bodies[-1].mass + 0.7)
    assert np.allclose(np.linalg.norm(model.joint_axes, axis=1), 1.0)


def test_body_placements_of_one_configuration_match_the_batch():
    """ArmModel.body_placements (Pinocchio, one sample) against body_placements_batch (the chain)."""
    rng = np.random.default_rng(2)
    for robot in ("puma550", "titan2", "testarm"):
        model = ArmModel.from_urdf(urdf_path(robot))
        for q in rng.normal(size=(5, model.nq)):
            R, p = model.body_placements(q)
            Rb, pb, _ = model.body_placements_batch(q[None])
            assert np.allclose(R, Rb[0], atol=1e-12) and np.allclose(p, pb[0], atol=1e-12)
