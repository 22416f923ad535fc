"""arm_sim as its own process over DDS: topics, rates, stamps, lockstep determinism, bad commands,
parameter validation, actuator safety (stray publisher, refusal, watchdog, emergency stop). Each test uses its own ROS_DOMAIN_ID and ends every process by pid."""
import math
import re

import numpy as np
import pytest
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from geometry_msgs.msg import WrenchStamped
from rcl_interfaces.srv import SetParameters
from rclpy.parameter import Parameter
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray

from support.dds import NodeProcess, Probe, pid_gone

pytestmark = pytest.mark.slow
QOS = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE)
CONFIG = "config/puma550.yaml"


def _stamp(msg):
    return msg.header.stamp.sec * 10**9 + msg.header.stamp.nanosec


def _start(tmp_path, domain, *params):
    args = ["--ros-args", "--params-file", CONFIG]
    for p in params:
        args += ["-p", p]
    return NodeProcess("arm_sim", "arm_sim", args, domain, tmp_path / f"arm_sim_{domain}.log")


def test_free_running_topics_rates_and_stamps(tmp_path, domain):
    sim = _start(tmp_path, domain, "mode:=free")
    probe = Probe(domain)
    got = {"js": [], "w": [], "clock": [], "truth": []}
    try:
        n = probe.node
        n.create_subscription(JointState, "joint_states", got["js"].append, QOS)
        n.create_subscription(WrenchStamped, "base_wrench", got["w"].append, QOS)
        n.create_subscription(Clock, "/clock", got["clock"].append, QOS)
        n.create_subscription(JointState, "sim/joint_states", got["truth"].append, QOS)
        n.create_subscription(WrenchStamped, "sim/base_wrench", got.setdefault("true_w", []).append, QOS)
        assert probe.spin_until(lambda: len(got["js"]) > 200 and len(got["w"]) > 200, 30), sim.output()
        js, w = got["js"], got["w"]
        assert js[0].name == ["joint_1", "joint_2", "joint_3", "joint_4", "joint_5"]
        assert w[0].header.frame_id == "base_ft_sensor"
        steps = np.diff([_stamp(m) for m in js[:200]])
        assert np.all(steps == 8_000_000), "joint_states stamps advance by exactly one 8 ms period"
        wrench_stamps = {_stamp(m) for m in w}
        assert all(_stamp(m) in wrench_stamps for m in js[10:150]), "each sample's wrench shares its stamp"
        assert {c.clock.sec * 10**9 + c.clock.nanosec for c in got["clock"][10:100]} <= {_stamp(m) for m in js}
        # free-running: many control periods per wall-clock second (sim time runs ahead of real time)
        assert len(js[0].position) == 5 and len(got["truth"]) > 0
        # noise off: the reading is the true wrench of the same sample
        truth = {_stamp(m): m.wrench for m in got["true_w"]}
        matched = [m for m in w if _stamp(m) in truth]
        assert len(matched) > 100 and all(m.wrench == truth[_stamp(m)] for m in matched)
    finally:
        probe.close()
        assert sim.stop() == 0
        assert pid_gone(sim.pid)


def _drive_lockstep(tmp_path, domain, commands):
    """Run arm_sim in lockstep, answering each joint_states sample with the next command."""
    sim = _start(tmp_path, domain, "sensor.noise_sigma:=[0.5, 0.5, 0.5, 0.05, 0.05, 0.05]", "seed:=42")
    probe = Probe(domain)
    js, w = [], []
    try:
        pub = probe.node.create_publisher(Float64MultiArray, "effort_command", QOS)
        sent = [0]

        def on_js(msg):
            js.append(msg)
            if sent[0] < len(commands):
                pub.publish(Float64MultiArray(data=list(commands[sent[0]])))
                sent[0] += 1

        probe.node.create_subscription(JointState, "joint_states", on_js, QOS)
        probe.node.create_subscription(WrenchStamped, "base_wrench", w.append, QOS)
        assert probe.spin_until(lambda: len(js) > len(commands) and len(w) > len(commands), 60), sim.output()
        return js, w, sim
    finally:
        probe.close()
        sim.stop()
        assert pid_gone(sim.pid)


