"""The force_controller node: its per-sample session against the offline bench (no DDS), the F_des
schedules, the parameter translation and refusals, and the node in-process on its own domain
(lockstep answering, malformed input, parameter refusals with the reason, force_state layout)."""
import math
import time

import numpy as np
import pytest
from geometry_msgs.msg import WrenchStamped
from sensor_msgs.msg import JointState

from basesense_ros import messages as m
from force_control import config as fc
from experiments import force_bench as fx
from experiments import force_tuning
from force_control.node import STATE_FIELDS, parse_estimate, parse_joint_states, parse_wrench
from experiments.force_report import GAINS_FILE
from force_control.schedules import LadderSchedule, StaircaseSchedule, StepSchedule
from force_control.session import ForceSession

GAINS = force_tuning.load(GAINS_FILE)
NAMES = ["joint_1", "joint_2", "joint_3", "joint_4", "joint_5"]


def defaults(model) -> dict:
    return {p.name: p.default for p in fc.base_params() + fc.robot_params(model)}


@pytest.fixture(scope="module")
def bench():
    b = fx.Bench(fx.ForceSetup())
    yield b
    b.close()


def bench_values(bench, law: str) -> dict:
    v = defaults(bench.model)
    v.update({"law": law, "hold.at_first_sample": False, "hold.positions": list(bench.q0),
              "effort_limits": list(bench.effort), "safety.enabled": False,
              "contact.sigma": list(bench.contact_config().sigma), "contact.solve": "normal"})
    v.update({f"gains.{k}": val for k, val in GAINS[law].items()})
    return v


def test_session_is_the_offline_bench_sample_by_sample(bench):
    """The node's session driven by the simulator is the offline run (ft_estimator tare mode:
    W_tare = the first sample), bit for bit: same tare, same law, same holds."""
    law, duration = "pole", 0.8
    off = fx.run(bench, bench.cycle(law, GAINS[law]), StepSchedule(10.0, 0.1), duration,
                 estimate_tare="first")
    cfg = fc.session_config(bench_values(bench, law), bench.model, bench.q0)
    assert np.allclose(cfg.task.d, bench.task.d, atol=1e-12)
    assert cfg.hold_gains[1] == pytest.approx((bench.outer[1].kp, bench.outer[1].kd))
    session = ForceSession(bench.model, cfg)
    from ft_estimator.torque_map import torque_map

    s = bench.sim.reset(bench.q0)
    w0 = s.wrench.copy()
    got = []
    for _ in range(session.tare_samples + len(off.t)):
        out = session.step(s.position, s.velocity, s.wrench, torque_map(bench.model, s.position) @ (s.wrench - w0))
        if out.phase == "tare":
            g = bench.model.gravity_torque(s.position)
            assert out.command[0] == pytest.approx(g[0]) and math.isnan(out.f_des)
        else:
            got.append((out.t, out.f_des, out.f_meas, out.command[0]))
        s = bench.sim.advance(out.command)
    got = np.array(got)
    assert got[0, 0] == 0.0 and len(got) == len(off.t)
    np.testing.assert_array_equal(got[:, 1], off.f_des)
    np.testing.assert_array_equal(got[:, 2], off.f_meas)
    np.testing.assert_array_equal(got[:, 3], off.command)
    assert off.f_true[-1] > 1.0, "it pushed"


def test_staircase_with_one_size_is_the_offline_ladder():
    lad = LadderSchedule(0.5, base=5.0, ramp=1.0, start=3.0, hold=5.0, holds=8)
    st = StaircaseSchedule((0.5,), 5.0, 1.0, 3.0, 5.0, 8)
    for t in np.arange(0.0, lad.duration, 0.004):
        assert st(t) == lad(t) and st.rate(t) == lad.rate(t)
    assert st.windows(0) == lad.windows() and st.duration == lad.duration


