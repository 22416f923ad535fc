"""The joint_controller node in-process over DDS (own ROS_DOMAIN_ID, loopback): lockstep contract (one
command per sample, never two for a stamp, waiting for the estimate in either order), bad input
dropped, parameter changes on the next sample, refusals with the reason, controller_state layout."""
import math
import time

import numpy as np
import pytest
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.parameter import Parameter
from rclpy.qos import QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray

from basesense_ros import messages as m
from joint_controllers.node import FIELDS, JointControllerNode

QOS = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE)
NAMES = ["joint_1", "joint_2", "joint_3", "joint_4", "joint_5"]
Q0 = np.array([-3.1416, 0.0, -1.5708, 0.0, 0.0])
MS = 1_000_000


class Rig:
    def __init__(self, domain: int, **overrides):
        self.ctx = rclpy.Context()
        rclpy.init(context=self.ctx, domain_id=domain)
        params = {"gravity_feedforward": False, **overrides}
        self.node = JointControllerNode(context=self.ctx,
                                        parameter_overrides=[Parameter(k, value=v) for k, v in params.items()])
        self.probe = rclpy.create_node("probe", context=self.ctx)
        self.ex = SingleThreadedExecutor(context=self.ctx)
        self.ex.add_node(self.node)
        self.ex.add_node(self.probe)
        self.cmds, self.states = [], []
        self.probe.create_subscription(Float64MultiArray, "effort_command", self.cmds.append, QOS)
        self.probe.create_subscription(Float64MultiArray, "controller_state", self.states.append, QOS)
        self.pub_js = self.probe.create_publisher(JointState, "joint_states", QOS)
        self.pub_est = self.probe.create_publisher(JointState, "estimated_joint_torque", QOS)
        assert self.spin_until(lambda: self.pub_js.get_subscription_count() > 0
                               and self.pub_est.get_subscription_count() > 0
                               and self.probe.count_publishers("effort_command") > 0
                               and self.probe.count_publishers("controller_state") > 0, 10)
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

    def js(self, stamp, q, v=None, names=NAMES):
        v = np.zeros(len(q)) if v is None else v
        self.pub_js.publish(m.joint_state(names, m.to_time(stamp * 1e-9), q, v, np.zeros(len(q))))

    def est(self, stamp, tau, names=NAMES):
        self.pub_est.publish(m.joint_state(names, m.to_time(stamp * 1e-9), effort=tau))

    def answered(self, n, timeout=5.0):
        return self.spin_until(lambda: len(self.cmds) >= n and len(self.states) >= n, timeout)

    def close(self):
        self.ex.shutdown()
        self.node.destroy_node()
        self.probe.destroy_node()
        rclpy.shutdown(context=self.ctx)


