"""arm_sim (lockstep) and joint_controller as separate processes over DDS: the arm tracks a step, one
command per sample, a gain set through the parameter service acts from one sample on, an
out-of-range gain is refused with the reason. Own ROS_DOMAIN_ID; every process ended by pid."""
import math

import numpy as np
import pytest
import yaml
from rcl_interfaces.srv import SetParameters
from rclpy.parameter import Parameter
from rclpy.qos import QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray

from support.dds import NodeProcess, Probe, pid_gone

pytestmark = pytest.mark.slow
QOS = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE)
STEP = 1.0 * math.pi / 180  # rad


def _ns(stamp):
    return stamp.sec * 10**9 + stamp.nanosec


def _set(probe, params, timeout=10.0):
    client = probe.node.create_client(SetParameters, "/joint_controller/set_parameters")
    assert client.wait_for_service(timeout_sec=timeout)
    future = client.call_async(SetParameters.Request(parameters=[p.to_parameter_msg() for p in params]))
    assert probe.spin_until(future.done, timeout)
    return future.result().results


def test_step_tracking_live_gain_change_and_refusal(tmp_path, domain):
    DOMAIN = domain
    # started by the probe once its own subscriptions have matched: with autostart the loop can run
    # before them and the probe sees a later stretch (the step already settled)
    sim = NodeProcess("arm_sim", "arm_sim", ["--ros-args", "--params-file", "config/puma550.yaml",
                                             "-p", "autostart:=false"], DOMAIN,
                      tmp_path / "arm_sim.log")
    ctl = NodeProcess("joint_controllers", "joint_controller",
                      ["--ros-args", "--params-file", "config/controllers/puma550_table2_1.yaml",
                       "-p", "controller.joint_1:=pd", "-p", "trajectory.type:=step",
                       "-p", f"trajectory.amplitude:=[{STEP}]", "-p", "trajectory.start_time:=0.1"],
                      DOMAIN, tmp_path / "joint_controller.log")
    probe = Probe(DOMAIN)
    states, js = [], {}
    try:
        subs = [probe.node.create_subscription(Float64MultiArray, "controller_state", states.append, QOS),
                probe.node.create_subscription(JointState, "joint_states",
                                               lambda m: js.__setitem__(_ns(m.header.stamp), m), QOS)]
        probe.start_lockstep(subs, {"joint_states": (1, 2), "effort_command": (1, 1)})
        assert probe.spin_until(lambda: len(states) > 300, 60), sim.output() + ctl.output()
        stamps = np.array([s.data[0] for s in states])
        assert stamps[0] < 0.1, f"the probe saw the loop from {stamps[0]} s on, after the step began"
        assert np.allclose(np.diff(stamps[:300]), 0.008), "one command per 8 ms sample, none twice"
        row = np.array(states[299].data[1:]).reshape(5, 6)
        desired, actual, error = row[0, :3]
        assert desired - row[0, 1] == pytest.approx(error)
        moved = actual - np.array(states[0].data[1:]).reshape(5, 6)[0, 1]
        assert moved > 0.85 * STEP, "the arm tracks the step"
        # PD against stiction F(0) = 6.8 N·m: the residual error is at most about F(0) / Kp
        gains = yaml.safe_load(open("config/controllers/puma550_table2_1.yaml"))["joint_controller"][
            "ros__parameters"]["gains"]["joint_1"]
        kp, kd = gains["kp"], gains["kd"]
        assert abs(error) < 1.5 * 6.82 / kp
        # a gain set through the parameter service
        n_before = len(states)
        res = _set(probe, [Parameter("gains.joint_1.kp", value=2 * kp)])
        assert res[0].successful, res[0].reason
        assert probe.spin_until(lambda: len(states) > n_before + 100, 30)

        def kp_seen(s):  # command = kp e + kd (0 - v) (+ g = 0 for the vertical joint 1)
            r = np.array(s.data[1:]).reshape(5, 6)[0]
            sample = js.get(round(s.data[0] * 1e9))  # its joint_states may not have reached us yet
            if sample is None or abs(r[2]) <= 2e-5:
                return math.nan
            return (r[3] + kd * sample.velocity[0]) / r[2]

        seen = np.array([kp_seen(s) for s in states[n_before - 20:]])
        ok = np.isfinite(seen)
        old = np.isclose(seen, kp, rtol=1e-3)
        new = np.isclose(seen, 2 * kp, rtol=1e-3)
        assert np.all(old[ok] | new[ok]), seen[ok & ~old & ~new]
        first_new = np.flatnonzero(new)[0]
        assert not np.any(old[first_new:]), "from one sample on, every command uses the new gain"
        assert np.any(old[:first_new])
        # refusals, with the reason, leave the gain as it was
        res = _set(probe, [Parameter("gains.joint_1.kp", value=-5.0)])
        assert not res[0].successful and "gains.joint_1.kp" in res[0].reason and "-5.0" in res[0].reason
        assert "Min: 0.0" in res[0].reason, res[0].reason
        res = _set(probe, [Parameter("gains.joint_1.kd", value=float("nan"))])
        assert not res[0].successful and "gains.joint_1.kd" in res[0].reason
        n = len(states)
        assert probe.spin_until(lambda: len(states) > n + 20, 30)
        assert np.nanmax(np.abs([kp_seen(s) - 2 * kp for s in states[n:]])) < 1e-3 * kp
    finally:
        probe.close()
        codes = ctl.stop(), sim.stop()
        assert pid_gone(ctl.pid) and pid_gone(sim.pid)
    assert codes == (0, 0), ctl.output() + sim.output()