def test_staircase_ladders_back_to_back():
    st = StaircaseSchedule((0.1, 2.0), base=4.0, ramp=1.0, start=2.0, hold=1.0, holds=4)
    assert st(0.5) == pytest.approx(2.0) and st(1.5) == 4.0
    assert [st(2.5 + k) for k in range(8)] == pytest.approx([4.0, 4.1, 4.0, 4.1, 4.0, 6.0, 4.0, 6.0])
    assert st.windows(1)[1] == (7.0, 8.0, 6.0)
    assert st.duration == 10.0 and st(50.0) == 6.0
    with pytest.raises(ValueError):
        StaircaseSchedule((0.1, -1.0))
    with pytest.raises(ValueError):
        StaircaseSchedule((0.1,), holds=1)


def test_parameters_select_each_laws_gains_and_the_schedule(bench):
    v = defaults(bench.model)
    v.update({"gains.k_int": 7.0, "gains.damping": 3.0, "gains.pole": 2.0, "gains.blend": 0.5, "gains.kp": 0.0,
              "gains.kd": 0.0})
    seen = {}
    for law in fc.LAW_GAINS:
        seen[law] = fc.law_gains({**v, "law": law})
    assert seen["integral"] == {"k_int": 7.0}
    assert seen["damping"] == {"k_int": 7.0, "damping": 3.0}
    assert seen["pole"] == {"k_int": 7.0, "pole": 2.0, "pole_on": "desired"}
    assert seen["explicit"] == {"k_int": 7.0, "blend": 0.5, "pole": 2.0, "damping": 3.0}
    assert seen["implicit_pd"] == {}, "kp = kd = 0: the outer-loop rule"
    assert fc.law_gains({**v, "law": "implicit_torque", "gains.kp": 900.0}) == {"kp": 900.0, "k_int": 7.0}
    assert fc.schedule({**v, "force.schedule": "constant", "force.constant": 3.0})(5.0) == 3.0
    step = fc.schedule({**v, "force.step.size": 4.0, "force.step.time": 0.5})
    assert step(0.49) == 0.0 and step(0.5) == 4.0
    assert fc.safety({**v, "safety.enabled": False}) is None
    lim = fc.safety(v)
    assert lim.acquire_time == math.inf and lim.force_limit == 100.0
    cfg = fc.session_config({**v, "law": "implicit_pd"}, bench.model, bench.q0)
    assert cfg.outer == cfg.hold_gains[0] and cfg.k_env == 50e3
    # the default direction is the joint-1 column at the configuration: what the bench pushes along
    assert np.allclose(cfg.task.d, bench.task.d)


def test_plausibility_parameters_are_ft_estimators_and_reach_the_contact_estimate(bench):
    from ft_estimator.plausibility import PlausibilityConfig, plausibility_params

    mine = {p.name: p for p in fc.robot_params(bench.model) if p.name.startswith("plausibility.")}
    theirs = {p.name: p for p in plausibility_params(bench.model) if p.name != "plausibility.window"}
    assert set(mine) == set(theirs) and "plausibility.frozen.samples" in mine
    assert all((mine[n].default, mine[n].low, mine[n].high) == (theirs[n].default, theirs[n].low, theirs[n].high)
               for n in mine)
    v = defaults(bench.model)
    session = ForceSession(bench.model, fc.session_config(v, bench.model, bench.q0))
    assert session.plausibility.config == PlausibilityConfig(payload_mass=session.plausibility.moving_mass)
    v.update({"plausibility.range.force": [100.0, 0.0, 0.0], "plausibility.frozen_check": False})
    cfg = fc.session_config(v, bench.model, bench.q0)
    session = ForceSession(bench.model, cfg)
    assert session.plausibility.range[0] == 100.0 and session.plausibility.frozen_samples == 0
    # a wrench beyond the declared Fx range is an invalid input of the force task
    s = bench.sim.reset(bench.q0)
    session.step(s.position, s.velocity, s.wrench + np.array([150.0, 0, 0, 0, 0, 0]), np.zeros(5), now=0.0)
    assert session.implausible == 1 and session.implausible_verdict.check == "range"
    session.set_plausibility(PlausibilityConfig())
    assert session.plausibility.range[0] > 1000.0 and session.config.plausibility == PlausibilityConfig()


