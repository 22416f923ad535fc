"""Benchmark of contact sensing: per-sample cost of the estimator, and the node at 1 kHz (not a test).

    python bench/contact_estimator.py [--samples 3000] [--seconds 5] [--robot puma550]

1. Compute, in-process: ``ContactEstimator.update`` per sample on the offline twin's 20 deg/s
   multi-joint motion (experiments.contact_twin), without contact, and with a 30 N contact on
   link_2 (isolation runs on each of the first ``isolation.window`` samples of a contact).
2. The node: contact_estimator as its own process (own ROS_DOMAIN_ID, localhost discovery), this
   process publishing joint_states + base_wrench of a free motion (at rest 0.2 s, then every joint
   0.2 rad sines at 0.5 Hz, the wrench of that motion plus 0.5 N noise: no contact) at 1 kHz (stamps 1 ms apart, paced by the wall
   clock) for ``--seconds``; the node's own per-sample time (its diagnostics: estimate + publish,
   median and 99th percentile of the last 1000 samples) and whether it kept up (every sample
   answered on ``contact``, the last one within 50 ms of being sent). Goal: median below 0.5 ms.
"""
from __future__ import annotations

import argparse
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]


def _pct(x) -> str:
    x = np.asarray(x, dtype=float)
    return f"median {np.median(x):.3f}  p90 {np.percentile(x, 90):.3f}  p99 {np.percentile(x, 99):.3f}  max {x.max():.3f}"


def compute(robot: str, samples: int) -> dict:
    from contact_sensing.estimator import ContactConfig, ContactEstimator
    from contact_sensing.residual import ResidualModel
    from experiments import contact_twin as ct

    r = ct.rig(robot)
    motion = ct.fast_motion(robot, 20.0, duration=samples * ct.ROBOTS[robot]["period"])
    out = {}
    for name, contacts in (("free", ()), ("contact", (ct.Contact("link_2", np.zeros(3), np.array([0, 0, -30.0]),
                                                                 float(motion.t[200]), 0.2),))):
        rec = ct.record(r.true, motion, contacts, seed=3)
        est = ContactEstimator(ResidualModel(r.ident, r.band, r.filter, r.calibration, tare=ct.TARE,
                                         matched=r.matched), r.geometry,
                               ContactConfig(reaction="none", guard=ct.guard(r)))
        times = []
        for k in range(motion.t.size):
            t0 = time.perf_counter_ns()
            est.update(motion.t[k], rec.q_encoder[k], rec.measured[k])
            times.append(time.perf_counter_ns() - t0)
        times = np.array(times[20:]) * 1e-3
        out[name] = times
        print(f"[compute] {robot} {name:8s} ContactEstimator.update µs: {_pct(times)}")
    return out


