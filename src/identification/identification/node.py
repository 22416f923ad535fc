"""identification node: drive the arm, record the base sensor, identify, write the parameter file.

Live counterpart of ``basesense identify mass|inertial`` (thesis chapter 4). The node moves the arm
over DDS through joint_controller (``trajectory.type: setpoint``) by publishing ``joint_setpoint``
(sensor_msgs/JointState: every joint's desired position and velocity, once per received sample, for
the sample ``setpoint_lead`` samples ahead and stamped with its time, so that joint_controller applies
it exactly then), records ``joint_states`` (sensor_msgs/JointState) and ``base_wrench``
(geometry_msgs/WrenchStamped, the wrench the arm exerts on the sensor) paired by header stamp, then
runs the pipeline it shares with ``basesense identify`` (:mod:`identification.pipeline`: identify,
validate, write the YAML, a validation plot and the recorded samples as CSV). Times (moves, settling,
averaging, the excitation) are sample-stamp times, so a lockstep simulation is reproduced exactly
whatever its speed. The motion program is :mod:`identification.motion`, the parameters and their
start-up checks :mod:`identification.node_params`; this module only speaks ROS.

``mode: mass`` (thesis 4.2): stops equally spaced on straight joint-space lines inside the box
``mass.lower``..``mass.upper`` of ``mass.joints`` (:func:`identification.mass.line_poses`, the path
whose stops condition the base regressor best, eq 4.11); ``mass.held_joints`` sit at
``mass.held_positions``, any other joint at its start position. At each stop: a smooth (quintic)
move limited by ``max_speed`` / ``max_acceleration``, ``settle_time`` s at rest, then the samples of
``mass.average_time`` s averaged (one row of :class:`identification.mass.Stops`); then
:func:`identification.mass.identify_mass`.

``mode: inertial`` (thesis 4.3): the library's Fourier excitation
(:func:`identification.excitation.optimise_excitation` for ``inertial.joints`` within
``inertial.lower``..``upper``, held joints as given: the thesis' joints 1-2 moving, joint 3 at
-142.1 deg), or one read from ``excitation.file``; approach and settle at its start, stream it for
``inertial.periods`` periods, optionally a static pass (``inertial.static_pass: stops``:
``inertial.static_stops`` stops along the excitation path, their mass parameters fitted and the
static wrench w_g + w_o predicted at every motion sample, eqs 4.29-4.30; default ``none``: gravity and
offset stay in the regression, structure 'full'), then
:func:`identification.inertial.identify_inertial`.

Start: ``autostart`` (default) or the ``~/start`` service (std_srvs/Trigger). With ``start_service``
(e.g. ``/arm_sim/start`` for arm_sim with ``autostart:=false``) the node calls that Trigger once the
lockstep loop is connected, so no sample is lost at start. Progress: ``~/progress``
(diagnostic_msgs/DiagnosticArray, one status: message "mass: stop 3/12 averaging (21 %)", values
``phase``, ``step``, ``steps``, ``percent``, ``sim_time``, ``output``; reliable, transient local) and
the log. When done the result summary (condition number, parameter table) is logged; with
``exit_when_done`` (default) the node exits 0 (1 if the run failed), else it stays idle and ``~/start``
runs again.

Start-up errors a person can act on (unknown joints, bounds outside the URDF limits, too few stops for
the base parameters: the library's own message from a dry run of the planned stops) end the node at
once with status 2 and the reason.
"""
from __future__ import annotations

import math
import sys
import threading
import time
from pathlib import Path

import numpy as np
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import WrenchStamped
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import JointState
from std_srvs.srv import Trigger

from basesense_ros import messages as m
from basesense_ros.params import ParamSet
from basesense_ros.robot import load_model
from basesense_ros.spin import main as spin_main
from basesense_ros.stamp_join import StampJoin
from identification.motion import NS, Plan, Program, Sample, Segment, move_duration
from identification.recording import RunRecord, rest_report
from identification.node_params import check_setup, declared_params, inertial_options, mass_options
from identification.pipeline import OptionError, StrictError