def test_invalid_values_are_refused_with_the_reason(bench):
    specs = {p.name: p for p in fc.base_params() + fc.robot_params(bench.model)}
    for name, value, words in [("law", "pid", ["law", "pid", "integral"]),
                               ("gains.k_int", -1.0, ["gains.k_int", "-1.0", "minimum"]),
                               ("gains.pole", math.nan, ["gains.pole", "finite"]),
                               ("force.staircase.sizes", [0.1, 0.0], ["force.staircase.sizes", "0.0"]),
                               ("safety.force_limit", 0.0, ["safety.force_limit", "minimum"]),
                               ("task.direction", [1.0, 0.0], ["task.direction", "3 values"]),
                               ("hold.positions", [0.0, 0.0, 9.0, 0.0, 0.0], ["hold.positions", "joint_3"])]:
        reason = specs[name].validate(value)
        assert reason and all(w in reason for w in words), (name, reason)
    v = defaults(bench.model)
    with pytest.raises(ValueError, match="staircase"):
        fc.session_config({**v, "force.schedule": "staircase", "force.staircase.start": 0.5}, bench.model, bench.q0)
    with pytest.raises(ValueError, match="tare_time"):
        fc.session_config({**v, "tare_time": 0.008}, bench.model, bench.q0)


def test_malformed_messages_are_reasons_not_crashes():
    js = m.joint_state(NAMES[:4], m.to_time(0.0), [0.0] * 4, [0.0] * 4)
    with pytest.raises(ValueError, match="joint_5"):
        parse_joint_states(js, NAMES)
    js = m.joint_state(NAMES, m.to_time(0.0), [0.0, math.nan, 0, 0, 0])
    with pytest.raises(ValueError, match="non-finite"):
        parse_joint_states(js, NAMES)
    q, v = parse_joint_states(m.joint_state(NAMES, m.to_time(0.0), [0.1] * 5), NAMES)
    assert v is None and q[0] == 0.1
    with pytest.raises(ValueError, match="non-finite"):
        parse_wrench(m.wrench_stamped(np.array([0, 0, math.inf, 0, 0, 0.0]), "base_ft_sensor", m.to_time(0.0)))
    with pytest.raises(ValueError, match="effort"):
        parse_estimate(m.joint_state(NAMES, m.to_time(0.0), effort=[1.0]), NAMES)