def test_lockstep_runs_are_bit_identical(tmp_path, domain):
    rng = np.random.default_rng(5)
    commands = [np.concatenate([[rng.uniform(-10, 10)], [0.0, 0.0, 0.0, 0.0]]) for _ in range(120)]
    (tmp_path / "run1").mkdir()
    (tmp_path / "run2").mkdir()
    js1, w1, _ = _drive_lockstep(tmp_path / "run1", domain, commands)
    js2, w2, _ = _drive_lockstep(tmp_path / "run2", domain, commands)
    n = len(commands) + 1
    assert [(_stamp(m), list(m.position), list(m.velocity), list(m.effort)) for m in js1[:n]] == \
           [(_stamp(m), list(m.position), list(m.velocity), list(m.effort)) for m in js2[:n]]
    assert [(_stamp(m), m.wrench) for m in w1[:n]] == [(_stamp(m), m.wrench) for m in w2[:n]]
    assert len({m.wrench.force.x for m in w1[:n]}) > n // 2, "the seeded noise is really on"
    steps = np.diff([_stamp(m) for m in js1[:n]])
    assert np.all(steps == 8_000_000), "lockstep: one period per command"


def test_bad_commands_are_rejected_logged_and_the_last_valid_one_held(tmp_path, domain):
    good = [12.0, 0.0, 0.0, 0.0, 0.0]
    commands = [good] * 5 + [[1.0, 2.0]] * 3 + [[math.nan, 0, 0, 0, 0]] * 3 + [[math.inf, 0, 0, 0, 0]] * 3
    js, _, sim = _drive_lockstep(tmp_path, domain, commands)
    log = sim.output()
    assert "rejected effort_command: effort_command has 2 values, expected 5" in log
    assert "non-finite values at indices [0]" in log
    # the node kept running through the bad commands (one sample per command) ...
    assert len(js) >= len(commands) + 1
    # ... and applied the last valid command throughout (one period of command delay)
    assert [m.effort[0] for m in js[2:len(commands) + 1]] == [12.0] * (len(commands) - 1)


def test_invalid_parameter_is_refused_with_a_reason(tmp_path, domain):
    sim = _start(tmp_path, domain, "mode:=free")
    probe = Probe(domain)
    try:
        client = probe.node.create_client(SetParameters, "/arm_sim/set_parameters")
        assert client.wait_for_service(timeout_sec=20), sim.output()

        def call(name, value):
            req = SetParameters.Request(parameters=[Parameter(name, value=value).to_parameter_msg()])
            future = client.call_async(req)
            assert probe.spin_until(future.done, 10)
            return future.result().results[0]

        bad = call("sensor.noise_sigma", [0.1, 0.1, -0.1, 0.0, 0.0, 0.0])
        assert not bad.successful and "below its minimum 0.0" in bad.reason
        short = call("sensor.offset", [1.0, 2.0])
        assert not short.successful and "needs 6 values" in short.reason
        wrong = call("friction.joint_1.values", [1.0, 2.0])
        assert not wrong.successful and "lorentzian friction takes 6 values" in wrong.reason
        ok = call("sensor.noise_sigma", [0.1] * 6)
        assert ok.successful
        assert sim.alive()
    finally:
        probe.close()
        sim.stop()
        assert pid_gone(sim.pid)


