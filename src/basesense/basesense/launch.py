"""``basesense launch <graph.yaml>``: start a graph of nodes, one process each (or, for the nodes of
a ``process:`` group or with ``--compose``, several in one: :mod:`basesense.compose`); stop it cleanly.

The graph file format is described in :mod:`basesense.graph` (repeated at the end of this help).

What happens:

1. A ROS domain id is chosen (``--domain-id``, else a random one in 1..101 that no other basesense
   launcher or test on this machine holds) and printed. Every node runs with ``ROS_DOMAIN_ID`` set
   to it and ``ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST``.
2. Each node is started as ``<prefix>/lib/<pkg>/<exe> ... --ros-args -r __node:=<name> ...`` in
   its own process group; its output is streamed prefixed with ``[name]`` and kept in
   ``<run-dir>/<name>.log`` (default run dir ``runs/launch-<stamp>/``; ``processes.yaml`` there
   lists pids, commands and exit codes).
3. The launcher waits until every node is in the ROS graph (``--ready-timeout``; a clear error
   names the nodes that did not appear).
4. On SIGINT/SIGTERM to the launcher, or when any node exits, every node is stopped: SIGINT,
   wait, then SIGTERM, then SIGKILL, each sent by pid. The exit status is non-zero when a node
   failed, and the message names it and its exit code.
5. The nodes never outlive the launcher, even when it is killed with SIGKILL: each is started with
   ``PR_SET_PDEATHSIG`` = SIGKILL, so the kernel ends it the moment the launcher dies (every node
   gone within 1 s: ``tests/basesense/test_launch.py``). SIGKILL, not SIGTERM: a clean
   stop needs the node's interpreter to run (0.4-0.5 s of DDS and interpreter teardown here, more
   than 1 s on a loaded machine), and an orphaned node has nothing left to do cleanly (its output
   went to the dead launcher). What stops the arm when its controller vanishes is the actuator's
   own command watchdog (arm_sim, or the drives of a real arm), never the controller's last words.

Python API (experiments start graphs programmatically)::

    from basesense.graph import Graph
    from basesense.launch import LaunchedGraph

    with LaunchedGraph(Graph.load("graph.yaml"), run_dir="runs/x") as graph:
        graph.domain_id          # talk to the graph on this domain (graph.env for subprocesses)
        graph.check()            # raises LaunchError if a node has died
    # leaving the block stops every process (also graph.stop())
"""

from __future__ import annotations

import argparse
import ctypes
import datetime as _dt
import json
import os
import queue
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path
from typing import TextIO

import yaml

from .graph import Graph, NodeSpec, graph_format, missing_params_file
from .ros_env import (CommandError, DomainReservation, RosSession, reserve_domain_id,
                      ros_child_env)

DEFAULT_READY_TIMEOUT = 30.0
#: Seconds to wait after SIGINT, after SIGTERM and after SIGKILL.
DEFAULT_STOP_TIMEOUTS = (5.0, 3.0, 2.0)


class LaunchError(CommandError):
    """A node did not come up, or died. ``node`` is its name, ``returncode`` its exit code."""

    def __init__(self, message: str, node: str | None = None, returncode: int | None = None):
        super().__init__(message)
        self.node = node
        self.returncode = returncode


def describe_exit(returncode: int | None) -> str:
    """A process's exit in words (status, or the signal that ended it)."""
    if returncode is None:
        return "still running"
    if returncode < 0:
        try:
            return f"killed by {signal.Signals(-returncode).name} (exit code {returncode})"
        except ValueError:
            return f"killed by signal {-returncode} (exit code {returncode})"
    return f"exit code {returncode}"


def default_run_dir(root: Path | str = "runs", kind: str = "launch") -> Path:
    """``runs/<kind>-YYYYmmdd-HHMMSS`` (``-2``, ``-3``... appended if taken); created."""
    stamp = _dt.datetime.now().strftime("%Y%m%d-%H%M%S")
    root = Path(root)
    for n in range(1, 1000):
        path = root / (f"{kind}-{stamp}" if n == 1 else f"{kind}-{stamp}-{n}")
        try:
            path.mkdir(parents=True)
            return path
        except FileExistsError:
            continue
    raise CommandError(f"cannot create a run folder under {root}")


