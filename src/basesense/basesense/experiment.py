"""``basesense experiment``: run a named thesis experiment over DDS, in lockstep, and write its run folder.

For each controller of the experiment a fresh graph (arm_sim in lockstep, ft_estimator,
joint_controller, each its own process on its own ROS_DOMAIN_ID) is launched, every topic is
recorded to a rosbag2 bag, the simulator is started once everything is connected, and the run ends
when sim time reaches the experiment's duration. Then the experiment's analysis reads the bags and
writes ``runs/<name>-<stamp>/``: results.json (schema in :mod:`experiments.results`), PNG plots, the
bags (``bags/<controller>``), the exact params files (``params/<controller>/<node>.yaml``) and the
node logs (``logs/<controller>/``).
"""
from __future__ import annotations

import argparse
import re
import signal
import sys
import threading
import time
from dataclasses import replace
from datetime import datetime, timezone
from pathlib import Path

from .graph import Graph
from .launch import LaunchedGraph
from .record import Recorder
from .ros_env import CommandError, RosSession
from experiments import results
from experiments.paths import config_root
from experiments.plan import RunPlan, expected_samples, write_params

NODE_PACKAGES = {"arm_sim": ("arm_sim", "arm_sim"), "ft_estimator": ("ft_estimator", "ft_estimator"),
                 "joint_controller": ("joint_controllers", "joint_controller"),
                 "force_controller": ("force_control", "force_controller")}


# The graph's nodes in one process (basesense.compose): the same lockstep samples at less CPU per period.
COMPOSED = True


def graph_for(files: dict[str, Path]) -> Graph:
    """The graph of one run: each node of ``files`` ({node: its params file}) as its own process."""
    nodes = []
    for node, path in files.items():
        package, executable = NODE_PACKAGES[node]
        nodes.append({"package": package, "executable": executable, "name": node,
                      "params_files": [str(path.resolve())]})
    return Graph.from_dict({"nodes": nodes, "env": {"RCUTILS_COLORIZED_OUTPUT": "0"}})


class Progress:
    """A one-line progress display of a run's sim time (percent, speed against real time)."""

    def __init__(self, label: str, total: float, stream=sys.stderr):
        self.label, self.total, self.stream = label, total, stream
        self._last = 0.0
        self._start = time.monotonic()

    def show(self, sim_time: float, force: bool = False) -> None:
        """Redraw the line (at most twice a second unless ``force``)."""
        now = time.monotonic()
        if not force and now - self._last < 0.5:
            return
        self._last = now
        wall = now - self._start
        pct = min(100.0, 100.0 * sim_time / self.total) if self.total else 100.0
        speed = sim_time / wall if wall > 0 else 0.0
        self.stream.write(f"\r[{self.label}] sim {sim_time:7.2f} / {self.total:.2f} s ({pct:5.1f} %), "
                          f"{speed:4.1f}x real time   ")
        self.stream.flush()

    def done(self, sim_time: float) -> None:
        """The last redraw, then a new line."""
        self.show(sim_time, force=True)
        self.stream.write("\n")


def loop_links(nodes=()) -> dict[str, tuple[int, int]]:
    """The links of the lockstep loop, {topic: (publishers, subscribers)} at least, that must be in the
    graph before the start so that no sample is lost: every node's readers and this process' recorder
    (the force_controller also reads base_wrench)."""
    return {"joint_states": (0, 3), "base_wrench": (0, 2 + ("force_controller" in nodes)),
            "estimated_joint_torque": (1, 2), "effort_command": (1, 2)}


# topics the lockstep loop publishes once per control period (the recorder must have them all)
LOOP_TOPICS = ("/joint_states", "/sim/joint_states", "/base_wrench", "/estimated_joint_torque",
               "/effort_command", "/controller_state")
CATCH_UP_TIMEOUT = 300.0  # s wall the recorder may take to write the samples it is behind by
ATTEMPTS = 3  # runs of one controller before an invalid start (see start_problem) is an error


#: Set by SIGINT/SIGTERM during ``basesense experiment``: the run loop stops the graph, closes the bag
#: and reports where the partial run is (a KeyboardInterrupt raised inside rclpy's C++ calls would
#: otherwise surface as an unrelated pybind RuntimeError traceback).
STOP = threading.Event()


def _stop_requested(plan: RunPlan, sim_time: float, bag: Path) -> None:
    if STOP.is_set():
        raise CommandError(f"{plan.controller}: interrupted at sim time {sim_time:.2f} s; every node was "
                           f"stopped and the bag so far closed: {bag}")