def test_services_payload_and_reset_in_realtime_mode(tmp_path, domain):
    """Upright arm held by stiction in realtime mode: attaching a 5 kg payload adds exactly its weight
    to the base force; ~/reset brings sim time back to 0."""
    from std_srvs.srv import SetBool, Trigger

    sim = _start(tmp_path, domain, "mode:=realtime", "initial_positions:=[0.0, -1.5707963, -1.5707963, 0.0, 0.0]",
                 "friction.joint_4.model:=coulomb_viscous", "friction.joint_4.values:=[1.0, 1.0, 5.0]",
                 "friction.joint_5.model:=coulomb_viscous", "friction.joint_5.values:=[1.0, 1.0, 5.0]",
                 "payload.mass:=5.0")
    probe = Probe(domain)
    w = []
    try:
        probe.node.create_subscription(WrenchStamped, "base_wrench", w.append, QOS)
        assert probe.spin_until(lambda: len(w) > 5, 20), sim.output()
        before = w[-1].wrench.force.z

        def call(srv_type, name, request):
            client = probe.node.create_client(srv_type, name)
            assert client.wait_for_service(timeout_sec=10)
            future = client.call_async(request)
            assert probe.spin_until(future.done, 10)
            return future.result()

        reply = call(SetBool, "/arm_sim/attach_payload", SetBool.Request(data=True))
        assert reply.success and "5.0 kg" in reply.message
        n = len(w)
        assert probe.spin_until(lambda: len(w) > n + 3, 10)
        assert w[-1].wrench.force.z - before == pytest.approx(-5.0 * 9.81, rel=1e-9)
        reply = call(Trigger, "/arm_sim/reset", Trigger.Request())
        assert reply.success
        n = len(w)
        assert probe.spin_until(lambda: len(w) > n + 2, 10)
        assert min(_stamp(m) for m in w[n:]) < 100_000_000, "time restarted from 0"
    finally:
        probe.close()
        sim.stop()
        assert pid_gone(sim.pid)


# ------------------------------------------------------------------ actuator safety
# the writer keeps the last state for late readers; this reader keeps every change it got
LATCHED = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL)


def _ns(seconds) -> int:
    """A time in s (float or the text of a diagnostic value) as whole ns, to compare with stamps."""
    return round(float(seconds) * 1e9)


class Rig:
    """arm_sim and a probe that answers each joint_states sample with ``command(sample)`` (None: no
    answer), and reads safety_state, diagnostics and the ground truth."""

    def __init__(self, tmp_path, domain, *params, command=None):
        self.sim = _start(tmp_path, domain, *params)
        self.probe = Probe(domain)
        self.command = command
        self.js, self.truth, self.safety, self.diag = [], [], [], []
        n = self.probe.node
        self.pub = n.create_publisher(Float64MultiArray, "effort_command", QOS)
        n.create_subscription(JointState, "joint_states", self._on_js, QOS)
        n.create_subscription(JointState, "sim/joint_states", self.truth.append, QOS)
        n.create_subscription(DiagnosticStatus, "safety_state", self.safety.append, LATCHED)
        n.create_subscription(DiagnosticArray, "diagnostics", self.diag.append, QOS)

    def _on_js(self, msg):
        self.js.append(msg)
        value = self.command(msg) if self.command is not None else None
        if value is not None:
            self.pub.publish(Float64MultiArray(data=list(value)))

    def until(self, predicate, timeout=30.0):
        assert self.probe.spin_until(predicate, timeout), self.sim.output()[-3000:]

    def state(self):
        """The last safety state: (state, level, reason, values)."""
        if not self.safety:
            return None
        s = self.safety[-1]
        return s.values[0].value, s.level[0], s.message, {kv.key: kv.value for kv in s.values}

    def call(self, name, srv_type=None):
        from std_srvs.srv import Trigger

        client = self.probe.node.create_client(srv_type or Trigger, name)
        assert client.wait_for_service(timeout_sec=20), self.sim.output()
        future = client.call_async((srv_type or Trigger).Request())
        self.until(future.done, 20)
        return future.result()

    def close(self):
        self.probe.close()
        self.sim.stop()
        assert pid_gone(self.sim.pid)


def _efforts(js):
    return [(_stamp(m), m.effort[0]) for m in js]


