"""The payload_estimator node over DDS: the reference unloaded at rest, the load attached in arm_sim, the
``payload`` topic (geometry_msgs/InertiaStamped) and ``~/accept_payload`` setting ft_estimator's and
joint_controller's payload.* parameters. One graph (own ROS_DOMAIN_ID, every process ended by pid)."""
from __future__ import annotations

import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
LOAD = 2.5  # kg


@pytest.mark.slow
def test_payload_topic_and_accept_service(tmp_path):
    from geometry_msgs.msg import InertiaStamped
    from rcl_interfaces.srv import GetParameters
    from std_srvs.srv import SetBool, Trigger

    from basesense.graph import Graph
    from basesense.launch import LaunchedGraph
    from basesense.ros_env import RosSession
    from basesense_ros.graph_wait import start_when_connected

    graph = Graph.from_dict({
        "env": {"RCUTILS_COLORIZED_OUTPUT": "0"},
        "nodes": [
            {"package": "arm_sim", "executable": "arm_sim", "name": "arm_sim", "params_files": ["puma550.yaml"],
             "parameters": {"autostart": False, "payload": {"mass": LOAD},
                            "sensor": {"noise_sigma": [0.5, 0.5, 0.5, 0.05, 0.05, 0.05]}}},
            {"package": "joint_controllers", "executable": "joint_controller", "name": "joint_controller",
             "params_files": ["controllers/puma550_table2_1.yaml"],
             "parameters": {"controller": {"joint_1": "pd"}, "trajectory": {"type": "hold"}}},
            {"package": "ft_estimator", "executable": "ft_estimator", "name": "ft_estimator",
             "parameters": {"robot": "puma550", "mode": "static"}},
            {"package": "identification", "executable": "payload_estimator", "name": "payload_estimator",
             "parameters": {"robot": "puma550", "publish_period": 0.1}},
        ]}, base_dir=ROOT / "config")
    received: list = []
    with LaunchedGraph(graph, run_dir=tmp_path / "logs") as launched:
        with RosSession("test_payload", launched.domain_id) as s:
            sub = s.node.create_subscription(InertiaStamped, "/payload", received.append, 10)
            # the lockstep loop started once every link is matched (no first sample lost)
            start_when_connected(s.node, s.spin_until, {"joint_states": (1, 3), "base_wrench": (1, 2),
                                                        "estimated_joint_torque": (1, 1), "effort_command": (1, 1),
                                                        "payload": (1, 1)}, matched=[sub], timeout=60.0)
            ref = s.node.create_client(Trigger, "/payload_estimator/capture_reference")
            accept = s.node.create_client(Trigger, "/payload_estimator/accept_payload")
            attach = s.node.create_client(SetBool, "/arm_sim/attach_payload")
            for c in (ref, accept, attach):
                assert c.wait_for_service(timeout_sec=30.0), c.srv_name

            # nothing to accept before a reference and a loaded stop: a clear refusal
            answer = s.call(accept.call_async(Trigger.Request()), 10.0, "accept_payload")
            assert not answer.success and "capture_reference" in answer.message

            end = time.monotonic() + 60.0
            while not (answer := s.call(ref.call_async(Trigger.Request()), 10.0, "capture_reference")).success:
                assert time.monotonic() < end, answer.message
                s.spin_for(0.2)
            assert s.call(attach.call_async(SetBool.Request(data=True)), 10.0, "attach_payload").success
            # the arm sags under the load, the controller holds it: the stops of the loaded arm
            assert s.spin_until(lambda: len(received) >= 5 and abs(received[-1].inertia.m - LOAD) < 0.01 * LOAD,
                                60.0), [r.inertia.m for r in received[-5:]]
            msg = received[-1]
            assert msg.header.frame_id == "tool0"
            assert abs(msg.inertia.com.x) < 0.005 and abs(msg.inertia.com.y) < 0.005  # the sim's load: at tool0

            answer = s.call(accept.call_async(Trigger.Request()), 20.0, "accept_payload")
            assert answer.success, answer.message
            for node in ("ft_estimator", "joint_controller"):
                get = s.node.create_client(GetParameters, f"/{node}/get_parameters")
                assert get.wait_for_service(timeout_sec=10.0)
                values = s.call(get.call_async(GetParameters.Request(names=["payload.mass", "payload.frame"])),
                                10.0, "get_parameters").values
                assert abs(values[0].double_value - LOAD) < 0.01 * LOAD, (node, values[0])
                assert values[1].string_value == "tool0"
        alive = {n: p.alive() for n, p in launched.processes.items()}
    assert all(alive.values()), alive