def node_at_1khz(robot: str, seconds: float, domain: int) -> None:
    import rclpy
    from diagnostic_msgs.msg import DiagnosticArray
    from geometry_msgs.msg import WrenchStamped
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    from sensor_msgs.msg import JointState

    from arm_description import urdf_path
    from arm_description.model import ArmModel
    from basesense_ros import messages as m

    env = dict(os.environ, ROS_DOMAIN_ID=str(domain), ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST")
    from ament_index_python.packages import get_package_prefix
    exe = Path(get_package_prefix("contact_sensing")) / "lib" / "contact_sensing" / "contact_estimator"
    log = open("/tmp/bench_contact_estimator.log", "w")
    proc = subprocess.Popen([str(exe), "--ros-args", "-p", f"robot:={robot}", "-p", "reaction:=none",
                             "-p", "stamp_tolerance:=0.0004", "--params-file", str(ROOT / "config" / "contact_estimator.yaml")],
                            env=env, stdout=log, stderr=subprocess.STDOUT, cwd=ROOT)
    context = rclpy.Context()
    rclpy.init(context=context, domain_id=domain)
    node = rclpy.create_node("bench_contact", context=context)
    ex = SingleThreadedExecutor(context=context)
    ex.add_node(node)
    qos = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE)
    answered, diag = [], []
    node.create_subscription(DiagnosticArray, "contact", lambda msg: answered.append(time.perf_counter()), qos)
    node.create_subscription(DiagnosticArray, "diagnostics", diag.append, qos)
    js = node.create_publisher(JointState, "joint_states", qos)
    ws = node.create_publisher(WrenchStamped, "base_wrench", qos)
    try:
        end = time.monotonic() + 60
        while time.monotonic() < end and not (js.get_subscription_count() and ws.get_subscription_count()):
            ex.spin_once(timeout_sec=0.05)
        t_settle = time.monotonic() + 2.0
        while time.monotonic() < t_settle:
            ex.spin_once(timeout_sec=0.05)
        model = ArmModel.from_urdf(urdf_path(robot))
        n = model.nq
        q0 = np.zeros(n)
        rng = np.random.default_rng(0)
        N = int(seconds * 1000)
        t = np.arange(N) * 1e-3
        x = np.clip((t - 0.2) / 1.0, 0.0, 1.0)  # at rest for the tare, then a smooth start
        env = x * x * x * (x * (6 * x - 15) + 10)
        Q = q0 + 0.2 * env[:, None] * np.sin(2 * np.pi * 0.5 * t[:, None] + np.arange(n))
        V = np.gradient(Q, t, axis=0)
        A = np.gradient(V, t, axis=0)
        W = np.array([model.base_wrench(Q[k], V[k], A[k]) for k in range(N)]) + rng.normal(size=(N, 6)) * 0.5
        start = time.perf_counter()
        sent_at = []
        for k in range(N):
            target = start + k * 1e-3
            while time.perf_counter() < target:
                ex.spin_once(timeout_sec=0)
            stamp = m.time_from_ns(k * 1_000_000)
            js.publish(m.joint_state(model.joint_names, stamp, Q[k]))
            ws.publish(m.wrench_stamped(W[k], "base_ft_sensor", stamp))
            sent_at.append(time.perf_counter())
        end = time.monotonic() + 5.0
        while time.monotonic() < end and len(answered) < N:
            ex.spin_once(timeout_sec=0.01)
        lag = (answered[-1] - sent_at[-1]) * 1e3 if answered else float("nan")
        diag.clear()
        end = time.monotonic() + 3.0
        while time.monotonic() < end and not any(s.name == "contact_estimator" for d in diag for s in d.status):
            ex.spin_once(timeout_sec=0.05)
        values = next(({kv.key: kv.value for kv in s.values} for d in reversed(diag) for s in d.status
                       if s.name == "contact_estimator"), {})
        rate = N / (sent_at[-1] - start)
        print(f"[node] {robot}: sent {N} samples at {rate:.0f} Hz, answered {len(answered)}, last answer "
              f"{lag:.1f} ms after the last sample; node per-sample time ms: median "
              f"{values.get('compute_median_ms')}  p99 {values.get('compute_p99_ms')} (last 1000 samples); detections "
              f"{values.get('detections')}; load average {os.getloadavg()[0]:.1f}")
    finally:
        ex.shutdown()
        node.destroy_node()
        rclpy.shutdown(context=context)
        os.kill(proc.pid, signal.SIGINT)
        try:
            proc.wait(10)
        except subprocess.TimeoutExpired:
            os.kill(proc.pid, signal.SIGKILL)
            proc.wait(5)
        log.close()


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--samples", type=int, default=3000)
    ap.add_argument("--seconds", type=float, default=5.0)
    ap.add_argument("--robot", default="puma550")
    ap.add_argument("--domain", type=int, default=None)
    args = ap.parse_args()
    compute(args.robot, args.samples)
    from basesense.ros_env import reserve_domain_id
    if args.domain is not None:
        node_at_1khz(args.robot, args.seconds, args.domain)
    else:
        with reserve_domain_id() as reservation:
            node_at_1khz(args.robot, args.seconds, reservation.domain_id)
    return 0


if __name__ == "__main__":
    sys.exit(main())
