"""Unit tests of the simulator's component models against hand-computed values."""
import numpy as np
import pytest

from arm_sim.config import offline_config
from arm_sim.encoder import Encoder
from arm_sim.environment import Surface
from arm_sim.friction import CoulombViscousFriction, LorentzianFriction, NoFriction, make_friction
from arm_sim.hydraulics import ServoValve
from arm_sim.sensor_model import SensorModel
from arm_sim.simulator import ArmSimulator, validate_command


def test_lorentzian_friction_is_eq_2_12():
    f = LorentzianFriction()
    v = 0.01
    expected = 5.05 + 4.94 * v + 1.30 / (1 + (v / 0.0058) ** 2) + 0.466 / (1 + (v / 0.068) ** 2)
    assert f.magnitude(v) == pytest.approx(expected, rel=1e-15)
    assert f.magnitude(-v) == f.magnitude(v)
    # the stick-slip (negative-slope) regime spans up to about 1 deg/s (thesis Fig 2.6)
    assert f.magnitude(0.005) < f.magnitude(0.0) and f.magnitude(np.radians(1.0)) < f.magnitude(0.0)


def test_friction_factory_and_errors():
    assert make_friction("coulomb_viscous", [2.0, 1.0, 3.0]) == CoulombViscousFriction(2.0, 1.0, 3.0)
    assert make_friction("none", [0.0]) == NoFriction()
    with pytest.raises(ValueError, match="lorentzian friction takes 6 values"):
        make_friction("lorentzian", [1.0])
    with pytest.raises(ValueError, match="unknown friction model 'stiction'"):
        make_friction("stiction", [])
    cv = CoulombViscousFriction(2.0, 1.0, 3.0)
    assert cv.magnitude(0.0) == 3.0 and cv.magnitude(-0.5) == 2.5


def test_servo_valve_dead_band_and_lag():
    valve = ServoValve(np.array([10.0]), np.array([0.03]))
    assert valve.step(np.array([8.0]), 0.001)[0] == 0.0  # inside the dead band: no flow
    valve.reset()
    out = [valve.step(np.array([110.0]), 0.001)[0] for _ in range(30)]
    assert out[-1] == pytest.approx(100.0 * (1 - np.exp(-30 * 0.001 / 0.03)), rel=1e-12)  # one time constant
    assert ServoValve(np.array([5.0]), np.array([0.0])).step(np.array([-20.0]), 0.001)[0] == -15.0


def test_valve_pressure_flow_damping_is_the_linearised_valve():
    """valve.flow_pressure_damping B_v: T dtau/dt = u_db - B_v qdot - tau (arm_sim.hydraulics). At a steady joint
    speed the torque settles to the stall torque less B_v qdot, through the same lag; off (0) it is the lagged
    torque source bit for bit, whatever the velocity."""
    b, v, dt = 400.0, np.array([0.05]), 0.001
    valve = ServoValve(np.array([10.0]), np.array([0.03]), flow_pressure_damping=np.array([b]))
    assert valve.damped
    out = [valve.step(np.array([110.0]), dt, v)[0] for _ in range(30)]
    assert out[-1] == pytest.approx((100.0 - b * 0.05) * (1 - np.exp(-30 * dt / 0.03)), rel=1e-12)
    for _ in range(2000):
        tau = valve.step(np.array([110.0]), dt, v)[0]
    assert tau == pytest.approx(100.0 - b * 0.05, rel=1e-9)
    # inside the dead band the moving joint is braked by the valve: -B_v qdot
    for _ in range(2000):
        tau = valve.step(np.array([-8.0]), dt, -v)[0]
    assert tau == pytest.approx(b * 0.05, rel=1e-9)
    off, ref = ServoValve(np.array([10.0]), np.array([0.03])), ServoValve(np.array([10.0]), np.array([0.03]))
    assert not off.damped
    for k in range(50):
        assert off.step(np.array([50.0 + k]), dt, np.array([3.0]))[0] == ref.step(np.array([50.0 + k]), dt)[0]