def _recorded_enough(recorder: Recorder, needed: int) -> bool:
    counts = [n for t, n in recorder.counts.items() if t in LOOP_TOPICS]
    return bool(counts) and min(counts) >= needed


def _drain_until_quiet(session: RosSession, recorder: Recorder, quiet: float = 1.0, timeout: float = 60.0) -> None:
    """Spin until no message reached the bag for ``quiet`` s (what DDS already received is written)."""
    end = time.monotonic() + timeout
    last, since = recorder.message_count, time.monotonic()
    while time.monotonic() < end and time.monotonic() - since < quiet:
        session.spin_once(0.05)
        if recorder.message_count != last:
            last, since = recorder.message_count, time.monotonic()


def start_problem(run_dir: Path, run: dict) -> str | None:
    """Why a finished run did not start as the lockstep loop must (None if it did): the estimator
    tares on its FIRST sample, and the controller answers each sample with its estimate. On a
    loaded machine the graph can show every endpoint before the writers have matched the readers,
    so the first samples may miss the estimator: it then tares on a later sample (the arm already
    moving, a bias in every estimate) and the controller answers the first samples without an
    estimate. Such a run is not the experiment (it is not what the offline twin computes)."""
    from experiments.series import read

    laws = run.get("laws", [])
    if laws and not any(law in ("torque", "torque_tracking") for law in laws):
        return None  # no law reads the estimate: its start does not matter
    data = read(run_dir / run["bag"], ["joint_states", "estimated_joint_torque"])
    js, est = data.get("joint_states"), data.get("estimated_joint_torque")
    if js is None or est is None or not len(js.time) or not len(est.time):
        return "no joint_states or estimated_joint_torque recorded"
    if est.time[0] != js.time[0]:
        return (f"the estimator's first estimate is for the sample at {est.time[0]:.6f} s, not the first "
                f"sample at {js.time[0]:.6f} s (it tared late)")
    log = run_dir / run["logs"] / f"{run.get('controller_node', 'joint_controller')}.log"
    if log.exists() and re.search(r"\bno (base_wrench|estimated_joint_torque)\b.* for the sample at",
                                  log.read_text(errors="replace")):
        return f"the controller answered samples without their estimate (see {log})"
    return None


def run_checked(plan: RunPlan, run_dir: Path, topics: list[str] | None = None) -> dict:
    """run_one, again (up to ATTEMPTS) while the run did not start as it must (start_problem); the
    failed attempts are kept in ``failed/<controller>-<n>/``."""
    import shutil

    for attempt in range(1, ATTEMPTS + 1):
        run = run_one(plan, run_dir, topics)
        problem = start_problem(run_dir, run)
        if problem is None:
            return run
        keep = run_dir / "failed" / f"{plan.controller}-{attempt}"
        keep.mkdir(parents=True)
        for part in ("bags", "logs", "params"):
            shutil.move(str(run_dir / part / plan.controller), str(keep / part))
        print(f"\n[experiment] {plan.controller}: invalid start ({problem}); attempt {attempt} kept in {keep}",
              file=sys.stderr)
    raise CommandError(f"{plan.controller}: {ATTEMPTS} runs did not start as the lockstep loop must: {problem}")