def test_torque_loop_with_the_estimator_in_lockstep(tmp_path, domain):
    """arm_sim + ft_estimator (tare mode, thesis form) + joint_controller (torque loop, Table 2.1 gains):
    one command per sample in lockstep, and the offline tracking quality (about 0.004 deg RMS)."""
    from ament_index_python.packages import PackageNotFoundError, get_package_prefix

    try:
        get_package_prefix("ft_estimator")
    except PackageNotFoundError:
        pytest.skip("ft_estimator is not built")
    sim = NodeProcess("arm_sim", "arm_sim", ["--ros-args", "--params-file", "config/puma550.yaml",
                                             "-p", "autostart:=false"], domain,
                      tmp_path / "arm_sim.log")
    est = NodeProcess("ft_estimator", "ft_estimator", ["--ros-args", "-p", "mode:=tare", "-p", "remove_gravity:=true"],
                      domain, tmp_path / "ft_estimator.log")
    ctl = NodeProcess("joint_controllers", "joint_controller",
                      ["--ros-args", "--params-file", "config/controllers/puma550_table2_1.yaml"], domain,
                      tmp_path / "joint_controller.log")
    probe = Probe(domain)
    states, truth = [], {}
    procs = (ctl, est, sim)
    try:
        subs = [probe.node.create_subscription(Float64MultiArray, "controller_state", states.append, QOS),
                probe.node.create_subscription(JointState, "sim/joint_states",
                                               lambda m: truth.__setitem__(_ns(m.header.stamp), m.position[0]), QOS)]
        # started once the probe's subscriptions have matched (with autostart the loop can run seconds
        # before the probe sees sim/joint_states, and most samples lack their truth)
        probe.start_lockstep(subs, {"joint_states": (1, 2), "base_wrench": (1, 1),
                                    "estimated_joint_torque": (1, 1), "effort_command": (1, 1)})
        n = 750  # 6 s of sim time: one triangle period and a bit
        assert probe.spin_until(lambda: len(states) >= n, 120), ctl.output() + est.output()
        data = np.array([s.data for s in states[:n]])
        assert np.allclose(np.diff(data[:, 0]), 0.008), "one command per sample"
        # The estimator's first estimates can be lost while its publisher is still matching the
        # controller's subscription (discovery, slow on a loaded machine): the controller answers those
        # samples on estimate_timeout (documented contract). From the first estimate on, every sample has one.
        has = np.isfinite(data[:, 1 + 5])
        first = int(np.argmax(has))
        assert has.any() and first < 50, f"first estimate at sample {first}"
        assert np.all(has[first:]), "tau_est of joint 1 present on every sample after the first"
        e = [math.degrees(d[1] - truth[round(d[0] * 1e9)]) for d in data if round(d[0] * 1e9) in truth]
        assert len(e) > 0.9 * n
        rms = float(np.sqrt(np.mean(np.square(e))))
        print(f"\nDDS torque loop, 6 s: RMS {rms:.5f} deg, max {np.abs(e).max():.5f} deg")
        assert rms < 0.008
    finally:
        probe.close()
        codes = [p.stop() for p in procs]
        assert all(pid_gone(p.pid) for p in procs)
    assert codes == [0, 0, 0], ctl.output() + est.output() + sim.output()
