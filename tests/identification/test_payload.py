"""Payload estimation from the base wrench (identification.payload): at rest mass within 1 % and COM
within 5 mm, in motion mass within 5 % (issue 14), with sensor noise 0.5 N / 0.05 N·m (seeded), on
the PUMA and the Titan II. The data: the exact base wrench of the loaded arm (Pinocchio RNEA on the
URDF with the load added to the last link), a sensor offset, seeded white noise."""
from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from ident_helpers import model_of
from identification.payload import (PayloadError, PayloadRegressor, estimate_motion, estimate_static,
                                    sensor_offset, wrench_change)

NOISE = np.array([0.5, 0.5, 0.5, 0.05, 0.05, 0.05])
OFFSET = np.array([3.0, -2.0, 5.0, 0.4, -0.3, 0.2])
# robot -> (mass kg, COM in tool0 m, inertia about the COM in tool0 axes kg·m²): a gripper-sized load
# on the PUMA (2.5 kg), the thesis' 210 N load on the Titan II (21.41 kg)
LOADS = {"puma550": (2.5, [0.02, -0.03, 0.06], np.diag([0.004, 0.005, 0.003])),
         "titan2": (21.41, [0.05, 0.04, 0.12], np.diag([0.15, 0.2, 0.1]))}


def loaded(robot: str):
    """(unloaded model, loaded model, (mass, com, inertia)) of ``robot`` with its LOADS entry in tool0."""
    base, heavy = model_of(robot), model_of(robot)
    m, com, inertia = LOADS[robot]
    pm = heavy.model
    f = pm.frames[pm.getFrameId("tool0")]
    body = f.placement.act(pin.Inertia(m, np.asarray(com, float), inertia))  # tool0 -> body frame
    heavy.set_body_inertia(heavy.nq - 1, pm.inertias[heavy.nq] + body)
    return base, heavy, (m, np.asarray(com, float), inertia)


def rest(model, Q, samples: int, rng) -> np.ndarray:
    """Mean of ``samples`` noisy readings (offset included) at rest at each pose."""
    z = np.zeros(model.nq)
    W = np.array([model.base_wrench(q, z, z) for q in Q]) + OFFSET
    return W + rng.normal(0.0, 1.0, W.shape) * NOISE / np.sqrt(samples)