def run_one(plan: RunPlan, run_dir: Path, topics: list[str] | None = None, timeout: float = 600.0) -> dict:
    """Launch the graph of ``plan``, record, drive to ``plan.duration`` s of sim time, stop.

    The loop runs as fast as its three processes can; the recorder (this process, every topic) may
    fall behind it on a loaded machine. Before the graph is stopped, the recorder is given time to
    write every loop topic up to ``plan.duration`` (else the bag would silently end early: a run
    measured on 7 of its 10 s)."""
    from rosgraph_msgs.msg import Clock

    from basesense_ros.graph_wait import StartError, Stopped, start_when_connected

    files = write_params(run_dir / "params" / plan.controller, plan)
    bag = run_dir / "bags" / plan.controller
    bag.parent.mkdir(parents=True, exist_ok=True)
    progress = Progress(plan.controller, plan.duration)
    clock = [0.0]
    with LaunchedGraph(graph_for(files), run_dir=run_dir / "logs" / plan.controller, compose=COMPOSED) as graph:
        with RosSession("experiment", graph.domain_id) as session:
            # reader history for the whole run: a recorder that falls behind loses nothing
            recorder = Recorder(bag, topics, session=session, log=lambda text: None,
                                depth=max(1000, expected_samples(plan) + 1000))
            recorder.open()
            try:
                session.node.create_subscription(
                    Clock, "/clock", lambda m: clock.__setitem__(0, m.clock.sec + m.clock.nanosec * 1e-9), 100)
                try:
                    start_when_connected(session.node, session.spin_until, loop_links(plan.params),
                                         poll=recorder.discover, ready=lambda: not recorder.waiting_for,
                                         stop=STOP.is_set)
                except Stopped:
                    _stop_requested(plan, 0.0, bag)
                except StartError as err:
                    raise CommandError(f"{plan.controller}: {err}") from None
                end = time.monotonic() + timeout
                while clock[0] < plan.duration:
                    session.spin_once(0.05)
                    _stop_requested(plan, clock[0], bag)
                    recorder.discover()
                    progress.show(clock[0])
                    dead = graph.poll()
                    if dead is not None:
                        raise CommandError(f"node {dead.spec.name} died (see {graph.log_path(dead.spec.name)})")
                    if time.monotonic() > end:
                        raise CommandError(f"{plan.controller}: sim time {clock[0]:.2f} s after {timeout} s wall")
                progress.done(clock[0])
                needed = expected_samples(plan)
                if not session.spin_until(lambda: STOP.is_set() or _recorded_enough(recorder, needed),
                                          CATCH_UP_TIMEOUT):
                    raise CommandError(f"{plan.controller}: the recorder wrote only {dict(recorder.counts)} "
                                       f"messages, {needed} per loop topic needed, in {CATCH_UP_TIMEOUT:g} s")
                _stop_requested(plan, clock[0], bag)
                graph.stop()
                _drain_until_quiet(session, recorder)
            finally:
                recorder.close()
    return {"bag": str(bag.relative_to(run_dir)), "params_files": [str(f.relative_to(run_dir)) for f in files.values()],
            "counts": dict(recorder.counts), "logs": f"logs/{plan.controller}",
            "controller_node": _controller_node(plan),
            "laws": sorted(set((plan.params["joint_controller"].get("controller") or {}).values()))
            if "joint_controller" in plan.params else []}


def _controller_node(plan: RunPlan) -> str:
    """The node that closes the loop: joint_controller, or force_controller for the force experiments."""
    return "joint_controller" if "joint_controller" in plan.params else "force_controller"


def partial_reason(duration: float, planned: float) -> str | None:
    """Why a run of ``duration`` s is not the experiment of ``planned`` s (None when it is)."""
    if abs(duration - planned) <= 1e-9 * max(1.0, planned):
        return None
    return (f"shortened with --duration to {duration:g} s of the experiment's {planned:g} s: not "
            f"comparable with the thesis")


STATUS_FILE = "status.json"  # written into a run folder that ended before its results.json


def _write_status(run_dir: Path, status: str, reason: str) -> None:
    import json

    (run_dir / STATUS_FILE).write_text(json.dumps({"status": status, "reason": reason}, indent=2) + "\n")


def _has_files(folder: Path) -> bool:
    return any(p.is_file() for p in folder.rglob("*"))


def run_experiment(name: str, robot: str | None, controllers: list[str] | None, seed: int, out: Path | None,
                   duration: float | None = None) -> Path:
    """Run experiment ``name`` (each of its ``controllers``, default all) and analyse it; the run folder.
    Every control period of the run must be in the analysis (CommandError otherwise).

    Everything that can be checked without running (experiment, robot, controllers, duration, the
    plans) is checked before the run folder is created; a run that fails before it wrote anything
    removes its folder, one that fails later keeps what it wrote and says why in ``status.json``.
    A run shortened with ``duration`` is marked ``partial`` in results.json."""
    from experiments.catalog import CATALOG

    if name not in CATALOG:
        raise CommandError(f"unknown experiment {name!r}; `basesense experiment --list` lists: {', '.join(CATALOG)}")
    exp = CATALOG[name]
    if robot is not None and robot != exp.robot:
        raise CommandError(f"experiment {name} is set up for {exp.robot} (its gains were tuned on it); "
                           f"for {robot} run one of: "
                           f"{', '.join(n for n, e in CATALOG.items() if e.robot == robot)}")
    if not hasattr(exp, "plan"):  # an offline experiment (experiments.payload_estimation.OfflineExperiment)
        if duration is not None or controllers:
            raise CommandError(f"experiment {name} runs offline as a whole: no --duration or --controller")
        return _run_offline(name, exp, robot, seed, out)
    planned = exp.duration
    if duration is not None:
        if not duration > 0:
            raise CommandError(f"--duration must be > 0 s, got {duration}")
        exp = replace(exp, duration=duration)
    chosen = controllers or exp.controllers
    unknown = [c for c in chosen if c not in exp.controllers]
    if unknown:
        raise CommandError(f"experiment {name} has no controller {unknown}; it has {exp.controllers}")
    try:
        plans = {ctrl: exp.plan(ctrl, robot or exp.robot, seed, config_root()) for ctrl in chosen}
    except ValueError as err:
        raise CommandError(f"experiment {name}: {err}") from None
    stamp = datetime.now(timezone.utc).strftime("%Y%m%d-%H%M%S")
    run_dir = (out or config_root() / "runs") / f"{name}-{stamp}"
    run_dir.mkdir(parents=True, exist_ok=False)
    try:
        return _run_in(run_dir, name, exp, plans, robot, seed, partial_reason(exp.duration, planned))
    except BaseException as err:
        if not _has_files(run_dir):
            import shutil

            shutil.rmtree(run_dir, ignore_errors=True)
        else:
            _write_status(run_dir, "interrupted" if STOP.is_set() or isinstance(err, KeyboardInterrupt)
                          else "failed", str(err) or type(err).__name__)
        raise


