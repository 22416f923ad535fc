"""Helpers for end-to-end tests over DDS: node processes on their own ROS_DOMAIN_ID, ended by pid,
and an in-process probe node on the same domain."""
from __future__ import annotations

import os
import signal
import subprocess
import time
from pathlib import Path

import rclpy
from ament_index_python.packages import get_package_prefix
from rclpy.executors import SingleThreadedExecutor

ROOT = Path(__file__).resolve().parents[2]


def ros_env(domain_id: int) -> dict:
    """The environment of a node process on ``domain_id`` with loopback discovery."""
    env = dict(os.environ)
    env.update(ROS_DOMAIN_ID=str(domain_id), ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST",
               PYTHONUNBUFFERED="1", RCUTILS_COLORIZED_OUTPUT="0")
    return env


def executable(package: str, name: str) -> str:
    """The path of ``package``'s executable ``name`` in the colcon install."""
    return str(Path(get_package_prefix(package)) / "lib" / package / name)


class NodeProcess:
    """A node started as its own process; ``stop()`` ends it by pid (SIGINT, SIGTERM, SIGKILL)."""

    def __init__(self, package: str, name: str, args: list[str], domain_id: int, log: Path):
        self.log_path = log
        self._log = open(log, "w")
        self.proc = subprocess.Popen([executable(package, name), *args], env=ros_env(domain_id),
                                     stdout=self._log, stderr=subprocess.STDOUT, cwd=ROOT)
        self.pid = self.proc.pid

    def alive(self) -> bool:
        """True while the process runs."""
        return self.proc.poll() is None

    def output(self) -> str:
        """Everything the process wrote so far (stdout and stderr)."""
        if not self._log.closed:
            self._log.flush()
        return self.log_path.read_text()

    def stop(self) -> int:
        """End the process by pid (SIGINT, then SIGTERM, then SIGKILL); its exit status."""
        for sig, wait in ((signal.SIGINT, 10), (signal.SIGTERM, 5), (signal.SIGKILL, 5)):
            if self.proc.poll() is not None:
                break
            os.kill(self.pid, sig)
            try:
                self.proc.wait(wait)
            except subprocess.TimeoutExpired:
                continue
        self._log.close()
        assert self.proc.poll() is not None, f"process {self.pid} is still running"
        return self.proc.returncode


def pid_gone(pid: int) -> bool:
    """True when no process ``pid`` runs any more (a zombie counts as ended)."""
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return True
    # a zombie still answers kill(pid, 0); it has ended if its state is Z
    try:
        return Path(f"/proc/{pid}/stat").read_text().split()[2] == "Z"
    except FileNotFoundError:
        return True


class Probe:
    """An rclpy node in the test process on ``domain_id``, with its own context and executor."""

    def __init__(self, domain_id: int, name: str = "probe"):
        self.context = rclpy.Context()
        rclpy.init(context=self.context, domain_id=domain_id)
        self.node = rclpy.create_node(name, context=self.context)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)

    def spin_until(self, predicate, timeout: float, step: float = 0.01) -> bool:
        """Spin until ``predicate()`` is true (True) or ``timeout`` s pass (False)."""
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            self.executor.spin_once(timeout_sec=step)
            if predicate():
                return True
        return predicate()

    def start_lockstep(self, subscriptions, links: dict, settle: float = 2.0, timeout: float = 60.0) -> None:
        """Start an arm_sim launched with ``autostart:=false`` once the loop is connected, so that no
        sample is lost at the start: every probe subscription has matched a publisher, every topic of
        ``links`` ({topic: (publishers, subscribers)}, at least) shows them in the graph, then ``settle``
        s for the writers to match the readers the graph already shows (as ``basesense experiment``:
        :func:`basesense_ros.graph_wait.start_when_connected`)."""
        from basesense_ros.graph_wait import start_when_connected

        start_when_connected(self.node, self.spin_until, links, matched=subscriptions, settle=settle,
                             timeout=timeout, service_timeout=timeout)

    def close(self) -> None:
        """Shut the probe's node, executor and context down."""
        self.executor.shutdown()
        self.node.destroy_node()
        rclpy.shutdown(context=self.context)