def poses(model, count: int, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    lo = np.array([j.lower for j in model.joints])
    hi = np.array([j.upper for j in model.joints])
    mid, half = (lo + hi) / 2, (hi - lo) / 2
    return mid + 0.6 * half * rng.uniform(-1, 1, (count, model.nq))


@pytest.mark.parametrize("robot", ["puma550", "titan2"])
def test_static_several_poses(robot):
    base, heavy, (m, com, _) = loaded(robot)
    rng = np.random.default_rng(3)
    Q = poses(base, 6, seed=4)
    # the reference is read unloaded at the same poses, then the load is grasped: 1 s of samples per pose
    dW = wrench_change(base, Q, rest(heavy, Q, 125, rng), Q, rest(base, Q, 125, rng))
    est = estimate_static(base, Q, dW)
    assert est.observed == 3
    assert abs(est.mass - m) / m < 0.01, est.mass
    assert np.linalg.norm(est.com - com) < 0.005, (est.com, com)
    # the estimate is from the data, not from the prior: a wrong prior changes nothing
    other = estimate_static(base, Q, dW, com_prior=(0.3, 0.3, 0.3))
    assert np.allclose(other.com, est.com, atol=1e-9)


@pytest.mark.parametrize("robot", ["puma550", "titan2"])
def test_static_one_pose_known_structure(robot):
    """One pose: mass and the COM normal to gravity from the data, the rest from the prior; a reference
    read at another pose is corrected by the model."""
    base, heavy, (m, com, _) = loaded(robot)
    rng = np.random.default_rng(5)
    q = poses(base, 1, seed=6)
    q_ref = q + 0.02  # the arm sagged a little under the load
    dW = wrench_change(base, q, rest(heavy, q, 250, rng), q_ref, rest(base, q_ref, 250, rng))
    prior = com.copy()
    reg = PayloadRegressor(base)
    # gravity in tool0 axes at the pose: the one direction a single pose cannot see
    R = base.frame_placement(q[0], "tool0").rotation
    g = R.T @ (base.sensor_from_world().rotation @ base.gravity)
    g /= np.linalg.norm(g)
    prior = prior + 0.1 * g  # the prior is 10 cm off along gravity
    est = estimate_static(base, q, dW, com_prior=prior)
    assert est.observed == 2
    assert abs(est.mass - m) / m < 0.01
    err = est.com - com
    normal = err - (err @ g) * g
    assert np.linalg.norm(normal) < 0.005, err
    assert abs(err @ g - 0.1) < 0.005  # along gravity: the prior's
    assert reg.frame == "tool0"


def excitation(model, seed: int):
    """Sums of sines on every joint about a mid pose (about 30 deg/s peak)."""
    rng = np.random.default_rng(seed)
    q0 = poses(model, 1, seed)[0]
    amp = rng.uniform(0.2, 0.4, model.nq)
    freq = rng.uniform(0.15, 0.4, model.nq)
    phase = rng.uniform(0, 2 * np.pi, model.nq)

    def traj(t):
        t = np.asarray(t)[:, None]
        arg = 2 * np.pi * freq * t + phase
        return (q0 + amp * np.sin(arg), amp * 2 * np.pi * freq * np.cos(arg),
                -amp * (2 * np.pi * freq) ** 2 * np.sin(arg))
    return traj


@pytest.mark.parametrize("robot", ["puma550", "titan2"])
def test_motion(robot):
    base, heavy, (m, com, inertia) = loaded(robot)
    rng = np.random.default_rng(7)
    T = 0.008 if robot == "puma550" else 0.007
    # the sensor offset from one second at rest, unloaded, before the grasp
    q_ref = poses(base, 1, seed=8)
    offset = sensor_offset(base, q_ref, rest(base, q_ref, 125, rng))
    t = np.arange(0.0, 12.0, T)
    q, qd, qdd = excitation(base, seed=9)(t)
    W = np.array([heavy.base_wrench(a, b, c) for a, b, c in zip(q, qd, qdd)]) + OFFSET
    W += rng.normal(0.0, 1.0, W.shape) * NOISE
    est = estimate_motion(base, t, q, qd, W, offset=offset, sampling="point")
    assert abs(est.mass - m) / m < 0.05, est.mass
    assert np.linalg.norm(est.com - com) < 0.01, (est.com, com)
    assert est.inertia is not None and est.inertia.shape == (3, 3)
    if robot == "titan2":  # the 21 kg load's inertia is seen (the PUMA's 2.5 kg one is near the noise)
        assert np.abs(est.inertia - inertia).max() < 0.1 * np.abs(inertia).max(), est.inertia
    # the motion matters: the static fit on the same samples (the arm's dynamics ignored) is far off
    dW = W - offset - np.array([base.base_wrench(a, 0 * a, 0 * a) for a in q])
    static = estimate_static(base, q, dW)
    assert np.linalg.norm(static.com - com) > 0.02, static.com
    mass_only = estimate_motion(base, t, q, qd, W, offset=offset, sampling="point", inertia=False)
    assert abs(mass_only.mass - m) / m < 0.05


def test_bad_input_is_one_clear_error():
    base = model_of("puma550")
    with pytest.raises(PayloadError, match="positions"):
        estimate_static(base, np.zeros((2, 3)), np.zeros((2, 6)))
    with pytest.raises(PayloadError, match="no load"):
        estimate_static(base, np.zeros((1, base.nq)), np.zeros((1, 6)))
    with pytest.raises(PayloadError, match="frame"):
        PayloadRegressor(base, "link_1")


def test_accepted_payload_enters_the_gravity_torque_and_replaces_the_last():
    """ArmModel.set_payload (what basesense_ros.payload applies from the nodes' payload.* parameters)."""
    from basesense_ros.payload import apply_payload, payload_params

    base, model = model_of("titan2"), model_of("titan2")
    q = np.array([0.0, -0.3, -1.2, 0.0, 0.3, 0.0])
    defaults = {p.name: p.default for p in payload_params()}
    apply_payload(model, defaults)  # the defaults: no payload
    assert np.allclose(model.gravity_torque(q), base.gravity_torque(q))
    values = {**defaults, "payload.mass": 21.41, "payload.com": [0.0, 0.1, 0.0]}
    apply_payload(model, values)
    apply_payload(model, values)  # a second accept replaces, it does not add
    ref = model_of("titan2")
    ref.add_point_mass("tool0", 21.41, (0.0, 0.1, 0.0))
    assert np.allclose(model.gravity_torque(q), ref.gravity_torque(q), atol=1e-9)
    assert not np.allclose(model.gravity_torque(q), base.gravity_torque(q), atol=1.0)
    apply_payload(model, defaults)
    assert np.allclose(model.gravity_torque(q), base.gravity_torque(q), atol=1e-9)
    with pytest.raises(ValueError, match="frame"):
        apply_payload(model, {**values, "payload.frame": "nowhere"})


def test_rest_payload_stream():
    """RestPayload (the payload node's library side): reference at rest, the loaded arm's stops, the estimate."""
    from identification.payload import RestPayload

    base, heavy, (m, com, _) = loaded("puma550")
    rng = np.random.default_rng(11)
    z = np.zeros(base.nq)
    live = RestPayload(base, rest_time=0.5)
    T, t = 0.008, 0.0
    q_a = poses(base, 1, seed=12)[0]
    for k in range(100):  # unloaded at rest: the reference
        t = k * T
        live.add(t, q_a, base.base_wrench(q_a, z, z) + OFFSET + rng.normal(0, 1, 6) * NOISE)
    assert live.estimate() is None and live.capture_reference() is not None
    for q in poses(base, 3, seed=13):  # loaded, at rest at three poses (1 s each), moving in between
        for k in range(20):
            t += T
            assert not live.add(t, q * k / 20, heavy.base_wrench(q * k / 20, z, z) + OFFSET)
        for k in range(125):
            t += T
            live.add(t, q, heavy.base_wrench(q, z, z) + OFFSET + rng.normal(0, 1, 6) * NOISE)
    assert len(live.stops) == 3
    # the load arriving while the arm stays still: no stop from the windows across the change
    other = RestPayload(base, rest_time=0.5)
    for k in range(100):
        other.add(k * T, q_a, base.base_wrench(q_a, z, z) + rng.normal(0, 1, 6) * NOISE)
    other.capture_reference()
    for k in range(100, 350):  # 1.2 s still and unloaded after the reference, then the load arrives
        model = base if k < 250 else heavy
        other.add(k * T, q_a, model.base_wrench(q_a, z, z) + rng.normal(0, 1, 6) * NOISE)
    assert len(other.stops) == 2  # unloaded still, then loaded: the unloaded one shows no load
    assert abs(other.estimate().mass - m) / m < 0.01
    est = live.estimate()
    assert abs(est.mass - m) / m < 0.01 and np.linalg.norm(est.com - com) < 0.005
    live.reset()
    assert live.reference is None and live.estimate() is None