@pytest.fixture
def rig(request, monkeypatch):
    domain, overrides = request.param
    monkeypatch.setenv("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    monkeypatch.setenv("ROS_DOMAIN_ID", str(domain))
    r = Rig(domain, **overrides)
    yield r
    r.close()


PD = {"gains.joint_1.kp": 100.0, "gains.joint_1.kd": 10.0}


@pytest.mark.parametrize("rig", [(161, PD)], indirect=True)
def test_pd_answers_each_sample_once_and_drops_bad_input(rig):
    rig.js(0, Q0)
    assert rig.answered(1)
    assert np.allclose(rig.cmds[0].data, 0.0), "hold at the first sample: no error, at rest"
    q = Q0 + [0.01, 0, 0, 0, 0]
    rig.js(8 * MS, q, [0.5, 0, 0, 0, 0])
    assert rig.answered(2)
    assert rig.cmds[1].data[0] == pytest.approx(100 * -0.01 + 10 * -0.5)
    rig.js(8 * MS, q)  # the same stamp again: never a second command
    rig.js(16 * MS, Q0[:4], names=NAMES[:4])  # a joint missing
    rig.js(16 * MS, [math.nan, 0, 0, 0, 0])  # non-finite
    rig.spin(0.5)
    assert len(rig.cmds) == 2 and rig.node.dropped == 3
    rig.js(16 * MS, Q0)  # the node keeps going
    assert rig.answered(3)
    assert len(rig.cmds) == 3


@pytest.mark.parametrize("rig", [(162, {**PD, "joint_order": list(reversed(NAMES))})], indirect=True)
def test_effort_command_is_in_joint_order(rig):
    rig.js(0, Q0)
    rig.js(8 * MS, Q0 + [0.02, 0, 0, 0, 0])
    assert rig.answered(2)
    assert rig.cmds[1].data[4] == pytest.approx(-2.0) and np.allclose(rig.cmds[1].data[:4], 0.0)
    labels = rig.states[1].layout.dim[0].label.split(",")
    assert labels == list(reversed(NAMES))


TORQUE = {**PD, "controller.joint_1": "torque", "gains.joint_1.k_int": 50.0, "estimate_timeout": 0.0}


@pytest.mark.parametrize("rig", [(163, TORQUE)], indirect=True)
def test_torque_law_waits_for_the_estimate_with_the_same_stamp_in_either_order(rig):
    rig.js(0, Q0)
    rig.spin(0.3)
    assert len(rig.cmds) == 0, "joint_states alone is not answered when the estimate is needed"
    rig.est(8 * MS, [1.0] * 5)  # another stamp: does not release sample 0
    rig.spin(0.3)
    assert len(rig.cmds) == 0
    rig.est(0, [0.0] * 5)
    assert rig.answered(1)
    # estimate first, then joint_states
    rig.est(16 * MS, [2.0, 0, 0, 0, 0])
    assert rig.spin_until(lambda: rig.node.lockstep.join.holds("estimated_joint_torque", 16 * MS))
    q = Q0 + [-0.01, 0, 0, 0, 0]
    rig.js(16 * MS, q)
    assert rig.answered(2)
    # tau_des = 100*0.01 = 1; integral 50*0.008*(1 - 2) = -0.4
    assert rig.cmds[1].data[0] == pytest.approx(1.0 - 0.4)
    state = np.array(rig.states[1].data[1:]).reshape(5, len(FIELDS))
    assert state[0, FIELDS.index("tau_est")] == pytest.approx(2.0)
    assert state[0, FIELDS.index("tau_des")] == pytest.approx(1.0)
    assert math.isnan(state[1, FIELDS.index("tau_est")]), "joints that do not use it: NaN"
    rig.est(16 * MS, [2.0] * 5)  # a repeated estimate of an answered sample
    rig.est(24 * MS, [2.0], names=["joint_1"])  # only joint_1 uses the estimate: enough
    rig.est(32 * MS, [2.0], names=["joint_2"])  # lacks joint_1: dropped
    rig.est(40 * MS, [2.0])  # five names, one value: dropped
    rig.spin(0.4)
    assert len(rig.cmds) == 2 and rig.node.dropped == 2
    rig.js(24 * MS, Q0)
    assert rig.answered(3), "the one-name estimate holds what joint_1 needs"


@pytest.mark.parametrize("rig", [(164, PD)], indirect=True)
def test_parameter_change_applies_on_the_next_sample_and_bad_values_are_refused(rig):
    rig.js(0, Q0)
    assert rig.answered(1)
    ok = rig.node.set_parameters([Parameter("gains.joint_1.kp", value=300.0)])
    assert ok[0].successful
    rig.js(8 * MS, Q0 + [0.01, 0, 0, 0, 0])
    assert rig.answered(2)
    assert rig.cmds[1].data[0] == pytest.approx(-3.0)
    for name, value, words in [
        ("gains.joint_1.kp", -1.0, ["gains.joint_1.kp", "-1.0", "Min: 0.0"]),
        ("gains.joint_1.k_int", math.inf, ["gains.joint_1.k_int", "inf"]),
        ("controller.joint_1", "pdd", ["controller.joint_1", "pdd", "'pd'"]),
        ("control_period", 0.0, ["control_period", "0.0"]),
    ]:
        res = rig.node.set_parameters([Parameter(name, value=value)])[0]
        assert not res.successful
        assert all(w in res.reason for w in words), res.reason
    res = rig.node.set_parameters_atomically([Parameter("trajectory.type", value="step"),
                                              Parameter("trajectory.joints", value=["joint_9"]),
                                              Parameter("trajectory.amplitude", value=[0.1])])
    assert not res.successful and "joint_9" in res.reason
    assert rig.node.params["gains.joint_1.kp"] == 300.0, "refused values leave the old ones"
    rig.js(16 * MS, Q0 + [0.01, 0, 0, 0, 0])
    assert rig.answered(3) and rig.cmds[2].data[0] == pytest.approx(-3.0)


STEP = {**PD, "trajectory.type": "step", "trajectory.joints": ["joint_1"], "trajectory.amplitude": [0.1],
        "trajectory.start_time": 0.016}


@pytest.mark.parametrize("rig", [(165, STEP)], indirect=True)
def test_trajectory_time_from_stamps_controller_state_layout_and_restart(rig):
    for k in range(3):
        rig.js(k * 8 * MS + 1000 * MS, Q0)  # stamps need not start at 0
        assert rig.answered(k + 1)
    st = rig.states[2]
    assert st.layout.data_offset == 1 and st.data[0] == pytest.approx(1.016)
    assert st.layout.dim[1].label == ",".join(FIELDS) and st.layout.dim[0].size == 5
    rows = [np.array(s.data[1:]).reshape(5, 6) for s in rig.states]
    assert rows[1][0, 0] == pytest.approx(Q0[0]) and rows[2][0, 0] == pytest.approx(Q0[0] + 0.1)
    assert rows[2][0, 2] == pytest.approx(0.1) and rig.cmds[2].data[0] == pytest.approx(10.0)
    # time goes back (arm_sim ~/reset): restart from the new first sample
    rig.js(0, Q0 + [0.05, 0, 0, 0, 0])
    assert rig.answered(4)
    assert np.array(rig.states[3].data[1:]).reshape(5, 6)[0, 0] == pytest.approx(Q0[0] + 0.05)
    assert rig.cmds[3].data[0] == pytest.approx(0.0)


@pytest.mark.parametrize("rig", [(166, {**TORQUE, "estimate_timeout": 0.3})], indirect=True)
def test_a_missing_estimate_times_out_with_the_integral_held_and_a_late_one_is_ignored(rig):
    rig.js(0, Q0)
    rig.est(0, [0.0] * 5)
    assert rig.answered(1)
    q = Q0 + [-0.01, 0, 0, 0, 0]
    rig.js(8 * MS, q)  # its estimate never comes (in time)
    rig.spin(0.15)
    assert len(rig.cmds) == 1, "still waiting"
    assert rig.answered(2, timeout=3.0) and rig.node.timeouts == 1
    assert rig.cmds[1].data[0] == pytest.approx(1.0), "tau_des alone: the integral held at 0"
    rig.est(8 * MS, [5.0] * 5)  # the late estimate is discarded, never a second command
    rig.spin(0.4)
    assert len(rig.cmds) == 2
    rig.js(16 * MS, q)
    rig.est(16 * MS, [2.0] * 5)
    assert rig.answered(3)
    assert rig.cmds[2].data[0] == pytest.approx(1.0 + 50 * 0.008 * (1.0 - 2.0)), "integrates again"


@pytest.mark.parametrize("rig", [(167, {**TORQUE, "supervisor.estimate_periods": 2, "supervisor.invalid_periods": 2,
                                        # degraded with the arm off its path from the first sample on: no bound
                                        "supervisor.degraded_tracking": 0.0})], indirect=True)
def test_supervisor_invalid_estimate_degrades_latched_state_topic_emergency_stop_and_rearm(rig):
    from diagnostic_msgs.msg import DiagnosticStatus
    from rclpy.qos import DurabilityPolicy
    from std_srvs.srv import Trigger

    def call(name):
        cli = rig.probe.create_client(Trigger, f"/joint_controller/{name}")
        assert cli.wait_for_service(timeout_sec=5.0)
        fut = cli.call_async(Trigger.Request())
        assert rig.spin_until(fut.done)
        return fut.result()

    rig.js(0, Q0)
    rig.est(0, [0.0] * 5)
    assert rig.answered(1)
    q = Q0 + [-0.01, 0, 0, 0, 0]
    for k in (1, 2):  # every effort NaN: ft_estimator's mark of an invalid estimate, answered, never used
        rig.js(k * 8 * MS, q)
        rig.est(k * 8 * MS, [math.nan] * 5)
        assert rig.answered(k + 1)
        assert rig.cmds[k].data[0] == pytest.approx(1.0), "tau_des alone: integral held, the NaN not used"
    assert rig.node.arm.supervisor.state == "degraded" and rig.node.dropped == 0
    rig.js(24 * MS, q)  # the torque loop is off: answered without waiting for its estimate
    assert rig.answered(4) and rig.cmds[3].data[0] == pytest.approx(1.0)
    states = []
    qos = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL)
    rig.probe.create_subscription(DiagnosticStatus, "/joint_controller/safety_state", states.append, qos)
    assert rig.spin_until(lambda: states), "transient local: a late subscriber gets the state"
    values = {kv.key: kv.value for kv in states[-1].values}
    assert states[-1].level == b"\x02" and values["state"] == "degraded" and values["trigger"] == "estimate"
    assert values["since"] == "0.016000" and "estimate invalid for 2 periods" in values["reason"]
    for k in (4, 5):
        rig.js(k * 8 * MS, q)
        rig.est(k * 8 * MS, [0.0] * 5)  # good estimates again: the fault stays latched
    assert rig.answered(6) and rig.node.arm.supervisor.state == "degraded"
    assert call("emergency_stop").success
    assert rig.spin_until(lambda: {kv.key: kv.value for kv in states[-1].values}["state"] == "stopped")
    rig.js(6 * 8 * MS, q + [0.02, 0, 0, 0, 0])  # held where the stop began (q of the first stopped sample)
    rig.js(7 * 8 * MS, q)
    assert rig.answered(8) and rig.cmds[7].data[0] == pytest.approx(100 * 0.02)
    res = call("rearm")
    assert res.success and "cleared" in res.message
    assert rig.spin_until(lambda: {kv.key: kv.value for kv in states[-1].values}["state"] == "running")
    rig.js(8 * 8 * MS, q)  # running again: waits for its estimate; trajectory restarted at q
    rig.spin(0.3)
    assert len(rig.cmds) == 8
    rig.est(8 * 8 * MS, [0.0] * 5)
    assert rig.answered(9) and rig.cmds[8].data[0] == pytest.approx(0.0)