DEG = math.pi / 180.0
JOINT_STATES, WRENCH = "joint_states", "base_wrench"


# ------------------------------------------------------------------------------ the node
class IdentificationNode(Node):
    """The live identification: drives the arm through its motion program (:mod:`identification.motion`)
    over ``joint_setpoint``, collects the paired ``joint_states`` + ``base_wrench`` samples, then runs
    the shared pipeline (:mod:`identification.pipeline`) in a background thread; progress on
    ``~/progress``. Parameters: :mod:`identification.node_params`."""

    def __init__(self, **kwargs):
        super().__init__("identification", **kwargs)
        self.params = ParamSet(self, declared_params())
        p = self.params
        self.mode = p["mode"]
        self.model = load_model(p.values, p["sensor_frame"])
        self.names = self.model.joint_names
        self.n = len(self.names)
        self.output = Path(p["output"].replace("{mode}", self.mode))
        self.plot_path = self._derived(p["plot"], ".png")
        self.record_path = self._derived(p["record"], ".csv")
        self.experiment = check_setup(self.model, p.values)  # SetupError (a ValueError): the reason, exit 2
        self.moving, self.held = self.experiment.moving, self.experiment.held
        qos = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE)
        self.pub_setpoint = self.create_publisher(JointState, "joint_setpoint",
                                                  QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE))
        self.pub_progress = self.create_publisher(
            DiagnosticArray, "~/progress",
            QoSProfile(depth=50, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL))
        self.create_subscription(JointState, "joint_states", self._on_joint_states, qos)
        self.create_subscription(WrenchStamped, "base_wrench", self._on_wrench, qos)
        self.create_service(Trigger, "~/start", self._srv_start)
        self.create_timer(0.1, self._tick)
        self.create_timer(1.0, lambda: self._publish_progress(force=True))
        self.finished = False
        self.exit_code = 0
        self._reset_run()
        self.requested = bool(p["autostart"])
        self.get_logger().info(
            f"identification: {p['robot']} mode {self.mode}, output {self.output}; "
            + ("starting when the arm's samples arrive" if self.requested else "waiting for ~/start"))

    # ------------------------------------------------------------------ set-up
    def _derived(self, value: str, suffix: str) -> Path | None:
        if not value:
            return None
        return self.output.with_suffix(suffix) if value == "auto" else Path(value.replace("{mode}", self.mode))

    # ------------------------------------------------------------------ run state
    def _reset_run(self) -> None:
        self.phase = "waiting"
        self.message = "waiting for start"
        # each joint_states sample joined with the base_wrench of the same stamp
        self.join = StampJoin((JOINT_STATES, WRENCH))
        self.counts = {"joint_states": 0, "base_wrench": 0}
        self.period = None  # s, from the stamps
        self.period_ns = None
        self.last_stamp = None
        self.latest: Sample | None = None
        self.program: Program | None = None
        self.job: threading.Thread | None = None
        self.job_result = None
        self.job_error: BaseException | None = None
        self.sample_log = None
        self.record: RunRecord | None = None
        self.plan: Plan | None = None
        self.wait_since = None
        self.connected_since = None
        self.start_call = None
        self.started_loop = not self.params["start_service"]
        self.result = None
        self.ready: Program | None = None  # planned, waiting for the arm
        self.subscribed = False  # joint_setpoint has a subscriber
        self.finish_at = None
        self._last_progress = None

    def _srv_start(self, request, response):
        if self.phase in ("done", "failed"):
            self._reset_run()
        if self.requested:
            response.success = False
            response.message = f"already running ({self.phase}: {self.message})"
            return response
        self.requested = True
        response.success = True
        response.message = f"identification ({self.mode}) started"
        self.get_logger().info(response.message)
        return response

    # ------------------------------------------------------------------ input
    def _on_joint_states(self, msg: JointState) -> None:
        stamp = m.stamp_ns(msg.header.stamp)
        self.counts["joint_states"] += 1
        try:
            q = m.select(msg, "position", self.names)
            v = m.select(msg, "velocity", self.names) if len(msg.velocity) else None
        except ValueError as err:
            self.get_logger().warn(f"dropped joint_states: {err}", throttle_duration_sec=2.0)
            return
        self._offer(JOINT_STATES, stamp, (q, v))

    def _on_wrench(self, msg: WrenchStamped) -> None:
        self.counts["base_wrench"] += 1
        self._offer(WRENCH, m.stamp_ns(msg.header.stamp), m.wrench_array(msg))

    def _offer(self, topic: str, stamp: int, payload) -> None:
        res = self.join.offer(topic, stamp, payload)
        if res.restarted:
            if self.phase == "running":
                self._fail("the sample time went back (the simulator was reset?) during the run")
            self.last_stamp = None
        for sample in res.joined:
            q, v = sample.values[JOINT_STATES]
            self._on_sample(Sample(sample.stamp, q, v, sample.values[WRENCH]))

    def _on_sample(self, s: Sample) -> None:
        if self.last_stamp is not None:
            if s.stamp == self.last_stamp:
                return  # a repeated sample
            if s.stamp < self.last_stamp:
                if self.phase == "running":
                    self._fail("the sample time went back (the simulator was reset?) during the run")
                self.last_stamp = s.stamp
                return
            if self.period_ns is None:
                self.period_ns = s.stamp - self.last_stamp
                self.period = self.period_ns / NS
        self.last_stamp = s.stamp
        self.latest = s
        if not self.started_loop and self.start_call is not None:
            self.started_loop = True  # samples flow: the start service has done its job
        if self._ready_to_run():
            self._start_program(self.ready, s.position)
        lead = self.params["setpoint_lead"] * (self.period_ns or 0)
        if self.phase != "running" or self.program is None:
            self._mark_stream(s.stamp + lead)
            return
        if self.sample_log is not None:
            self.sample_log.add(s.stamp / NS, s.position, s.wrench, s.velocity)
        out = self.program.step(s, lead / NS)
        while self.program.completed and self.phase == "running":
            self._segment_done(*self.program.completed.pop(0))
        if self.phase != "running":
            self._mark_stream(s.stamp + lead)
            return
        if out is None:
            self._start_identification()
            self._mark_stream(s.stamp + lead)
            return
        # the desired state `setpoint_lead` samples ahead, stamped with that sample's time: joint_controller
        # applies it at that sample, so the arm follows the program sample by sample, not by DDS timing
        self.pub_setpoint.publish(m.joint_state(self.names, m.time_from_ns(s.stamp + lead), out[0], out[1]))
        self._set_progress(self.program.current.label, s.stamp)

    def _mark_stream(self, stamp_ns: int) -> None:
        """A joint_setpoint naming no joints (nothing changes) stamped ``stamp_ns``: a controller with
        trajectory.setpoint.wait answers every sample up to it, so that lockstep loop runs at this
        node's pace whatever the load, also while no program runs."""
        self.pub_setpoint.publish(m.joint_state([], m.time_from_ns(stamp_ns)))

    # ------------------------------------------------------------------ phases
    def _tick(self) -> None:
        """Start-up steps (connection, start service, planning) and the background jobs."""
        if self.finished:
            return
        if self.finish_at is not None:
            if time.monotonic() >= self.finish_at:
                self.finished = True
            return
        if self.phase == "waiting" and self.requested:
            self.subscribed = self.count_subscribers("joint_setpoint") > 0
            if self.ready is None and not self.experiment.needs_start_position():
                self._start_planning(None)  # plan first: the run then starts with the arm's first sample
            else:
                self._wait_for_arm()
        elif self.phase in ("planning", "identifying") and self.job is not None and not self.job.is_alive():
            self.job = None
            if self.job_error is not None:
                self._fail(self._describe(self.job_error))
            elif self.phase == "planning":
                self.ready = self.job_result  # the run starts in _on_sample, on a sample
                self.phase = "waiting"
                self.wait_since = None
            else:
                self._finish(self.job_result)

    def _ready_to_run(self) -> bool:
        return (self.phase == "waiting" and self.requested and self.ready is not None and self.started_loop
                and self.subscribed)

    def _wait_for_arm(self) -> None:
        now = time.monotonic()
        if self.wait_since is None:
            self.wait_since = now
            self._set_progress("waiting for joint_states, base_wrench and a joint_setpoint subscriber")
        timeout = self.params["connect_timeout"]
        if not self.started_loop:
            self._start_loop(now)
        elif self.ready is None and self.latest is not None and self.subscribed:
            self._start_planning(self.latest.position.copy())
            return
        if timeout > 0 and now - self.wait_since > timeout:
            missing = []
            if self.counts["joint_states"] == 0:
                missing.append("joint_states")
            if self.counts["base_wrench"] == 0:
                missing.append("base_wrench")
            if self.latest is None and not missing:
                missing.append("joint_states and base_wrench with matching stamps")
            if self.count_subscribers("joint_setpoint") == 0:
                missing.append("a joint_setpoint subscriber (joint_controller with trajectory.type:=setpoint)")
            if not self.started_loop:
                missing.append(f"the start service {self.params['start_service']} (or a connected loop)")
            self._fail(f"nothing from the arm after {timeout:g} s: no {', no '.join(missing)} "
                       f"(received {self.counts['joint_states']} joint_states, {self.counts['base_wrench']} "
                       "base_wrench); are arm_sim and joint_controller running on this ROS domain?")

    def _start_loop(self, now: float) -> None:
        """Call ``start_service`` once every link of the lockstep loop is seen (so no sample is lost)."""
        connected = (self.count_subscribers("joint_setpoint") >= 1 and self.count_publishers("joint_states") >= 1
                     and self.count_subscribers("joint_states") >= 2 and self.count_publishers("base_wrench") >= 1
                     and self.count_publishers("effort_command") >= 1
                     and self.count_subscribers("effort_command") >= 1)
        if self.start_call is None:
            if not connected:
                self.connected_since = None
                return
            if self.connected_since is None:
                self.connected_since = now
            if now - self.connected_since < 0.5:  # discovery settles; matching follows it
                return
            name = self.params["start_service"]
            if not hasattr(self, "_start_client"):
                self._start_client = self.create_client(Trigger, name)
            if not self._start_client.service_is_ready():
                return
            self.start_call = self._start_client.call_async(Trigger.Request())
            return
        if self.start_call.done():
            reply = self.start_call.result()
            if reply is not None and (reply.success or "already" in reply.message):
                self.get_logger().info(f"{self.params['start_service']}: {reply.message}")
                self.started_loop = True
                self.start_call = None
            else:
                self._fail(f"{self.params['start_service']} refused to start: "
                           f"{reply.message if reply is not None else self.start_call.exception()}")

    def _start_planning(self, start: np.ndarray | None) -> None:
        """Plan in the background; ``start`` (the arm's position) when joints keep their start position."""
        self.phase = "planning"
        label = ("designing the stops" if self.mode == "mass" else
                 "optimising the excitation" if self.experiment.excitation is None else "excitation from file")
        self._set_progress(f"planning: {label}")
        where = "" if start is None else f"arm at {np.round(start / DEG, 3).tolist()} deg; "
        self.get_logger().info(f"{where}planning: {label}")
        self._run_job(self._plan, self.experiment.rest_guess() if start is None else start)

    def _run_job(self, fn, *args) -> None:
        self.job_error = None
        self.job_result = None

        def work():
            try:
                self.job_result = fn(*args)
            except BaseException as err:  # reported by _tick
                self.job_error = err

        self.job = threading.Thread(target=work, name=f"identification-{self.phase}", daemon=True)
        self.job.start()

    def _describe(self, err: BaseException) -> str:
        from identification.data import DataError
        from identification.lsq import RankDeficientError

        if isinstance(err, (DataError, RankDeficientError, OptionError, StrictError)):
            return str(err)
        return f"{type(err).__name__}: {err}"

    # ------------------------------------------------------------------ planning (background)
    def _plan(self, start: np.ndarray) -> Program:
        plan: Plan = self.experiment.plan(start)
        self.plan = plan
        for note in plan.notes:
            self.get_logger().info(note)
        return plan.program

    def _start_program(self, program: Program, start: np.ndarray) -> None:
        """Run ``program`` from this sample on; its first move starts where the arm is."""
        from identification.data import SampleLog

        first = program.segments[0]
        p = self.params
        if first.kind == "move":
            first.q0 = start.copy()
            first.duration = move_duration(first.q1 - start, p["max_speed"], p["max_acceleration"],
                                           p["min_move_time"])
        self.record = RunRecord(self.names, self.moving, p.values, start)
        self.get_logger().info(f"running from {np.round(start / DEG, 3).tolist()} deg; setpoints "
                               f"{p['setpoint_lead']} samples ahead")
        self.program = program
        self.sample_log = SampleLog(self.names) if self.record_path is not None and self.mode == "mass" else None
        self.phase = "running"
        self.t_run = time.monotonic()
        self._set_progress(program.current.label)

    # ------------------------------------------------------------------ during the run
    def _segment_done(self, seg: Segment, samples: list[Sample]) -> None:
        log, failure = self.record.finish(seg, samples)
        for level, text in log:  # one call site per severity: rclpy refuses to change it at a site
            if level == "warn":
                self.get_logger().warn(text)
            else:
                self.get_logger().info(text)
        if failure is not None:
            self._fail(failure)

    def _start_identification(self) -> None:
        self.phase = "identifying"
        self._set_progress("identifying")
        wall = time.monotonic() - self.t_run
        self.get_logger().info(f"data complete ({wall:.1f} s wall); identifying")
        self._run_job(self._identify)

    # ------------------------------------------------------------------ identification (background)
    def _identify(self):
        """The shared pipeline on this run's samples (background thread)."""
        from identification.pipeline import Outputs, identify_inertial_data, identify_mass_stops

        p = self.params
        source = f"live:{self.get_fully_qualified_name()}"
        record = str(self.record_path) if self.record_path is not None else "not kept"
        outputs = Outputs(self.output, self.plot_path, report=None, samples=self.record_path,
                          source=f"recorded live from joint_states + base_wrench ({source}); the samples: {record}")
        if self.mode == "mass":
            outputs.plot_title = "Live mass identification: measured vs predicted base moments"
            live = {"settle_time": p["settle_time"], "average_time": p["mass.average_time"],
                    "planned_condition_number": self.plan.info["condition_number"],
                    "planned_stops_deg": np.round(self.plan.poses / DEG, 4),
                    "rest": rest_report(self.record.windows["stop"], self.names)}
            samples = self.record.labelled(self.sample_log.dataset(source)) if self.sample_log is not None else None
            return identify_mass_stops(self.model, self.record.stops(source), outputs,
                                       mass_options(p.values, self.experiment.axes),
                                       validation_on="identification data (the stops of this run)",
                                       data_extra={"live": live}, samples=samples)
        outputs.plot_title = "Live inertial identification: filtered base wrench"
        ds = self.record.motion(source)
        static, data_extra = None, None
        if p["inertial.static_pass"] == "stops":
            static, data_extra = self.record.static_pass(self.model, ds, p["inertial.fixed_tolerance"], source)
        return identify_inertial_data(self.model, ds, outputs, inertial_options(p.values), static,
                                      validation_on="identification data (the excitation of this run)",
                                      data_extra=data_extra, method_extra={"excitation": self.plan.trajectory.to_dict()})

    # ------------------------------------------------------------------ the end
    def _finish(self, result) -> None:
        self.result = result
        self.phase = "done"
        lsq = result.lsq
        summary = (f"{len(result.values)} base parameters, condition number {lsq.condition_number:.4g} "
                   f"(unit-norm columns {lsq.condition_number_scaled:.4g}); wrote {self.output}")
        extra = [str(x) for x in (self.plot_path, self.record_path) if x is not None]
        from identification.pipeline import summary as details

        self.get_logger().info(f"done: {summary}" + (f" (and {', '.join(extra)})" if extra else "") + "\n"
                               + details(result))
        for warning in result.warnings:
            self.get_logger().warn(warning)
        if result.warnings:
            summary += f"; {len(result.warnings)} warning(s)"
        self._set_progress(f"done: {summary}", force=True)
        self._end(0)

    def _fail(self, reason: str) -> None:
        self.phase = "failed"
        self.get_logger().error(f"identification failed: {reason}")
        self._set_progress(f"failed: {reason}", force=True)
        self._end(1)

    def _end(self, code: int) -> None:
        self.exit_code = code
        self.requested = False
        if self.params["exit_when_done"]:
            self.finish_at = time.monotonic() + 0.5  # let the last progress message go out
        else:
            self.get_logger().info("idle: call ~/start to run again")

    # ------------------------------------------------------------------ progress
    def _steps(self) -> tuple[int, int]:
        if self.program is None:
            return 0, 0
        seg = self.program.current
        kinds = [s.tag for s in self.program.segments if s.tag and s.tag[0] in ("stop", "static")]
        total = len(kinds)
        done = self.record.stops_done if self.record is not None else 0
        if seg is None:
            return total, total
        return min(done + 1, total), total

    def _set_progress(self, message: str, stamp: int | None = None, force: bool = False) -> None:
        self.message = message
        self._publish_progress(force=force)

    def _publish_progress(self, force: bool = False) -> None:
        """On every change of phase or message (and once a second): ~/progress; moves in the log."""
        if not hasattr(self, "_last_progress"):
            return
        key = (self.phase, self.message)
        changed = key != self._last_progress
        if not (changed or force):
            return
        self._last_progress = key
        step, steps = self._steps()
        running = self.phase == "running" and self.program is not None
        percent = self.program.percent(self.last_stamp) if running else \
            {"done": 100.0, "identifying": 100.0}.get(self.phase, 0.0)
        text = f"{self.mode}: {self.message}" + (f" ({percent:.0f} %)" if running else "")
        if changed and running and not self.message.endswith(("settling", "averaging")):
            self.get_logger().info(text)
        status = DiagnosticStatus(name="identification", hardware_id=self.params["robot"])
        status.level = DiagnosticStatus.ERROR if self.phase == "failed" else DiagnosticStatus.OK
        status.message = text
        sim_time = "" if self.last_stamp is None else f"{self.last_stamp / NS:.3f}"
        status.values = [KeyValue(key="mode", value=self.mode), KeyValue(key="phase", value=self.phase),
                         KeyValue(key="step", value=str(step)), KeyValue(key="steps", value=str(steps)),
                         KeyValue(key="percent", value=f"{percent:.1f}"), KeyValue(key="sim_time", value=sim_time),
                         KeyValue(key="output", value=str(self.output))]
        if self.result is not None:
            status.values.append(KeyValue(key="condition_number", value=f"{self.result.lsq.condition_number:.6g}"))
        msg = DiagnosticArray(status=[status])
        if self.last_stamp is not None:
            msg.header.stamp = m.time_from_ns(self.last_stamp)
        self.pub_progress.publish(msg)


def _spin(node: IdentificationNode, executor) -> None:
    while not node.finished and node.context.ok():
        executor.spin_once(timeout_sec=0.1)


def main(argv=None) -> int:
    """The ``identification`` executable: run the node until it is done; its exit status."""
    made: list[IdentificationNode] = []

    def make():
        made.append(IdentificationNode())
        return made[-1]

    code = spin_main("identification", make, argv, spin=_spin)
    return code if code or not made else made[0].exit_code


if __name__ == "__main__":
    sys.exit(main())