def compose_command(specs: list[NodeSpec]) -> list[str]:
    """The command of one process running ``specs`` together (:mod:`basesense.compose`)."""
    from .compose import ComposeError, entry_point

    for spec in specs:  # fail fast on a node that has no executable
        try:
            entry_point(spec.package, spec.executable)
        except ComposeError as err:
            raise CommandError(str(err)) from None
    nodes = [{"package": s.package, "executable": s.executable, "name": s.name,
              "ros_args": s.ros_args()[len(s.args):]} for s in specs]
    return [sys.executable, "-m", "basesense.compose", json.dumps(nodes)]


def _restore_default_signals() -> None:  # runs in the child between fork and exec
    signal.signal(signal.SIGINT, signal.SIG_DFL)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)


PR_SET_PDEATHSIG = 1  # <linux/prctl.h>
#: What a node gets from the kernel when the launcher dies (see the module docstring, point 5).
ORPHAN_SIGNAL = signal.SIGKILL
_libc = ctypes.CDLL(None, use_errno=True)  # resolved here: the child only calls it


def _child_setup(launcher: int, restore_signals: bool) -> None:  # in the child between fork and exec
    if restore_signals:
        _restore_default_signals()
    _libc.prctl(PR_SET_PDEATHSIG, int(ORPHAN_SIGNAL), 0, 0, 0)
    if os.getppid() != launcher:  # the launcher died before the prctl: no signal would come
        os._exit(1)


class _Spawner:
    """Forks every node from one thread that lives as long as the launcher process.

    PR_SET_PDEATHSIG fires when the *thread* that forked the child exits, not the process: a node
    started from a caller's short-lived worker thread would be signalled when that thread ends."""

    def __init__(self):
        self._lock = threading.Lock()
        self._jobs: queue.SimpleQueue = queue.SimpleQueue()
        self._thread: threading.Thread | None = None

    def run(self, start):
        """``start()`` on the spawner thread; its result (or its exception, raised here)."""
        with self._lock:
            if self._thread is None:
                self._thread = threading.Thread(target=self._serve, name="launch-spawner", daemon=True)
                self._thread.start()
        done, box = threading.Event(), {}
        self._jobs.put((start, box, done))
        done.wait()
        if "error" in box:
            raise box["error"]
        return box["value"]

    def _serve(self) -> None:
        while True:
            start, box, done = self._jobs.get()
            try:
                box["value"] = start()
            except BaseException as err:  # handed to the caller
                box["error"] = err
            finally:
                done.set()


_SPAWNER = _Spawner()


class NodeProcess:
    """One running process: its node(s) (:class:`~basesense.graph.NodeSpec`; ``spec`` is the first),
    process and log file. ``name`` is the node's name, or the group's for composed nodes."""

    def __init__(self, spec: NodeSpec, command: list[str], env: dict[str, str], log_path: Path,
                 echo: TextIO | None, echo_lock: threading.Lock, specs: list[NodeSpec] | None = None,
                 name: str | None = None):
        self.spec = spec
        self.specs = specs or [spec]
        self.name = name or spec.name
        self.command = command
        self.log_path = log_path
        self._echo = echo
        self._echo_lock = echo_lock
        # Ignored signals survive exec: if we were started with SIGINT ignored (a background
        # job), the node would ignore our SIGINT too, so reset them in the child.
        ignored = any(signal.getsignal(s) == signal.SIG_IGN
                      for s in (signal.SIGINT, signal.SIGTERM))
        launcher = os.getpid()
        self.popen = _SPAWNER.run(lambda: subprocess.Popen(
            command, env=env, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT, start_new_session=True,
            preexec_fn=lambda: _child_setup(launcher, ignored)))
        self.pid = self.popen.pid
        self._pump = threading.Thread(target=self._pump_output, name=f"log-{self.name}",
                                      daemon=True)
        self._pump.start()

    def _pump_output(self) -> None:
        with open(self.log_path, "ab") as log:
            for line in iter(self.popen.stdout.readline, b""):
                log.write(line)
                log.flush()
                if self._echo is not None:
                    text = line.decode("utf-8", "replace").rstrip("\n")
                    with self._echo_lock:
                        try:
                            self._echo.write(f"[{self.name}] {text}\n")
                            self._echo.flush()
                        except (OSError, ValueError):
                            pass
        self.popen.stdout.close()

    @property
    def label(self) -> str:
        """How messages name it: ``node '/x'``, or ``process 'g' (nodes /a, /b)``."""
        if len(self.specs) == 1:
            return f"node {self.spec.full_name!r}"
        return f"process {self.name!r} (nodes {', '.join(s.full_name for s in self.specs)})"

    @property
    def returncode(self) -> int | None:
        """The process's exit status, None while it runs."""
        return self.popen.poll()

    def alive(self) -> bool:
        """True while the process runs."""
        return self.popen.poll() is None

    def signal(self, signum: int) -> None:
        """Send ``signum`` to the process if it still runs."""
        if self.popen.poll() is None:
            try:
                os.kill(self.pid, signum)
            except ProcessLookupError:
                pass

    def join_output(self, timeout: float = 2.0) -> None:
        """Wait up to ``timeout`` s for the process's output to be copied to its log."""
        self._pump.join(timeout)

    def last_errors(self, lines: int = 3) -> list[str]:
        """The last ``[ERROR]``/``[FATAL]`` lines of the log (what the node said it died of)."""
        try:
            text = self.log_path.read_text(errors="replace")
        except OSError:
            return []
        return [line for line in text.splitlines() if "[ERROR]" in line or "[FATAL]" in line][-lines:]

    def log_tail(self, lines: int = 15) -> str:
        """The last ``lines`` lines of the process's log ('' if it cannot be read)."""
        try:
            return "\n".join(self.log_path.read_text(errors="replace").splitlines()[-lines:])
        except OSError:
            return ""