@pytest.mark.parametrize("rig", [(168, {**TORQUE, "estimate_timeout": 5.0, "supervisor.max_sample_age": 0.02})],
                         indirect=True)
def test_start_up_waits_for_the_first_estimate_without_a_stop_then_the_triggers_apply(rig):
    """Start-up (the supervisor's waiting state): samples come, their estimates do not (an estimator discovered
    late, realtime): no stop however old they get, none commanded; the first sample with its estimate is
    answered and the loop runs; from then on a stale sample stops it."""
    from diagnostic_msgs.msg import DiagnosticStatus
    from rclpy.qos import DurabilityPolicy

    states = []
    rig.probe.create_subscription(DiagnosticStatus, "/joint_controller/safety_state", states.append, QoSProfile(
        depth=10, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL))
    value = lambda key: {kv.key: kv.value for kv in states[-1].values}[key] if states else None  # noqa: E731
    assert rig.spin_until(lambda: value("state") == "waiting") and states[-1].level == b"\x00"
    for k in range(6):  # 40 ms of samples without an estimate: older than max_sample_age 20 ms
        rig.js(k * 8 * MS, Q0)
    rig.spin(0.3)
    sup = rig.node.arm.supervisor
    assert not rig.cmds and sup.waiting and sup.state == "running" and not sup.detections
    assert value("state") == "waiting", "no stop during start-up"
    rig.est(5 * 8 * MS, [0.0] * 5)  # the first estimate: its sample is answered, the loop runs
    assert rig.answered(1) and len(rig.cmds) == 1
    assert rig.spin_until(lambda: value("state") == "running") and not sup.waiting
    for k in (6, 7, 8, 9):  # after start-up a sample left waiting past max_sample_age stops the loop
        rig.js(k * 8 * MS, Q0)
    assert rig.spin_until(lambda: value("state") == "stopped"), [s.message for s in states]
    assert value("trigger") == "stale_sample" and "max_sample_age" in value("reason")
