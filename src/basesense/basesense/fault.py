"""``basesense fault``: test a set-up under faults with the fault_injector node (package fault_injection).

  basesense fault check <scenario.yaml>...   read the scenario(s), print their timelines (exit 1 if bad)
  basesense fault run <scenario.yaml>        run the fault_injector node with the scenario against a
                                             running graph, and carry out its kill_node faults
  basesense fault kill <node>                SIGKILL one node of a graph that `basesense launch` or
                                             `basesense experiment` started

The injector relays ``base_wrench_raw`` to ``base_wrench``: start the graph with the sensor's output
remapped (arm_sim: ``remappings: {base_wrench: base_wrench_raw}`` in the graph file), then
``basesense fault run``. Scenario files: ``config/faults/`` (format: ``fault_injection.scenario``).

A graph is found by the ``processes.yaml`` its launcher keeps in its run folder (``--run-dir``, else
the newest under ``runs/`` that has the node running); a node is killed by its pid only while that
pid still runs the command the launcher started. ``basesense launch`` stops the whole graph when one
of its nodes dies (a killed node included): kill a node of a graph started otherwise, or of a
``basesense experiment fault-campaign`` run, to see the others react.
"""
from __future__ import annotations

import argparse
import os
import signal
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import yaml

from .ros_env import CommandError, RosSession, full_node_name, ros_child_env

FAULTS_TOPIC = "faults"  # the injector's ~/faults


@dataclass(frozen=True)
class GraphNode:
    """A node of a launched graph as its launcher recorded it (``processes.yaml``)."""

    name: str
    full_name: str
    pid: int
    command: list[str]
    run_dir: Path
    domain_id: int | None

    def running(self) -> bool:
        """The pid is alive and still runs the command the launcher started (not a reused pid)."""
        try:
            cmdline = Path(f"/proc/{self.pid}/cmdline").read_bytes().split(b"\0")
            state = Path(f"/proc/{self.pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
        except (FileNotFoundError, ProcessLookupError, IndexError):
            return False
        args = [c.decode(errors="replace") for c in cmdline if c]
        # a script's interpreter (its #! line) comes before the command the launcher ran
        return state != "Z" and args[-len(self.command):] == self.command and len(args) <= len(self.command) + 2


def read_processes(path: Path) -> list[GraphNode]:
    """The nodes listed in a launcher's ``processes.yaml``; :class:`CommandError` if it cannot be read."""
    try:
        data = yaml.safe_load(path.read_text()) or {}
        nodes = data["nodes"]
        return [GraphNode(name, str(n.get("full_name") or full_node_name(name)), int(n["pid"]),
                          [str(c) for c in n["command"]], path.parent, data.get("domain_id"))
                for name, n in nodes.items()]
    except FileNotFoundError:
        raise CommandError(f"{path}: not found (a graph's run folder holds the processes.yaml its launcher "
                           "writes)") from None
    except (yaml.YAMLError, KeyError, TypeError, ValueError, AttributeError) as err:
        raise CommandError(f"{path}: not a launcher's processes.yaml ({err})") from None


def _runs_roots() -> list[Path]:
    from experiments.paths import config_root

    roots = []
    for root in (Path("runs"), config_root() / "runs"):
        if root.is_dir() and root.resolve() not in [r.resolve() for r in roots]:
            roots.append(root)
    return roots


def find_node(node: str, run_dir: Path | None = None) -> GraphNode:
    """The running node named ``node`` (name or full name) of the graph in ``run_dir``, else of the
    newest launched graph under ``runs/`` that has it running."""
    if run_dir is not None:
        files = [Path(run_dir) / "processes.yaml"]
        if not files[0].is_file():
            raise CommandError(f"{run_dir}: no processes.yaml (give the run folder of `basesense launch` or "
                               "of one controller of an experiment, runs/<experiment>/logs/<controller>)")
    else:
        files = sorted((p for root in _runs_roots() for p in root.rglob("processes.yaml")),
                       key=lambda p: p.stat().st_mtime, reverse=True)
    wanted = full_node_name(node)
    running = []
    for path in files:
        for n in read_processes(path):
            if n.running():
                running.append(n)
                if wanted in (n.full_name, full_node_name(n.name)):
                    return n
    where = str(run_dir) if run_dir is not None else " and ".join(str(r) for r in _runs_roots()) or "runs/"
    found = ", ".join(sorted({f"{n.full_name} ({n.run_dir})" for n in running})) or "none"
    raise CommandError(f"no running node {wanted!r} in a graph launched by basesense under {where}; "
                       f"running nodes: {found}")


def kill(node: GraphNode, timeout: float = 5.0) -> None:
    """SIGKILL ``node`` by pid and wait until it is gone."""
    try:
        os.kill(node.pid, signal.SIGKILL)
    except ProcessLookupError:
        return
    end = time.monotonic() + timeout
    while node.running() and time.monotonic() < end:
        time.sleep(0.01)
    if node.running():
        raise CommandError(f"{node.full_name} (pid {node.pid}) still runs {timeout:g} s after SIGKILL")


def _check(args: argparse.Namespace) -> int:
    from fault_injection.scenario import ScenarioError, load_scenario

    for path in args.scenario:
        try:
            print(load_scenario(path).describe())
        except ScenarioError as err:
            raise CommandError(str(err)) from None
    return 0


def _kill(args: argparse.Namespace) -> int:
    node = find_node(args.node, Path(args.run_dir) if args.run_dir else None)
    kill(node)
    print(f"killed {node.full_name} (pid {node.pid}) of the graph in {node.run_dir}")
    return 0


def kill_announced(msg, done: set[str], run_dir: Path | None, say=print) -> None:
    """Carry out the kill_node faults that ``msg`` (the injector's ~/faults DiagnosticArray) shows
    active and that are not in ``done`` yet."""
    for status in msg.status:
        values = {kv.key: kv.value for kv in status.values}
        if status.hardware_id == "kill_node" and status.message == "active" and status.name not in done:
            done.add(status.name)
            target = find_node(values["node"], run_dir)
            kill(target)
            stamp = msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9
            say(f"[fault] {status.name}: killed {target.full_name} (pid {target.pid}) at the sample "
                f"stamped {stamp:.6f} s")


def _run(args: argparse.Namespace) -> int:
    from diagnostic_msgs.msg import DiagnosticArray
    from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy

    from fault_injection.scenario import ScenarioError, load_scenario
    from .run import find_executable

    try:
        scenario = load_scenario(args.scenario)
    except ScenarioError as err:
        raise CommandError(str(err)) from None
    run_dir = Path(args.run_dir) if args.run_dir else None
    domain = args.domain_id
    if run_dir is not None and domain is None:
        nodes = read_processes(run_dir / "processes.yaml")
        domain = nodes[0].domain_id if nodes else None
    kills = [f for f in scenario.faults if f.kind == "kill_node"]
    for fault in kills:  # every node to kill must be found before the run, not at its onset
        find_node(fault.node, run_dir)
    env = ros_child_env(domain) if domain is not None else dict(os.environ)
    command = [str(find_executable("fault_injection", "fault_injector")), "--ros-args", "-r",
               f"__node:={args.name}", "-p", f"scenario_file:={Path(args.scenario).resolve()}"]
    if args.command_length:
        command += ["-p", f"command_length:={args.command_length}"]
    for remap in args.remap or []:
        command += ["-r", remap]
    print(scenario.describe(), file=sys.stderr)
    proc = subprocess.Popen(command, env=env)
    done: set[str] = set()
    stop = []
    previous = {s: signal.signal(s, lambda signum, _f: stop.append(signum)) for s in (signal.SIGINT, signal.SIGTERM)}
    try:
        with RosSession("fault", int(env.get("ROS_DOMAIN_ID", "0") or 0)) as session:
            qos = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE,
                             durability=DurabilityPolicy.TRANSIENT_LOCAL)
            session.node.create_subscription(
                DiagnosticArray, f"{full_node_name(args.name)}/{FAULTS_TOPIC}",
                lambda msg: kill_announced(msg, done, run_dir, lambda t: print(t, file=sys.stderr)), qos)
            while proc.poll() is None and not stop:
                session.spin_once(0.05)
    finally:
        if proc.poll() is None:
            proc.send_signal(signal.SIGINT)
            try:
                proc.wait(5.0)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait()
        for s, handler in previous.items():
            signal.signal(s, handler)
    code = proc.returncode
    if code not in (0, -signal.SIGINT) and not stop:
        raise CommandError(f"the fault_injector exited with code {code}")
    return 0