class LaunchedGraph:
    """A :class:`~basesense.graph.Graph` running as one process per node.

    Args:
        graph: a :class:`Graph`, or the path of a graph file.
        run_dir: folder for the per-node logs and ``processes.yaml`` (default
            ``runs/launch-<stamp>/``).
        domain_id: ROS domain id; default a random free-ish one in 1..101 (see
            :func:`basesense.ros_env.reserve_domain_id`).
        ready_timeout: seconds to wait for every node to appear in the ROS graph.
        echo: stream to copy every output line to, prefixed ``[name]`` (None: logs only).
        interrupt: an event that, once set, makes :meth:`start` and :meth:`wait` return early.
        stop_timeouts: seconds to wait after SIGINT, SIGTERM, SIGKILL.
        compose: run every node without a ``process:`` group in one process (``--compose``).

    ``processes`` maps each node's name to its :class:`NodeProcess` (composed nodes share one).

    ``start()`` (or entering the ``with`` block) starts the nodes and waits until they are all
    up; it raises :class:`LaunchError` (after stopping what it started) if one dies or is not
    discoverable in time. ``stop()`` stops them all (idempotent; also on leaving the block).
    """

    def __init__(self, graph: Graph | str | Path, *, run_dir: Path | str | None = None,
                 domain_id: int | None = None, ready_timeout: float = DEFAULT_READY_TIMEOUT,
                 echo: TextIO | None = None, interrupt: threading.Event | None = None,
                 stop_timeouts: tuple[float, float, float] = DEFAULT_STOP_TIMEOUTS,
                 compose: bool = False):
        self.graph = graph if isinstance(graph, Graph) else Graph.load(graph)
        self.compose = compose
        self._requested_domain = domain_id
        self._requested_run_dir = run_dir
        self.ready_timeout = ready_timeout
        self.echo = echo
        self.interrupt = interrupt or threading.Event()
        self.stop_timeouts = stop_timeouts
        self.domain_id: int | None = None
        self.run_dir: Path | None = None
        self.processes: dict[str, NodeProcess] = {}
        self._groups: dict[str, NodeProcess] = {}
        self.returncodes: dict[str, int | None] = {}
        self._reservation: DomainReservation | None = None
        self._echo_lock = threading.Lock()
        self._stopped = False

    # -- public API -------------------------------------------------------------------------
    @property
    def pids(self) -> dict[str, int]:
        """Process id of each node (or composed group) by name."""
        return {name: p.pid for name, p in self.processes.items()}

    @property
    def env(self) -> dict[str, str]:
        """Environment for a process that should talk to this graph (domain id, discovery)."""
        return ros_child_env(self.domain_id, self.graph.env)

    def log_path(self, name: str) -> Path:
        """The log file of the process ``name``."""
        return self.processes[name].log_path

    def start(self) -> LaunchedGraph:
        # Resolve every executable before starting anything: a typo fails fast, nothing to stop.
        """Start every process of the graph (each executable resolved first: a typo starts nothing); self."""
        groups = self.graph.processes(self.compose)
        for node in self.graph.nodes:  # a file gone since the graph was read: rclpy's traceback otherwise
            for path in node.params_files:
                missing_params_file(path, f"node {node.full_name!r}")
        commands = {g: members[0].command() if len(members) == 1 else compose_command(members)
                    for g, members in groups.items()}
        self._reservation = reserve_domain_id(self._requested_domain)
        self.domain_id = self._reservation.domain_id
        if self._requested_run_dir is None:
            self.run_dir = default_run_dir()
        else:
            self.run_dir = Path(self._requested_run_dir)
            self.run_dir.mkdir(parents=True, exist_ok=True)
        self._say(f"ROS_DOMAIN_ID={self.domain_id} (ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST); "
                  f"logs in {self.run_dir}")
        try:
            for group, members in groups.items():
                spec = members[0]
                env = ros_child_env(self.domain_id, {**self.graph.env, **spec.env,
                                                     "ROS_LOG_DIR": self.run_dir / "ros_log"})
                proc = NodeProcess(spec, commands[group], env, self.run_dir / f"{group}.log",
                                   self.echo, self._echo_lock, specs=members, name=group)
                self._groups[group] = proc
                for member in members:
                    self.processes[member.name] = proc
                what = spec.full_name if len(members) == 1 else proc.label
                self._say(f"started {what} (pid {proc.pid}): {' '.join(commands[group])}")
            self._write_processes()
            self._wait_ready()
        except BaseException:
            self.stop()
            raise
        return self

    def __enter__(self) -> LaunchedGraph:
        return self.start()

    def __exit__(self, *exc) -> None:
        self.stop()

    def poll(self) -> NodeProcess | None:
        """The first process found to have exited, or None while all run."""
        for proc in self._groups.values():
            if not proc.alive():
                return proc
        return None

    def check(self) -> None:
        """Raise :class:`LaunchError` naming the node if any node has exited."""
        dead = self.poll()
        if dead is not None:
            raise LaunchError(f"{dead.label} exited "
                              f"({describe_exit(dead.returncode)}); log: {dead.log_path}",
                              dead.name, dead.returncode)

    def wait(self, timeout: float | None = None) -> NodeProcess | None:
        """Block until a node exits (returns it), ``timeout`` passes or ``interrupt`` is set."""
        end = None if timeout is None else time.monotonic() + timeout
        while True:
            dead = self.poll()
            if dead is not None:
                return dead
            if self.interrupt.is_set() or (end is not None and time.monotonic() >= end):
                return None
            self.interrupt.wait(0.05)

    def stop(self) -> dict[str, int | None]:
        """Stop every node (SIGINT, wait, SIGTERM, wait, SIGKILL, by pid); return exit codes."""
        if self._stopped:
            return self.returncodes
        self._stopped = True
        steps = zip((signal.SIGINT, signal.SIGTERM, signal.SIGKILL), self.stop_timeouts)
        for signum, wait_s in steps:
            alive = [p for p in self._groups.values() if p.alive()]
            if not alive:
                break
            if signum != signal.SIGINT:
                self._say(f"sending {signum.name} to {', '.join(p.name for p in alive)}")
            for proc in alive:
                proc.signal(signum)
            end = time.monotonic() + wait_s
            for proc in alive:
                try:
                    proc.popen.wait(max(0.0, end - time.monotonic()))
                except subprocess.TimeoutExpired:
                    pass
        for proc in self._groups.values():
            proc.join_output()
        for name, proc in self.processes.items():
            self.returncodes[name] = proc.returncode
        if self.processes:
            self._write_processes()
        if self._reservation is not None:
            self._reservation.release()
        return self.returncodes

    # -- internals --------------------------------------------------------------------------
    def _say(self, text: str) -> None:
        line = f"[launch] {text}\n"
        if self.run_dir is not None:
            with open(self.run_dir / "launch.log", "a") as log:
                log.write(line)
        if self.echo is not None:
            with self._echo_lock:
                self.echo.write(line)
                self.echo.flush()

    def _write_processes(self) -> None:
        data = {
            "domain_id": self.domain_id,
            "graph": str(self.graph.source) if self.graph.source else None,
            "nodes": {name: {"full_name": self.graph.node(name).full_name, "pid": p.pid,
                             "returncode": p.returncode, "log": str(p.log_path),
                             "command": p.command, **({"process": p.name} if len(p.specs) > 1 else {})}
                      for name, p in self.processes.items()},
        }
        tmp = self.run_dir / "processes.yaml.tmp"
        tmp.write_text(yaml.safe_dump(data, sort_keys=False))
        tmp.replace(self.run_dir / "processes.yaml")

    def _wait_ready(self) -> None:
        wanted = {self.graph.node(name).full_name: p for name, p in self.processes.items()}
        end = time.monotonic() + self.ready_timeout
        with RosSession("launch", self.domain_id) as session:
            while True:
                missing = sorted(set(wanted) - set(session.node_names()))
                if not missing:
                    self._say(f"all {len(wanted)} nodes are up: {', '.join(sorted(wanted))}")
                    return
                dead = self.poll()
                if dead is not None:
                    raise LaunchError(
                        f"{dead.label} exited ({describe_exit(dead.returncode)}) "
                        f"before the graph came up; last lines of {dead.log_path}:\n"
                        f"{dead.log_tail()}", dead.name, dead.returncode)
                if self.interrupt.is_set():
                    return
                if time.monotonic() >= end:
                    raise LaunchError(
                        f"node(s) {', '.join(missing)} did not appear in the ROS graph "
                        f"(domain {self.domain_id}) within {self.ready_timeout:g} s; logs: "
                        + ", ".join(str(wanted[m].log_path) for m in missing),
                        wanted[missing[0]].name)
                session.spin_once(0.1)


