"""start_when_connected over DDS in one process (own ROS_DOMAIN_ID): it waits for the links, settles,
calls the start service once; it names what is missing, honours stop(), and reports a refusal."""
import time

import pytest
import rclpy
from rclpy.executors import SingleThreadedExecutor
from std_msgs.msg import Float64MultiArray
from std_srvs.srv import Trigger

from basesense_ros.graph_wait import StartError, Stopped, missing_links, start_when_connected
from basesense_ros.qos import loop_qos


class Graph:
    def __init__(self, domain: int):
        self.ctx = rclpy.Context()
        rclpy.init(context=self.ctx, domain_id=domain)
        self.node = rclpy.create_node("waiter", context=self.ctx)
        self.sim = rclpy.create_node("sim", context=self.ctx)
        self.ex = SingleThreadedExecutor(context=self.ctx)
        self.ex.add_node(self.node)
        self.ex.add_node(self.sim)
        self.calls = []
        self.success = True
        self.sim.create_service(Trigger, "/sim/start", self._start)

    def _start(self, request, response):
        self.calls.append(time.monotonic())
        response.success, response.message = self.success, "ok" if self.success else "already running"
        return response

    def spin_until(self, predicate, timeout):
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            if predicate():
                return True
            self.ex.spin_once(timeout_sec=0.01)
        return predicate()

    def close(self):
        self.ex.shutdown()
        self.node.destroy_node()
        self.sim.destroy_node()
        rclpy.shutdown(context=self.ctx)


@pytest.fixture
def graph(domain, monkeypatch):
    monkeypatch.setenv("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    g = Graph(domain)
    yield g
    g.close()


LINKS = {"effort_command": (1, 1)}


def test_missing_links_name_the_topic_and_the_count(graph):
    assert missing_links(graph.node, LINKS) == ["effort_command: 0 of 1 publishers",
                                                "effort_command: 0 of 1 subscribers"]
    with pytest.raises(StartError, match=r"did not connect within 0.3 s \(missing: effort_command: 0 of 1"):
        start_when_connected(graph.node, graph.spin_until, LINKS, service="/sim/start", timeout=0.3)
    assert graph.calls == []


def test_starts_once_after_the_links_and_the_settle(graph):
    graph.sim.create_subscription(Float64MultiArray, "effort_command", lambda m: None, loop_qos())
    pub = graph.node.create_publisher(Float64MultiArray, "effort_command", loop_qos())
    polls = []
    t0 = time.monotonic()
    start_when_connected(graph.node, graph.spin_until, LINKS, matched=[pub], poll=lambda: polls.append(1),
                         ready=lambda: len(polls) > 3, settle=0.3, service="/sim/start", timeout=10.0)
    assert len(graph.calls) == 1 and graph.calls[0] - t0 >= 0.3 and len(polls) > 3
    assert pub.get_subscription_count() == 1 and missing_links(graph.node, LINKS) == []


def test_a_refusal_and_a_stop_are_reported(graph):
    graph.success = False
    with pytest.raises(StartError, match="/sim/start refused to start: already running"):
        start_when_connected(graph.node, graph.spin_until, {}, settle=0.0, service="/sim/start", timeout=5.0)
    with pytest.raises(Stopped):
        start_when_connected(graph.node, graph.spin_until, LINKS, stop=lambda: True, service="/sim/start")
    with pytest.raises(StartError, match="/nowhere/start did not appear within 0.2 s"):
        start_when_connected(graph.node, graph.spin_until, {}, settle=0.0, service="/nowhere/start",
                             service_timeout=0.2)
    assert len(graph.calls) == 1