def test_valve_damping_slows_the_driven_titan_joint():
    """In the simulator the option acts on the moving joint: 300 N·m above the holding command drive joint 3 of
    the Titan (config/titan2.yaml's friction: Coulomb 60, viscous 150 N·m·s/rad) at a terminal speed set by
    the valve's damping, 300 - 60 - (150 + B_v) v ~ 0 less the small Stribeck and gravity terms, where without
    it the joint still accelerates; B_v on joints 2-3 as experiments.titan_calibration sets it."""
    from experiments.paths import config_root

    b = 2000.0
    speed = {}
    for damping in (0.0, b):
        cfg, _ = offline_config(str(config_root() / "config" / "titan2.yaml"),
                                **{"valve.preload": True, "encoder_resolution": [0.0] * 6,
                                   "valve.flow_pressure_damping": [0.0, damping, damping, 0.0, 0.0, 0.0]})
        assert cfg.valve.flow_pressure_damping.tolist() == [0.0, damping, damping, 0.0, 0.0, 0.0]
        sim = ArmSimulator(cfg)
        s0 = sim.reset(cfg.initial_positions)
        cmd = cfg.valve.command_for(s0.transmitted) + np.array([0.0, 0.0, 300.0, 0.0, 0.0, 0.0])
        v = [float(sim.advance(cmd).true_velocity[2]) for _ in range(60)]
        speed[damping] = (v[-10], v[-1])
        sim.close()
    ceiling = (300.0 - 60.0) / (150.0 + b)  # rad/s, the terminal speed without Stribeck and gravity terms
    assert speed[b][1] == pytest.approx(speed[b][0], rel=0.01), speed  # terminal
    assert 0.8 * ceiling < speed[b][1] < ceiling, (speed, ceiling)
    assert speed[0.0][1] > 10 * ceiling, speed


def test_preloaded_valve_starts_holding_the_arm():
    """valve.preload: the Titan starts held against gravity by the valve (and the commands of the computation
    delay), so holding the command that produces the gravity torque keeps a frictionless arm at rest; from a
    zero-torque valve the same arm sags in the first valve time constants."""
    from experiments.paths import config_root

    frictionless = {f"friction.joint_{i}.model": "none" for i in range(1, 7)}
    moved = {}
    for preload in (True, False):
        cfg, _ = offline_config(str(config_root() / "config" / "titan2.yaml"), **frictionless,
                                **{"valve.preload": preload, "encoder_resolution": [0.0] * 6})
        sim = ArmSimulator(cfg)
        s0 = sim.reset(cfg.initial_positions)
        if preload:
            assert np.allclose(cfg.valve.torque, s0.transmitted)
        hold = cfg.valve.command_for(s0.transmitted)
        for _ in range(20):
            s = sim.advance(hold)
        moved[preload] = float(np.max(np.abs(s.true_position - cfg.initial_positions)))
        sim.close()
    assert moved[True] < 1e-6, moved
    assert moved[False] > 1e-3, moved


def test_encoder_quantizes_and_differences():
    enc = Encoder(np.array([0.01, 0.0]))
    q, v = enc.read(np.array([0.0149, 0.123456]), 0.008)
    assert q.tolist() == [0.01, 0.123456] and v.tolist() == [0.0, 0.0]
    q, v = enc.read(np.array([0.0351, 0.123456]), 0.008)
    assert q[0] == pytest.approx(0.04) and v[0] == pytest.approx(0.03 / 0.008)


def test_sensor_model_offset_drift_coupling_noise_and_bandwidth():
    C = np.eye(6)
    C[0, 1] = 0.02
    s = SensorModel(noise_sigma=np.zeros(6), offset=np.arange(6.0), drift_rate=np.full(6, 0.5),
                    coupling=C, seed=3)
    w = np.array([10.0, 20.0, 30.0, 1.0, 2.0, 3.0])
    for _ in range(10):
        s.filter(w, 0.1)
    assert np.allclose(s.read(), C @ w + np.arange(6.0) + 0.5 * 1.0)
    noisy = SensorModel(noise_sigma=np.full(6, 2.0), seed=9)
    noisy.filter(w, 0.001)
    a = np.array([noisy.read() for _ in range(4000)])
    assert np.allclose(a.std(axis=0), 2.0, rtol=0.06) and np.allclose(a.mean(axis=0), w, atol=0.2)
    again = SensorModel(noise_sigma=np.full(6, 2.0), seed=9)
    again.filter(w, 0.001)
    assert np.array_equal(again.read(), a[0]), "seeded"
    lp = SensorModel(bandwidth=10.0)
    lp.filter(np.zeros(6), 0.001)
    for _ in range(16):  # 16 ms = one time constant 1/(2 pi 10 Hz)
        lp.filter(np.ones(6), 0.001)
    assert lp.read()[0] == pytest.approx(1 - np.exp(-2 * np.pi * 10 * 0.016), rel=1e-9)
    with pytest.raises(ValueError, match="noise_sigma must have 6 values"):
        SensorModel(noise_sigma=np.zeros(3))