def _run_in(run_dir: Path, name: str, exp, plans: dict[str, RunPlan], robot: str | None, seed: int,
            partial: str | None) -> Path:
    started = time.monotonic()
    print(f"[experiment] {name}: {exp.description}\n[experiment] writing {run_dir}", file=sys.stderr)
    if partial:
        print(f"[experiment] partial run: {partial}", file=sys.stderr)
    runs = {}
    for ctrl, plan in plans.items():
        runs[ctrl] = run_checked(plan, run_dir, exp.topics)
    doc = exp.analyse(run_dir, runs)
    for ctrl, plan in plans.items():  # every control period of the run is in the analysis (no lost samples)
        needed = expected_samples(plan) - 1
        got = doc["controllers"][ctrl]["samples"]
        if got != needed:
            raise CommandError(f"{name}/{ctrl}: the analysis has {got} samples, {needed} expected "
                               f"({exp.duration:g} s of sim time); see the bag in {run_dir}")
    return _write(doc, exp, name, robot, seed, started, run_dir, partial)


def _run_offline(name: str, exp, robot: str | None, seed: int, out: Path | None) -> Path:
    """An offline experiment into a new run folder (removed again if it fails before writing anything)."""
    stamp = datetime.now(timezone.utc).strftime("%Y%m%d-%H%M%S")
    run_dir = (out or config_root() / "runs") / f"{name}-{stamp}"
    run_dir.mkdir(parents=True, exist_ok=False)
    started = time.monotonic()
    print(f"[experiment] {name}: {exp.description}\n[experiment] writing {run_dir}", file=sys.stderr)
    try:
        return _write(exp.run(run_dir, seed, config_root()), exp, name, robot, seed, started, run_dir, None)
    except BaseException as err:
        if not _has_files(run_dir):
            import shutil

            shutil.rmtree(run_dir, ignore_errors=True)
        else:
            _write_status(run_dir, "failed", str(err) or type(err).__name__)
        raise


def _write(doc: dict, exp, name: str, robot: str | None, seed: int, started: float, run_dir: Path,
           partial: str | None) -> Path:
    """Add the run's fields to the experiment's ``doc`` and write results.json; the run folder."""
    doc.update(schema=results.SCHEMA, experiment=name, description=exp.description, robot=robot or exp.robot,
               seed=seed, code_version=results.code_version(config_root()),
               started=datetime.now(timezone.utc).isoformat(timespec="seconds"),
               wall_time_s=round(time.monotonic() - started, 2), partial=partial)
    results.write(doc, run_dir / "results.json")
    print(f"[experiment] results: {run_dir / 'results.json'}", file=sys.stderr)
    return run_dir


FAULT_CAMPAIGN = "fault-campaign"