# ------------------------------------------------------------------ in-process over DDS (own domain)
class Rig:
    def __init__(self, domain: int, **overrides):
        import rclpy
        from rclpy.executors import SingleThreadedExecutor
        from rclpy.parameter import Parameter
        from rclpy.qos import QoSProfile, ReliabilityPolicy
        from std_msgs.msg import Float64MultiArray

        from force_control.node import ForceControllerNode

        self.rclpy = rclpy
        qos = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE)
        self.ctx = rclpy.Context()
        rclpy.init(context=self.ctx, domain_id=domain)
        self.node = ForceControllerNode(context=self.ctx,
                                        parameter_overrides=[Parameter(k, value=v) for k, v in overrides.items()])
        self.probe = rclpy.create_node("probe", context=self.ctx)
        self.ex = SingleThreadedExecutor(context=self.ctx)
        self.ex.add_node(self.node)
        self.ex.add_node(self.probe)
        self.cmds, self.states = [], []
        self.probe.create_subscription(Float64MultiArray, "effort_command", self.cmds.append, qos)
        self.probe.create_subscription(Float64MultiArray, "force_state", self.states.append, qos)
        self.pub_js = self.probe.create_publisher(JointState, "joint_states", qos)
        self.pub_w = self.probe.create_publisher(WrenchStamped, "base_wrench", qos)
        self.pub_est = self.probe.create_publisher(JointState, "estimated_joint_torque", qos)
        assert self.spin_until(lambda: self.pub_js.get_subscription_count() > 0
                               and self.pub_w.get_subscription_count() > 0
                               and self.pub_est.get_subscription_count() > 0
                               and self.probe.count_publishers("effort_command") > 0
                               and self.probe.count_publishers("force_state") > 0, 10)
        time.sleep(0.2)
        self.spin(0.2)

    def spin_until(self, pred, timeout=5.0):
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            self.ex.spin_once(timeout_sec=0.01)
            if pred():
                return True
        return pred()

    def spin(self, seconds):
        self.spin_until(lambda: False, seconds)

    def js(self, k, q, names=NAMES):
        self.pub_js.publish(m.joint_state(names, m.time_from_ns(k * 8_000_000), q, np.zeros(len(q))))

    def wrench(self, k, w):
        self.pub_w.publish(m.wrench_stamped(np.asarray(w, float), "base_ft_sensor", m.time_from_ns(k * 8_000_000)))

    def est(self, k, tau):
        self.pub_est.publish(m.joint_state(NAMES, m.time_from_ns(k * 8_000_000), effort=tau))

    def answered(self, n, timeout=5.0):
        return self.spin_until(lambda: len(self.cmds) >= n and len(self.states) >= n, timeout)

    def close(self):
        self.ex.shutdown()
        self.node.destroy_node()
        self.probe.destroy_node()
        self.rclpy.shutdown(context=self.ctx)


Q0 = [0.0, 0.0, math.pi / 2, 0.0, 0.0]


def still(rig) -> np.ndarray:
    """The wrench of the arm at rest at Q0 (a zero wrench is implausible: the arm has a weight)."""
    return rig.node.model.base_wrench(np.array(Q0), np.zeros(len(Q0)), np.zeros(len(Q0)))