def add_parser(subparsers) -> None:
    """The ``fault`` command (check, run, kill) on ``subparsers``."""
    parser = subparsers.add_parser("fault", help="inject sensor and command faults into a running graph",
                                   description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="fault_command", metavar="<check|run|kill>", required=True)
    p = sub.add_parser("check", help="read scenario files and print their timelines")
    p.add_argument("scenario", nargs="+", help="scenario YAML file(s) (config/faults/)")
    p.set_defaults(func=_check)
    p = sub.add_parser("run", help="run the fault_injector with a scenario; carry out its kill_node faults")
    p.add_argument("scenario", help="scenario YAML file (config/faults/)")
    p.add_argument("--run-dir", help="run folder of the graph (its processes.yaml: domain id, nodes to kill); "
                   "default: ROS_DOMAIN_ID, and the newest graph under runs/ for kills")
    p.add_argument("--domain-id", type=int, default=None, help="ROS domain id (default: the graph's, else "
                   "$ROS_DOMAIN_ID)")
    p.add_argument("--name", default="fault_injector", help="node name (default fault_injector)")
    p.add_argument("--command-length", type=int, default=0,
                   help="entries of a stray command without its own length (default: as seen on effort_command)")
    p.add_argument("-r", "--remap", action="append", metavar="FROM:=TO",
                   help="topic remapping, e.g. base_wrench_raw:=/ft/raw (repeatable)")
    p.set_defaults(func=_run)
    p = sub.add_parser("kill", help="SIGKILL a node of a graph started by basesense launch / experiment")
    p.add_argument("node", help="node name, e.g. ft_estimator")
    p.add_argument("--run-dir", help="the graph's run folder (default: the newest under runs/ running the node)")
    p.set_defaults(func=_kill)