def run_fault_campaign(args: argparse.Namespace) -> int:
    """``basesense experiment fault-campaign``: :func:`experiments.fault_campaign.campaign` into
    ``runs/fault-campaign-<stamp>/`` (offline, lockstep; seconds per scenario)."""
    from experiments import fault_campaign as fc
    from fault_injection import FAULT_CLASSES

    for value, known, what in ((args.rig or [], fc.RIGS, "rig"), (args.fault or [], FAULT_CLASSES, "fault class")):
        bad = [v for v in value if v not in known]
        if bad:
            raise CommandError(f"unknown {what} {bad}; the {what}es are: {', '.join(known)}" if what.endswith("s")
                               else f"unknown {what} {bad}; the {what}s are: {', '.join(known)}")
    if args.controller or args.robot:
        raise CommandError(f"{FAULT_CAMPAIGN} takes --rig (one of {', '.join(fc.RIGS)}), not --controller/--robot")
    duration = fc.DURATION if args.duration is None else args.duration
    if not duration > fc.ONSET:
        raise CommandError(f"--duration must be > {fc.ONSET:g} s (the faults start then), got {duration}")
    stamp = datetime.now(timezone.utc).strftime("%Y%m%d-%H%M%S")
    run_dir = (Path(args.out) if args.out else config_root() / "runs") / f"{FAULT_CAMPAIGN}-{stamp}"

    def show(doc):
        m = doc["measures"]
        print(f"[{FAULT_CAMPAIGN}] {doc['rig']:16s} {doc['fault_class']:16s} detect {m['detection']['value']} T, "
              f"final {m['final_state']['value']}, {'UNSAFE: ' + '; '.join(doc['verdict']['unsafe']) if doc['verdict']['unsafe'] else 'safe'}",
              file=sys.stderr)

    summary = fc.campaign(run_dir, args.rig, args.fault, duration, args.seed, progress=show,
                          supervised=not args.unsupervised)
    print((run_dir / "summary.md").read_text())
    print(f"[{FAULT_CAMPAIGN}] {summary['unsafe_outcomes']} unsafe of {len(summary['scenarios'])}; "
          f"results: {run_dir}", file=sys.stderr)
    return 0


def _cli(args: argparse.Namespace) -> int:
    from experiments.catalog import CATALOG

    from experiments import contact_experiment

    if args.list or not args.name:
        for name, exp in CATALOG.items():
            print(f"{name:24s} {exp.description}")
        print(f"{contact_experiment.NAME:24s} {contact_experiment.DESCRIPTION} (offline twin)")
        print(f"{FAULT_CAMPAIGN:24s} every fault class of fault_injection on the PUMA torque loop, the Titan "
              "torque_pd loop and force control in contact (offline lockstep twins)")
        return 0
    if args.name == contact_experiment.NAME:  # offline (no DDS graph): the contact-sensing twin
        run_dir = contact_experiment.run(Path(args.out) if args.out else config_root() / "runs", seed=args.seed)
        print(f"[experiment] results: {run_dir / 'results.json'}", file=sys.stderr)
        return 0
    if args.name == FAULT_CAMPAIGN:
        return run_fault_campaign(args)
    if args.rig or args.fault or args.unsupervised:
        raise CommandError(f"--rig, --fault and --unsupervised are options of {FAULT_CAMPAIGN} only")
    previous = {s: signal.signal(s, lambda *_: STOP.set()) for s in (signal.SIGINT, signal.SIGTERM)}
    try:
        run_experiment(args.name, args.robot, args.controller, args.seed, Path(args.out) if args.out else None,
                       args.duration)
    finally:
        for s, handler in previous.items():
            signal.signal(s, handler)
    return 0


def add_parser(subparsers) -> None:
    """Add ``basesense experiment`` to the command line."""
    p = subparsers.add_parser("experiment", help="run a named thesis experiment in lockstep and write its run folder",
                              description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("name", nargs="?", help="experiment name (see --list)")
    p.add_argument("--list", action="store_true", help="list the experiments, one line each")
    p.add_argument("--robot", choices=["puma550", "titan2"], help="robot (default: the experiment's)")
    p.add_argument("--controller", action="append", help="run only this controller (repeatable)")
    p.add_argument("--seed", type=int, default=1, help="seed of the sensor noise (default 1)")
    p.add_argument("--out", help="parent folder of the run folder (default runs/)")
    p.add_argument("--duration", type=float, help="sim seconds per controller (default: the experiment's; "
                   "shorter runs are for quick checks, not for comparing with the thesis)")
    p.add_argument("--rig", action="append", help="fault-campaign: only this rig (repeatable)")
    p.add_argument("--fault", action="append", help="fault-campaign: only this fault class (repeatable)")
    p.add_argument("--unsupervised", action="store_true", help="fault-campaign: joint_controller's safety "
                   "supervisor off (the loops as they were before it, for comparison)")
    p.set_defaults(func=_cli)