def _stray_lockstep_run(tmp_path, domain, stray: bool, n=150):
    """Lockstep, refusal off, a driver answering each sample with its own distinct command; with
    ``stray`` a second publisher sends three 2-element commands per sample, each before the driver's
    answer. The sim is started once it counts the publishers."""
    rig = Rig(tmp_path, domain, "autostart:=false", "refuse_multiple_publishers:=false",
              command=lambda m: [5.0 + 0.01 * (_stamp(m) // 8_000_000), 0.0, 0.0, 0.0, 0.0])
    try:
        if stray:
            stray_pub = rig.probe.node.create_publisher(Float64MultiArray, "effort_command", QOS)
            driver = rig.command

            def both(msg):
                for _ in range(3):
                    stray_pub.publish(Float64MultiArray(data=[1.0, 2.0]))
                return driver(msg) if len(rig.js) <= n else None

            rig.command = both
        else:
            driver = rig.command
            rig.command = lambda m: driver(m) if len(rig.js) <= n else None
        publishers = "2" if stray else "1"
        rig.until(lambda: rig.state() is not None and rig.state()[3]["publishers"] == publishers)
        assert rig.call("/arm_sim/start").success
        rig.until(lambda: len(rig.js) > n)
        rig.probe.spin_until(lambda: False, 0.5)  # anything more the sim would publish
        return rig.js[:], rig.state(), rig.sim.output()
    finally:
        rig.close()


def test_lockstep_a_stray_publisher_neither_advances_nor_perturbs_the_simulation(tmp_path, domain):
    """The issue's stray: 2-element commands on effort_command beside the controller. Each is rejected
    and none advances the lockstep simulation (every one did before): the run is bit-identical to the
    run without the stray, one sample per driver command, and the second publisher is an ERROR."""
    (tmp_path / "clean").mkdir()
    (tmp_path / "stray").mkdir()
    clean, clean_state, _ = _stray_lockstep_run(tmp_path / "clean", domain, stray=False)
    dirty, state, log = _stray_lockstep_run(tmp_path / "stray", domain, stray=True)
    key = lambda js: [(_stamp(m), list(m.position), list(m.velocity), list(m.effort)) for m in js]  # noqa: E731
    assert len(dirty) == len(clean) == 151, "sample 0 and one sample per driver command (150)"
    assert key(dirty) == key(clean)
    assert clean_state[1] == 0 and clean_state[0] == "running"
    assert state[0] == "running" and state[1] == 2 and state[2].startswith("2 publishers on effort_command")
    assert "rejected effort_command: effort_command has 2 values, expected 5" in log


def test_lockstep_refuses_while_two_publish_with_the_safe_effort_then_runs_again(tmp_path, domain):
    """Refusal (the default): while a second publisher sends valid commands, every command is refused
    and each sample is answered with the safe effort (time goes on: one sample per command, none
    skipped); ERROR with the reason on safety_state and diagnostics. Once it is gone the driver's
    commands are applied again; the stray's never was."""
    rig = Rig(tmp_path, domain, command=lambda m: [10.0, 0.0, 0.0, 0.0, 0.0])
    try:
        rig.until(lambda: len(rig.js) > 50)
        stray = rig.probe.node.create_publisher(Float64MultiArray, "effort_command", QOS)
        # The refusal starts when DDS reports the match; a message that overtook that report would be
        # taken (its arrival is not ordered with the event's), so the stray starts once it is refused.
        # (and once DDS has told the stray's node name, which may come after its match)
        rig.until(lambda: rig.state()[0] == "refusing" and "UNKNOWN" not in rig.state()[2])
        timer = rig.probe.node.create_timer(0.02, lambda: stray.publish(Float64MultiArray(data=[-60.0, 0, 0, 0, 0])))
        state, level, reason, values = rig.state()
        assert level == 2 and reason.startswith("2 publishers on effort_command (/probe, /probe)")
        refused_from = _ns(values["since"])
        n = len(rig.js)
        rig.until(lambda: len(rig.js) > n + 100
                  and any(d.status[0].level == b"\x02" and d.status[0].message == reason for d in rig.diag))
        rig.probe.node.destroy_timer(timer)
        rig.probe.node.destroy_publisher(stray)
        rig.until(lambda: rig.state()[0] == "running" and rig.js[-1].effort[0] == 10.0)
        refused_until = next(_ns(s.values[1].value) for s in rig.safety if s.values[0].value == "waiting"
                             and _ns(s.values[1].value) > refused_from)
        stamps = [_stamp(m) for m in rig.js]
        assert np.all(np.diff(stamps) == 8_000_000), "no period skipped or repeated"
        during = [m.effort[0] for m in rig.js if refused_from < _stamp(m) <= refused_until]
        assert len(during) > 100 and set(during) == {0.0}, "the safe effort while refusing"
        assert -60.0 not in [m.effort[0] for m in rig.js], "the stray's command never reached the actuators"
        assert 10.0 in [m.effort[0] for m in rig.js if _stamp(m) <= refused_from]
    finally:
        rig.close()


def test_realtime_watchdog_brakes_the_arm_when_commands_stop_latched_until_rearm(tmp_path, domain):
    """Realtime: 10 N·m on joint 1 for 100 samples, then silence. Within command_timeout the effort is
    the safe one (0) and the brakes stop the arm; the stop is latched (commands resumed do not clear it)
    until ~/rearm."""
    budget = [100]  # commands still to send

    def command(msg):
        if budget[0] <= 0:
            return None
        budget[0] -= 1
        return [10.0, 0.0, 0.0, 0.0, 0.0]

    rig = Rig(tmp_path, domain, "mode:=realtime", "command_timeout:=0.5", command=command)
    try:
        rig.until(lambda: rig.state() is not None and rig.state()[0] == "stopped", 60)
        state, level, reason, values = rig.state()
        assert level == 2 and reason.startswith("watchdog: no valid effort_command for")
        since = _ns(values["since"])
        last = _ns(re.search(r"last at t = ([0-9.]+) s", reason).group(1))
        assert 500_000_000 < since - last <= 508_000_000, "tripped in the first period past command_timeout"
        rig.until(lambda: rig.truth and _stamp(rig.truth[-1]) > since + 1_000_000_000)
        after = [m for m in rig.js if _stamp(m) > since]
        assert after and all(m.effort[0] == 0.0 for m in after), "safe effort from the period after the trip"
        before = [m.effort[0] for m in rig.js if last - 200_000_000 < _stamp(m) <= last]
        assert before and set(before) == {10.0}
        held = [m for m in rig.truth if _stamp(m) > since + 500_000_000]
        assert held and max(np.abs(m.velocity).max() for m in held) < 1e-12, "the brakes hold the arm still"
        budget[0] = 10**6  # commands again: still stopped
        n = len(rig.js)
        rig.until(lambda: len(rig.js) > n + 20)
        assert rig.state()[0] == "stopped" and rig.js[-1].effort[0] == 0.0
        reply = rig.call("/arm_sim/rearm")
        assert reply.success and "watchdog" in reply.message
        rig.until(lambda: rig.state()[0] == "running" and rig.js[-1].effort[0] == 10.0)
    finally:
        rig.close()


def test_emergency_stop_latches_the_safe_effort_until_rearm(tmp_path, domain):
    """Lockstep: ~/emergency_stop applies the safe effort from the next period on (past the command
    delay), the loop goes on, ERROR on safety_state and diagnostics; ~/rearm lets commands through."""
    rig = Rig(tmp_path, domain, command=lambda m: [10.0, 0.0, 0.0, 0.0, 0.0])
    try:
        rig.until(lambda: len(rig.js) > 30)
        reply = rig.call("/arm_sim/emergency_stop")
        assert reply.success and reply.message.startswith("stopped at t =")
        rig.until(lambda: rig.state()[0] == "stopped")
        state, level, reason, values = rig.state()
        assert level == 2 and reason == "emergency stop (~/emergency_stop); latched until ~/rearm"
        since = _ns(values["since"])
        n = len(rig.js)
        rig.until(lambda: len(rig.js) > n + 30)
        after = [m.effort[0] for m in rig.js if _stamp(m) > since]
        assert len(after) > 30 and set(after) == {0.0}
        assert 10.0 in [m.effort[0] for m in rig.js if _stamp(m) <= since]
        rig.until(lambda: any(d.status[0].level == b"\x02" and "emergency stop" in d.status[0].message
                              for d in rig.diag))
        assert rig.call("/arm_sim/emergency_stop").message.startswith("already stopped")
        reply = rig.call("/arm_sim/rearm")
        assert reply.success, reply.message
        rig.until(lambda: rig.state()[0] == "running" and rig.js[-1].effort[0] == 10.0)
        assert rig.call("/arm_sim/rearm").message == "nothing to re-arm: state running"
    finally:
        rig.close()
