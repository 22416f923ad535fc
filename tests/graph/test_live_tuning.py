"""Live tuning over DDS with the basesense command: a gain set with `basesense param set` while the
lockstep graph runs changes the controller's behaviour from the next cycle; a bad value is refused
with the node's reason."""
import subprocess
import sys

import numpy as np
import pytest
from rclpy.qos import QoSProfile, ReliabilityPolicy
from std_msgs.msg import Float64MultiArray

from basesense.graph import Graph
from basesense.launch import LaunchedGraph
from basesense.ros_env import RosSession

pytestmark = pytest.mark.slow


def _graph():
    return Graph.from_dict({"nodes": [
        {"package": "arm_sim", "executable": "arm_sim", "name": "arm_sim",
         "params_files": ["config/puma550.yaml"], "parameters": {"mode": "lockstep"}},
        {"package": "joint_controllers", "executable": "joint_controller", "name": "joint_controller",
         "params_files": ["config/controllers/puma550_table2_1.yaml"],
         "parameters": {"controller": {"joint_1": "pd"},
                        "trajectory": {"type": "sine", "joints": ["joint_1"], "amplitude": [0.05],
                                       "frequency": [0.5], "speed": [0.0]}}},
    ]}, base_dir=".")


def _param(domain, *args):
    return subprocess.run([sys.executable, "-m", "basesense.cli", "param", *args, "--domain-id", str(domain)],
                          capture_output=True, text=True, timeout=60)


def test_param_set_changes_the_running_controller(tmp_path):
    with LaunchedGraph(_graph(), run_dir=tmp_path / "graph") as graph:
        with RosSession("test", graph.domain_id) as session:
            states = []
            qos = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE)
            session.node.create_subscription(Float64MultiArray, "controller_state",
                                             lambda m: states.append(np.array(m.data)), qos)
            assert session.spin_until(lambda: len(states) > 100, 30)
            command = lambda rows: np.array([r[1 + 3] for r in rows])  # noqa: E731  joint_1's command
            assert np.abs(command(states[-50:])).max() > 1.0, "PD drives joint 1 along the sine"
            refused = _param(graph.domain_id, "set", "/joint_controller", "gains.joint_1.kp", "-5.0")
            assert refused.returncode != 0 and "gains.joint_1.kp" in (refused.stdout + refused.stderr)
            for gain in ("kp", "kd"):
                ok = _param(graph.domain_id, "set", "/joint_controller", f"gains.joint_1.{gain}", "0.0")
                assert ok.returncode == 0, ok.stderr
            session.spin_for(1.0)  # drain what queued while the CLI ran
            changed = max(r[0] for r in states)  # sim time (s) by which the change was in effect
            later = lambda: [r for r in states if r[0] > changed]  # noqa: E731
            assert session.spin_until(lambda: len(later()) > 30, 30)
            after = later()
            # joint 1's axis is vertical: with kp = kd = 0 its command is the zero gravity feed-forward
            assert len(after) > 20 and np.abs(command(after)).max() < 1e-9
            got = _param(graph.domain_id, "get", "/joint_controller", "gains.joint_1.kp")
            assert got.returncode == 0 and "0.0" in got.stdout
    assert all(p.returncode is not None for p in graph.processes.values())