@pytest.fixture
def rig(request, monkeypatch):
    from basesense.ros_env import reserve_domain_id

    monkeypatch.setenv("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    with reserve_domain_id() as reservation:
        monkeypatch.setenv("ROS_DOMAIN_ID", str(reservation.domain_id))
        r = Rig(reservation.domain_id, **request.param)
        yield r
        r.close()


@pytest.mark.parametrize("rig", [{"tare_time": 0.016, "estimate_timeout": 0.0, "law": "integral",
                                  "gains.k_int": 50.0, "hold.at_first_sample": False, "hold.positions": Q0,
                                  "safety.enabled": False, "force.step.time": 0.0}], indirect=True)
def test_node_answers_each_sample_once_when_all_three_inputs_arrived(rig):
    w = still(rig)
    rig.js(0, Q0)
    rig.wrench(0, w)
    rig.spin(0.3)
    assert not rig.cmds, "no estimate yet: waiting"
    rig.est(0, [0.0] * 5)
    assert rig.answered(1, timeout=60.0), "the first sample builds the session (outer-loop rule)"
    g = rig.node.model.gravity_torque(np.array(Q0))
    assert rig.cmds[0].data[0] == pytest.approx(g[0]), "tare phase: the task joint gets its feed-forward"
    # estimate and wrench before joint_states
    rig.est(1, [0.0] * 5)
    rig.wrench(1, w)
    rig.js(1, Q0)
    assert rig.answered(2)
    rig.js(1, Q0)  # repeated stamp
    rig.js(2, Q0[:4], names=NAMES[:4])  # a joint missing
    rig.est(2, [0.0] * 4)  # five names, four values (all-NaN is no error: ft_estimator's invalid mark)
    rig.spin(0.4)
    assert len(rig.cmds) == 2 and rig.node.dropped == 3
    # force phase (tare = 2 samples): u = ff + tau_des + K_int T (tau_des - tau_est), tau_des = J^T f d
    rig.js(2, Q0)
    rig.wrench(2, w)
    rig.est(2, [0.0] * 5)
    assert rig.answered(3)
    st = dict(zip(STATE_FIELDS, rig.states[2].data))
    assert rig.states[2].layout.dim[0].label == ",".join(STATE_FIELDS)
    assert st["phase"] == 1.0 and st["t"] == 0.0 and st["f_des"] == 10.0 and st["f_meas"] == pytest.approx(0.0)
    sess = rig.node.session
    J = rig.node.model.frame_jacobian(np.array(Q0), "tool0")[:3]
    tau = float(J[:, 0] @ (10.0 * sess.config.task.d))
    assert st["tau_des"] == pytest.approx(tau)
    assert rig.cmds[2].data[0] == pytest.approx(g[0] + tau + 50.0 * 0.008 * tau)
    # a live schedule change acts on the next sample; a bad value is refused with the reason
    from rclpy.parameter import Parameter

    assert rig.node.set_parameters([Parameter("force.step.size", value=4.0)])[0].successful
    res = rig.node.set_parameters([Parameter("law", value="pid")])[0]
    assert not res.successful and "pid" in res.reason
    res = rig.node.set_parameters([Parameter("gains.k_int", value=-5.0)])[0]
    assert not res.successful and "gains.k_int" in res.reason
    # the contact estimate's plausibility limits: live parameters, checked as ft_estimator checks them
    assert rig.node.set_parameters([Parameter("plausibility.range.moment", value=[500.0, 500.0, 400.0])])[0].successful
    assert list(rig.node.session.plausibility.range[3:]) == [500.0, 500.0, 400.0]
    res = rig.node.set_parameters([Parameter("plausibility.frozen.samples", value=1)])[0]
    assert not res.successful and "frozen_samples" in res.reason
    assert rig.node.session.plausibility.frozen_samples == 4
    rig.js(3, Q0)
    rig.wrench(3, w)
    rig.est(3, [0.0] * 5)
    assert rig.answered(4)
    assert dict(zip(STATE_FIELDS, rig.states[3].data))["f_des"] == 4.0


@pytest.mark.parametrize("rig", [{"tare_time": 0.016, "estimate_timeout": 0.3, "law": "pole",
                                  "safety.enabled": False}], indirect=True)
def test_node_a_missing_estimate_times_out_and_time_going_back_restarts_the_tare(rig):
    rig.js(0, Q0)
    rig.wrench(0, still(rig))
    rig.est(0, [0.0] * 5)
    assert rig.answered(1, timeout=60.0), "the first sample builds the session (outer-loop rule)"
    rig.js(1, Q0)
    rig.wrench(1, still(rig))  # its estimate never comes in time
    rig.spin(0.1)
    assert len(rig.cmds) == 1
    assert rig.answered(2, timeout=3.0) and rig.node.timeouts == 1
    rig.est(1, [5.0] * 5)  # late: ignored, never a second command
    rig.spin(0.3)
    assert len(rig.cmds) == 2
    rig.js(0, Q0)  # the clock went back (arm_sim ~/reset)
    rig.wrench(0, still(rig))
    rig.est(0, [0.0] * 5)
    assert rig.answered(3, timeout=60.0)
    assert dict(zip(STATE_FIELDS, rig.states[2].data))["phase"] == 0.0, "a new tare"


def test_session_supervisor_invalid_estimate_holds_the_task_joint_and_latches(bench):
    """Every effort NaN from sample 0.3 s of the force task on (ft_estimator's invalid mark): the force law is not
    stepped on them, the first one takes the force task off (supervisor.invalid_periods 1: degraded, reason and
    stamp), the task joint is held
    where that began, and good estimates later do not clear it; ~/rearm's Supervisor.rearm does."""
    from ft_estimator.torque_map import torque_map
    from joint_controllers.supervisor import EST_INVALID, EST_OK

    law = "pole"
    cfg = fc.session_config(bench_values(bench, law), bench.model, bench.q0)
    assert cfg.supervisor is not None and cfg.supervisor.estimate_periods == 2
    session = ForceSession(bench.model, cfg)
    s = bench.sim.reset(bench.q0)
    w0 = s.wrench.copy()
    pre, T = session.tare_samples, cfg.period
    bad = range(pre + int(0.3 / T), pre + int(0.4 / T))
    outs, q_at = [], None
    for k in range(pre + int(0.8 / T)):
        tau = torque_map(bench.model, s.position) @ (s.wrench - w0)
        inputs = EST_INVALID if k in bad else EST_OK
        out = session.step(s.position, s.velocity, s.wrench, np.full(5, np.nan) if k in bad else tau, inputs,
                           now=k * T)
        if k == bad[0]:
            q_at = s.position.copy()
        outs.append(out)
        assert np.all(np.isfinite(out.command))
        s = bench.sim.advance(out.command)
    before, first = outs[bad[0] - 1], outs[bad[0]]
    assert before.safety == "running" and first.safety == "degraded"
    st = session.guard.status
    assert st.trigger == "estimate" and "estimate invalid for 1 period" in st.reason
    assert st.since == pytest.approx(bad[0] * T)
    assert all(o.safety == "degraded" and o.stopped for o in outs[bad[0]:]), "latched"
    assert not session.needs_inputs, "the node no longer waits for wrench and estimate"
    assert abs(s.position[0] - q_at[0]) < 1e-3, "the task joint held where the fault was found"
    assert session.guard.rearm(1.0)[0] and session.needs_inputs


@pytest.mark.parametrize("rig", [{"tare_time": 0.016, "estimate_timeout": 0.0, "law": "integral",
                                  "gains.k_int": 50.0, "hold.at_first_sample": False, "hold.positions": Q0,
                                  "safety.enabled": False, "force.step.time": 0.0,
                                  "supervisor.invalid_periods": 2}], indirect=True)
def test_node_supervisor_nan_estimates_emergency_stop_rearm_and_safety_state(rig):
    from diagnostic_msgs.msg import DiagnosticStatus
    from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
    from std_srvs.srv import Trigger

    def call(name):
        cli = rig.probe.create_client(Trigger, f"/force_controller/{name}")
        assert cli.wait_for_service(timeout_sec=5.0)
        fut = cli.call_async(Trigger.Request())
        assert rig.spin_until(fut.done)
        return fut.result()

    states = []
    rig.probe.create_subscription(DiagnosticStatus, "/force_controller/safety_state", states.append, QoSProfile(
        depth=10, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL))
    value = lambda key: {kv.key: kv.value for kv in states[-1].values}[key] if states else None  # noqa: E731
    for k in range(3):  # tare (2 samples) and the first force sample
        rig.js(k, Q0)
        rig.wrench(k, still(rig))
        rig.est(k, [0.0] * 5)
        assert rig.answered(k + 1, timeout=60.0)
    assert rig.spin_until(lambda: value("state") == "running")
    for k in (3, 4):  # every effort NaN: answered (not dropped), the force law not stepped on them
        rig.js(k, Q0)
        rig.wrench(k, still(rig))
        rig.est(k, [math.nan] * 5)
        assert rig.answered(k + 1)
    assert rig.node.dropped == 0 and all(np.all(np.isfinite(c.data)) for c in rig.cmds)
    assert rig.spin_until(lambda: value("state") == "degraded")
    assert value("trigger") == "estimate" and states[-1].level == b"\x02" and value("since") == "0.032000"
    rig.js(5, Q0)  # the force task is off: answered without its wrench and estimate
    assert rig.answered(6)
    assert call("emergency_stop").success
    assert rig.spin_until(lambda: value("state") == "stopped")
    res = call("rearm")
    assert res.success and "new tare" in res.message
    assert rig.spin_until(lambda: value("state") == "running")
    rig.js(6, Q0)
    rig.wrench(6, still(rig))
    rig.est(6, [0.0] * 5)
    assert rig.answered(7)
    assert dict(zip(STATE_FIELDS, rig.states[6].data))["phase"] == 0.0, "re-armed: a new tare"
