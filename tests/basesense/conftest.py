"""Fixtures for the basesense command tests: a fake ament prefix with a talker and a listener,
one ROS domain per test, and a tracker that ends (and checks) every process a test starts.

The fake prefix ``<tmp>/bs_prefix`` holds package ``bs_fixture``:

* ``talker``: node ``talker`` publishing ``value`` (std_msgs/Float64, data = gain) and
  ``joint_states`` (sensor_msgs/JointState: position = [gain], velocity = [sequence number]) at
  ``rate_hz`` (default 20). Parameter ``gain`` (double, 1.0, FloatingPointRange 0..10) is
  refused above 5 with reason "gain above 5 is unsafe". Also ``label`` (string), ``count`` (int).
* ``listener``: node ``listener`` subscribing ``value``; with ``exit_after`` > 0 it exits with
  ``exit_code`` (default 3) after that many messages.
* ``sleeper``: a process that never becomes a ROS node and ignores SIGINT.
* ``share/bs_fixture/msg/{Sample,Gain}.msg``: a message type only defined by .msg files.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from basesense.ros_env import reserve_domain_id

PACKAGE = "bs_fixture"

TALKER = '''#!{python}
"""bs_fixture talker: publishes gain on 'value' and 'joint_states'."""
import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rcl_interfaces.msg import FloatingPointRange, ParameterDescriptor, SetParametersResult
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64


class Talker(Node):
    def __init__(self):
        super().__init__("talker")
        self.declare_parameter("gain", 1.0, ParameterDescriptor(
            description="value published on 'value'",
            floating_point_range=[FloatingPointRange(from_value=0.0, to_value=10.0, step=0.0)]))
        self.declare_parameter("rate_hz", 20.0)
        self.declare_parameter("label", "fixture")
        self.declare_parameter("count", 3)
        self.add_on_set_parameters_callback(self.on_set)
        self.value_pub = self.create_publisher(Float64, "value", 10)
        self.state_pub = self.create_publisher(JointState, "joint_states", 10)
        self.seq = 0
        self.timer = self.create_timer(1.0 / self.get_parameter("rate_hz").value, self.tick)
        self.get_logger().info("talker up, gain %.3f" % self.get_parameter("gain").value)

    def on_set(self, params):
        for p in params:
            if p.name == "gain" and p.value > 5.0:
                return SetParametersResult(successful=False, reason="gain above 5 is unsafe")
        return SetParametersResult(successful=True)

    def tick(self):
        gain = float(self.get_parameter("gain").value)
        self.value_pub.publish(Float64(data=gain))
        js = JointState()
        js.header.stamp = self.get_clock().now().to_msg()
        js.name = ["j1"]
        js.position = [gain]
        js.velocity = [float(self.seq)]
        self.state_pub.publish(js)
        self.seq += 1


def main():
    rclpy.init()
    node = Talker()
    try:
        while rclpy.ok():  # a bounded wait: see basesense_ros.spin
            rclpy.spin_once(node, timeout_sec=0.1)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


main()
'''

LISTENER = '''#!{python}
"""bs_fixture listener: counts messages on 'value'; optionally exits after exit_after."""
import sys

import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from std_msgs.msg import Float64


class Listener(Node):
    def __init__(self):
        super().__init__("listener")
        self.declare_parameter("exit_after", 0)
        self.declare_parameter("exit_code", 3)
        self.count = 0
        self.create_subscription(Float64, "value", self.on_value, 10)

    def on_value(self, msg):
        self.count += 1
        if self.count == 1:
            self.get_logger().info("first value %.3f" % msg.data)
        limit = self.get_parameter("exit_after").value
        if limit and self.count >= limit:
            code = self.get_parameter("exit_code").value
            print("listener exiting with code %d after %d messages" % (code, self.count),
                  flush=True)
            raise SystemExit(code)


def main():
    rclpy.init()
    node = Listener()
    try:
        while rclpy.ok():  # a bounded wait: see basesense_ros.spin
            rclpy.spin_once(node, timeout_sec=0.1)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


main()
'''

SLEEPER = '''#!{python}
"""bs_fixture sleeper: no ROS node at all; ignores SIGINT, so stopping it takes SIGTERM."""
import signal
import sys
import time

signal.signal(signal.SIGINT, lambda *_: print("sleeper ignoring SIGINT", flush=True))
print("sleeper up", sys.argv[1:], flush=True)
while True:
    time.sleep(0.1)
'''

SAMPLE_MSG = """# a message type only this fixture package defines (no Python code for it)
std_msgs/Header header
Gain[] gains
string<=8 label
"""
GAIN_MSG = "float64 value  # the gain\nuint8 KIND_FIXED=1\n"


def build_prefix(root: Path) -> Path:
    """Create the fake ament prefix under ``root`` and return it."""
    index = root / "share" / "ament_index" / "resource_index" / "packages"
    index.mkdir(parents=True, exist_ok=True)
    (index / PACKAGE).write_text("")
    lib = root / "lib" / PACKAGE
    lib.mkdir(parents=True, exist_ok=True)
    for name, text in (("talker", TALKER), ("listener", LISTENER), ("sleeper", SLEEPER)):
        path = lib / name
        path.write_text(text.replace("{python}", sys.executable))
        path.chmod(0o755)
    (lib / "README.txt").write_text("not an executable\n")
    msg = root / "share" / PACKAGE / "msg"
    msg.mkdir(parents=True, exist_ok=True)
    (msg / "Sample.msg").write_text(SAMPLE_MSG)
    (msg / "Gain.msg").write_text(GAIN_MSG)
    return root


@pytest.fixture(scope="session")
def fixture_prefix(tmp_path_factory) -> Path:
    return build_prefix(tmp_path_factory.mktemp("bs_prefix"))


class RosTestEnv:
    """The environment of one test: its ROS domain and the fake prefix on AMENT_PREFIX_PATH."""

    def __init__(self, domain_id: int, prefix: Path):
        self.domain_id = domain_id
        self.prefix = prefix

    @property
    def env(self) -> dict[str, str]:
        return dict(os.environ)


@pytest.fixture
def ros_env(fixture_prefix, monkeypatch) -> RosTestEnv:
    """A ROS domain of its own (flock-reserved in 1..101), loopback discovery, fixture prefix."""
    reservation = reserve_domain_id()
    monkeypatch.setenv("ROS_DOMAIN_ID", str(reservation.domain_id))
    monkeypatch.setenv("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    monkeypatch.setenv("PYTHONUNBUFFERED", "1")
    old = os.environ.get("AMENT_PREFIX_PATH", "")
    monkeypatch.setenv("AMENT_PREFIX_PATH",
                       os.pathsep.join(p for p in (str(fixture_prefix), old) if p))
    try:
        yield RosTestEnv(reservation.domain_id, fixture_prefix)
    finally:
        reservation.release()


def _restore_signals():  # in the child: pytest may run with SIGINT ignored (background job)
    signal.signal(signal.SIGINT, signal.SIG_DFL)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)


def pid_alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    return True


class Processes:
    """Starts processes for a test; on teardown ends each by pid and checks none is left."""

    def __init__(self, tmp_path: Path):
        self.tmp_path = tmp_path
        self.started: list[subprocess.Popen] = []
        self.watched: set[int] = set()  # grandchildren (e.g. launched nodes) to check at the end

    def start(self, args: list[str], name: str, **kwargs) -> subprocess.Popen:
        log = self.tmp_path / f"{name}.out"
        with open(log, "wb") as out:
            proc = subprocess.Popen(args, stdout=out, stderr=subprocess.STDOUT,
                                    stdin=subprocess.DEVNULL, preexec_fn=_restore_signals,
                                    **kwargs)
        proc.log = log
        self.started.append(proc)
        return proc

    def basesense(self, *args: str, name: str = "basesense") -> subprocess.Popen:
        return self.start([sys.executable, "-m", "basesense.cli", *args], name)

    def fixture_node(self, executable: str, *ros_args: str, name: str | None = None):
        from basesense.run import find_executable

        path = find_executable(PACKAGE, executable)
        return self.start([str(path), "--ros-args", *ros_args], name or executable)

    def watch(self, pid: int) -> None:
        self.watched.add(pid)

    def stop(self, proc: subprocess.Popen, signum: int = signal.SIGINT, timeout: float = 20.0):
        if proc.poll() is None:
            os.kill(proc.pid, signum)
        try:
            return proc.wait(timeout)
        except subprocess.TimeoutExpired:
            os.kill(proc.pid, signal.SIGKILL)
            proc.wait(5)
            raise

    def teardown(self) -> None:
        for proc in self.started:
            if proc.poll() is None:
                try:
                    self.stop(proc, signal.SIGINT, 10.0)
                except subprocess.TimeoutExpired:
                    pass
        leftovers = [pid for pid in self.watched | {p.pid for p in self.started}
                     if pid_alive(pid)]
        for pid in leftovers:
            os.kill(pid, signal.SIGKILL)
        assert not leftovers, f"processes left running after the test: {leftovers}"


@pytest.fixture
def processes(tmp_path) -> Processes:
    procs = Processes(tmp_path)
    try:
        yield procs
    finally:
        procs.teardown()


def wait_until(predicate, timeout: float = 30.0, interval: float = 0.1, what: str = "condition"):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        value = predicate()
        if value:
            return value
        time.sleep(interval)
    raise AssertionError(f"timed out after {timeout:g} s waiting for {what}")


def run_basesense(*args: str, timeout: float = 60.0, check: bool | None = None):
    """Run ``basesense <args>`` to completion; returns the CompletedProcess (text)."""
    result = subprocess.run([sys.executable, "-m", "basesense.cli", *args], capture_output=True,
                            text=True, timeout=timeout, stdin=subprocess.DEVNULL,
                            preexec_fn=_restore_signals)
    if check is True:
        assert result.returncode == 0, (result.stdout, result.stderr)
    return result


@pytest.fixture
def cli():
    """``cli(*args, timeout=60)``: run ``basesense`` to completion (CompletedProcess, text)."""
    return run_basesense


@pytest.fixture
def wait_for():
    """``wait_for(predicate, timeout=30, what=...)``: poll until truthy, else fail the test."""
    return wait_until