def test_surface_spring_damper_pushes_never_pulls():
    s = Surface(point=np.zeros(3), normal=np.array([0, 0, 2.0]), stiffness=50e3, damping=100.0, enabled=True)
    f = s.force(np.array([0.3, 0.1, -0.001]), np.array([0.0, 0.0, -0.01]))
    assert np.allclose(f, [0, 0, 50e3 * 0.001 + 100.0 * 0.01])  # eq 3.1
    assert not s.force(np.array([0, 0, 0.001]), np.zeros(3)).any()  # not in contact
    assert not s.force(np.array([0, 0, -1e-5]), np.array([0, 0, 1.0])).any()  # leaving fast: no pull
    s.enabled = False
    assert not s.force(np.array([0, 0, -0.01]), np.zeros(3)).any()


def test_command_validation_messages():
    assert validate_command([1, 2, 3], 3).tolist() == [1.0, 2.0, 3.0]
    with pytest.raises(ValueError, match="has 2 values, expected 3"):
        validate_command([1.0, 2.0], 3)
    with pytest.raises(ValueError, match=r"non-finite values at indices \[1\]"):
        validate_command([1.0, float("nan"), 0.0], 3)


def test_simulator_saturates_delays_and_is_deterministic():
    cfg, model = offline_config("config/puma550.yaml", **{"sensor.noise_sigma": [0.3] * 6, "seed": 4})
    runs = []
    for _ in range(2):
        sim = ArmSimulator(cfg)
        samples = [sim.advance(np.array([500.0, 0, 0, 0, 0])) for _ in range(5)]
        runs.append(samples)
        sim.close()
    assert runs[0][0].effort[0] == 0.0, "one period of command delay"
    assert runs[0][1].effort[0] == pytest.approx(97.6), "saturated at the URDF effort limit"
    for a, b in zip(*runs):
        assert np.array_equal(a.wrench, b.wrench) and np.array_equal(a.position, b.position)


def test_offline_config_rejects_bad_values():
    with pytest.raises(ValueError, match="unknown arm_sim parameters"):
        offline_config("config/puma550.yaml", **{"sensor.nois_sigma": [0.0] * 6})
    with pytest.raises(ValueError, match="control_period = 5.0 is above its maximum 1.0"):
        offline_config("config/puma550.yaml", control_period=5.0)
    with pytest.raises(ValueError, match="whole multiple"):
        offline_config("config/puma550.yaml", control_period=0.0085)


def test_one_sliding_joint_rotor_solve_is_the_division_lapack_does():
    """The rotor-inertia solve (M + J) qdd = rhs with every joint but one held takes a shortcut:
    qdd_i = rhs_i / (M_ii + J_i). It must be LAPACK's result to the bit (the stick-slip runs are
    chaotic: one ulp of difference grows into a different run), for mass matrices the arms reach."""
    import pybullet as pb

    from arm_sim.world import _solve

    rng = np.random.default_rng(5)
    for params in ("config/puma550.yaml", "config/titan2.yaml"):
        cfg, _ = offline_config(params)
        sim = ArmSimulator(cfg)
        world, n = sim.world, len(cfg.joint_names)
        for _ in range(300):
            q = rng.uniform(-2.0, 2.0, n)
            A = np.array(pb.calculateMassMatrix(world.body, q.tolist(), physicsClientId=world.client))
            A += np.diag(cfg.rotor_inertia)
            rhs = rng.normal(0.0, 30.0, n)
            i = int(rng.integers(n))
            masked, b = np.eye(n), np.zeros(n)
            masked[i, i], b[i] = A[i, i], rhs[i]
            assert _solve(masked, b)[i] == rhs[i] / A[i, i]
        sim.close()