def launch(args: argparse.Namespace) -> int:
    """Start the graph of ``args`` and supervise it until SIGINT/SIGTERM or a node's exit; the exit status."""
    graph = Graph.load(args.graph)
    stop = threading.Event()
    received: list[int] = []

    def on_signal(signum, _frame):
        received.append(signum)
        stop.set()

    previous = {s: signal.signal(s, on_signal) for s in (signal.SIGINT, signal.SIGTERM)}
    launched = LaunchedGraph(graph, run_dir=args.run_dir, domain_id=args.domain_id,
                             ready_timeout=args.ready_timeout, echo=sys.stdout, interrupt=stop,
                             compose=args.compose)
    dead = None
    try:
        launched.start()
        if not stop.is_set():
            dead = launched.wait()
        if dead is not None:
            launched._say(f"{dead.label} (pid {dead.pid}) exited "
                          f"({describe_exit(dead.returncode)}); stopping the graph")
        elif received:
            launched._say(f"{signal.Signals(received[0]).name} received; stopping the graph")
    finally:
        codes = launched.stop()
        for s, handler in previous.items():
            signal.signal(s, handler)
    launched._say("stopped: " + ", ".join(f"{n} {describe_exit(c)}" for n, c in codes.items()))
    if dead is not None and dead.returncode != 0:
        dead.join_output()
        said = "".join(f"\n  {line}" for line in dead.last_errors())
        raise LaunchError(f"{dead.label} failed "
                          f"({describe_exit(dead.returncode)}); log: {dead.log_path}{said}",
                          dead.name, dead.returncode)
    return 0


def add_parser(subparsers) -> None:
    """The ``launch`` command on ``subparsers``."""
    parser = subparsers.add_parser(
        "launch", help="start a graph of nodes from a YAML file (like ros2 launch)",
        description=__doc__ + "\nThe graph file (basesense.graph)\n--------------------------------\n\n"
        + graph_format(), formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("graph", help="graph file (YAML; see basesense.graph)")
    parser.add_argument("--run-dir", help="folder for logs (default runs/launch-<stamp>/)")
    parser.add_argument("--domain-id", type=int, default=None,
                        help="ROS domain id (default: a random free one in 1..101)")
    parser.add_argument("--ready-timeout", type=float, default=DEFAULT_READY_TIMEOUT,
                        help=f"seconds to wait for every node to be discoverable "
                             f"(default {DEFAULT_READY_TIMEOUT:g})")
    parser.add_argument("--compose", action="store_true",
                        help="run every node without a 'process:' group in one process, on one "
                             "executor (in-process hand-offs instead of loopback DDS hops)")
    parser.set_defaults(func=launch)
