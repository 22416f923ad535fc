"""ft_estimator node: joint torques from the base F/T sensor, over DDS.

Subscribes ``joint_states`` (sensor_msgs/JointState, joints matched by name) and ``base_wrench``
(geometry_msgs/WrenchStamped, the wrench the arm exerts on the sensor in ``sensor_frame``), pairs
them by stamp (:class:`basesense_ros.stamp_join.StampJoin`: each wrench sample with the joint state
closest to it within ``stamp_tolerance``) and publishes, exactly once per paired wrench sample, ``estimated_joint_torque`` (sensor_msgs/JointState: ``name`` = the estimated
joints, ``effort`` = torque [N·m], ``position`` = the joint positions used, header.stamp = the
wrench's stamp). A lockstep controller can therefore wait for the estimate of each sample; within
one run of the clock a stamp is never published twice (after a clock jump backwards, e.g. a
simulator reset, the filter and the tare restart and stamps may repeat).

Plausibility (:mod:`ft_estimator.plausibility`, parameters ``plausibility.*``): every paired
wrench is checked (sensor range, rate of change, the arm model's envelope, the joint torques
against the effort limits) before it reaches the estimator. An implausible sample is still
answered, for its stamp, with an ``estimated_joint_torque`` whose efforts are ALL NaN (positions =
the joint positions used): a subscriber sees the estimate is invalid, a lockstep controller still
gets one answer per sample. The reading is not fed to the estimator (its filter and tare never see
it), and ``diagnostics`` go to ERROR at once, naming the check (keys ``check``, ``axis``, ``value``,
``limit``, ``invalid_samples``); they return to OK only when the wrench has been plausible for
``plausibility.window`` s of stamp time (``plausible_for`` counts it).

``diagnostics`` (diagnostic_msgs/DiagnosticArray, 1 Hz and at each plausibility change): mode, pairs made, unpaired drops,
malformed messages, duplicates, stale messages, clock resets. A malformed message (missing joints,
NaN/Inf, wrong array lengths, wrong frame) is dropped with a throttled warning naming the problem;
the node never dies on one message. Service ``~/tare`` (std_srvs/Trigger): re-tare on the latest
sample (the ``tare`` mode's W_tare; the first sample is always the tare, and with ``retare_after``
the first sample that long after it too).

Parameters (``ros2 param describe`` shows ranges and descriptions; invalid values are refused with
the reason): robot | robot_description, sensor_frame, mode (live), remove_gravity (live), joints,
filter.* (live), use_measured_velocity (live), stamp_tolerance (live), retare_after, parameters_file,
plausibility.* (live).
QoS: reliable, depth 100 for the data topics.
"""
from __future__ import annotations

import math
import sys
import time

import numpy as np
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import WrenchStamped
from rclpy.node import Node
from sensor_msgs.msg import JointState
from std_srvs.srv import Trigger

from arm_description.model import SENSOR_FRAME
from basesense_ros import messages as m
from basesense_ros.param_spec import Param
from basesense_ros.params import ParamSet
from basesense_ros.payload import apply_payload, changed as payload_changed, payload_params
from basesense_ros.qos import loop_qos
from basesense_ros.robot import load_model, robot_description_params
from basesense_ros.spin import main as spin_main
from basesense_ros.stamp_join import StampJoin
from ft_estimator.config import EstimatorConfig
from ft_estimator.differentiation import METHODS, FilterConfig
from ft_estimator.estimator import TorqueEstimator
from ft_estimator.identified import load_parameters
from ft_estimator.modes import MODES, SampleTerms
from ft_estimator.plausibility import AXES, Monitor, Plausibility, Verdict, plausibility_config, plausibility_params

ALL = "all"
JOINT_STATES, WRENCH = "joint_states", "base_wrench"  # the joined streams, named by their topics
WARN_PERIOD = 1.0  # s between two warnings of the same kind


def base_params() -> list[Param]:
    """Parameters known before the robot is loaded."""
    d = FilterConfig()
    return [
        *robot_description_params(),
        Param("sensor_frame", SENSOR_FRAME, "URDF link at the sensor centre (the wrench's frame)", read_only=True),
        Param("mode", "static", "static: proximal weights subtracted (exact at rest); tare: thesis "
              "fine-motion form A(q)(W - W_tare); dynamic: full Newton-Euler (eqs 2.7-2.9)", choices=MODES),
        Param("remove_gravity", False, "subtract the gravity torque (eq 2.6): publish the dynamic part only"),
        Param("filter.method", d.method, "differentiator giving velocity/acceleration from positions "
              "(dynamic mode): svf = 2nd-order state-variable filter, savgol = causal Savitzky-Golay",
              choices=METHODS),
        Param("filter.cutoff", d.cutoff, "svf natural frequency", 0.1, 500.0, unit="Hz"),
        Param("filter.damping", d.damping, "svf damping ratio (1 = critically damped)", 0.1, 10.0),
        Param("filter.window", d.window, "savgol window", 3, 501, unit="samples"),
        Param("filter.order", d.order, "savgol polynomial degree", 2, 6),
        Param("filter.max_gap", d.max_gap, "a longer gap between samples restarts the filter at rest",
              0.001, 10.0, unit="s"),
        Param("use_measured_velocity", False, "dynamic mode: velocity from joint_states instead of the filter"),
        Param("stamp_tolerance", 0.001, "max stamp difference of a joint_states/base_wrench pair "
              "(keep below half the sample period)", 0.0, 1.0, unit="s"),
        Param("retare_after", 0.0, "tare once more on the first sample this long after the first one "
              "(the arm at rest just before the motion, ch. 2.2.3); 0 = only the first sample", 0.0, 1e6,
              unit="s", read_only=True),
        Param("parameters_file", "", "identified parameter YAML (sensor offset/calibration, link "
              "inertias); empty: URDF values, ideal sensor", read_only=True),
        *payload_params(),  # the accepted payload: in the gravity removal (basesense_ros.payload)
    ]


def joint_params(names: list[str]) -> list[Param]:
    """The ``joints`` parameter, checked against the robot's joint ``names``."""
    def check(value):
        if list(value) == [ALL]:
            return None
        unknown = [j for j in value if j not in names]
        if unknown:
            return f"joints: unknown joints {unknown}; the robot's joints are {names}"
        if len(set(value)) != len(value):
            return f"joints lists a joint twice: {list(value)}"
        return None

    return [Param("joints", [ALL], f"joints to estimate, in output order; ['{ALL}'] = every joint "
                  f"({', '.join(names)})", read_only=True, check=check)]


def estimator_config(values: dict) -> EstimatorConfig:
    """The typed estimator configuration of the node's parameter ``values``."""
    joints = None if list(values["joints"]) == [ALL] else tuple(values["joints"])
    return EstimatorConfig(
        mode=values["mode"],
        remove_gravity=values["remove_gravity"],
        joints=joints,
        filter=FilterConfig(method=values["filter.method"], cutoff=values["filter.cutoff"],
                            damping=values["filter.damping"], window=values["filter.window"],
                            order=values["filter.order"], max_gap=values["filter.max_gap"]),
        use_measured_velocity=values["use_measured_velocity"],
        stamp_tolerance=values["stamp_tolerance"],
        retare_after=values["retare_after"],
    )


class FtEstimatorNode(Node):
    """The ``ft_estimator`` node (see the module docstring): a :class:`TorqueEstimator` (eqs 2.7-2.11) fed
    each base_wrench sample joined with its joint state (:class:`StampJoin`), one estimate per sample."""

    def __init__(self):
        super().__init__("ft_estimator")
        self.params = ParamSet(self, base_params(), self._on_change)
        self.model = load_model(self.params.values, self.params["sensor_frame"])
        self.params.add(joint_params(self.model.joint_names))
        self.params.add(plausibility_params(self.model))
        self.plausibility = Plausibility(self.model, plausibility_config(self.params.values))
        # diagnostics at ERROR from an implausible sample until plausibility.window s of plausible ones
        self.monitor = Monitor(self.plausibility, self.params["plausibility.window"])
        self.joint_names = self.model.joint_names
        parameters = None
        if self.params["parameters_file"]:
            parameters = load_parameters(self.params["parameters_file"])
        self.estimator = TorqueEstimator(self.model, estimator_config(self.params.values), parameters=parameters)
        apply_payload(self.model, self.params.values)  # after the identified parameters
        cfg = self.estimator.config
        self.join = StampJoin((WRENCH, JOINT_STATES), int(round(cfg.stamp_tolerance * 1e9)))
        self.malformed = {JOINT_STATES: 0, WRENCH: 0}
        self._warned: dict[str, float] = {}
        self._suppressed: dict[str, int] = {}
        self.last_stamp: int | None = None
        self.origin: int | None = None  # ns; estimator times are seconds since it (exact steps)
        qos = loop_qos()
        self.pub = self.create_publisher(JointState, "estimated_joint_torque", qos)
        self.pub_diag = self.create_publisher(DiagnosticArray, "diagnostics", qos)
        self.create_subscription(JointState, "joint_states", self._on_joint_state, qos)
        self.create_subscription(WrenchStamped, "base_wrench", self._on_wrench, qos)
        self.create_service(Trigger, "~/tare", self._srv_tare)
        self.create_timer(1.0, self._publish_diagnostics)
        calibrated = "identity" if self.estimator.calibration.is_identity else "from parameters_file"
        self.get_logger().info(
            f"ft_estimator: {self.model.source} ({len(self.joint_names)} joints {self.joint_names}), "
            f"sensor frame {self.params['sensor_frame']}, mode {cfg.mode}, remove_gravity "
            f"{cfg.remove_gravity}, estimating {self.estimator.output_names}, calibration {calibrated}, "
            f"stamp tolerance {cfg.stamp_tolerance * 1e3:.3f} ms")

    # ------------------------------------------------------------ parameters
    def _on_change(self, changes: dict) -> None:
        if not hasattr(self, "estimator"):
            return
        if any(k.startswith("plausibility.") for k in changes):
            if not hasattr(self, "plausibility"):
                return
            self.plausibility.configure(plausibility_config({**self.params.values, **changes}))
            self.monitor.window = float(changes.get("plausibility.window", self.monitor.window))
            if all(k.startswith("plausibility.") for k in changes):
                self.get_logger().info(f"parameters changed: {changes}")
                return
        config = estimator_config({**self.params.values, **changes})
        config.validate(self.joint_names)  # ValueError -> the reason the change is refused
        if payload_changed(changes):
            apply_payload(self.model, {**self.params.values, **changes})
        self.estimator.configure(mode=config.mode, remove_gravity=config.remove_gravity, filter=config.filter,
                                 use_measured_velocity=config.use_measured_velocity,
                                 stamp_tolerance=config.stamp_tolerance)
        self.join.tolerance_ns = int(round(config.stamp_tolerance * 1e9))
        self.get_logger().info(f"parameters changed: {changes}")

    # ------------------------------------------------------------ input
    def _warn(self, kind: str, text: str) -> None:
        """A warning at most once per WARN_PERIOD per kind, with the count of the ones held back."""
        now = time.monotonic()
        if now - self._warned.get(kind, -math.inf) < WARN_PERIOD:
            self._suppressed[kind] = self._suppressed.get(kind, 0) + 1
            return
        held = self._suppressed.pop(kind, 0)
        self._warned[kind] = now
        self.get_logger().warn(text + (f" ({held} more since the last report)" if held else ""))

    def _on_joint_state(self, msg: JointState) -> None:
        try:
            if len(set(msg.name)) != len(msg.name):
                raise ValueError(f"joint_states names a joint twice: {list(msg.name)}")
            q = m.select(msg, "position", self.joint_names)
            _finite(q, "joint_states.position", self.joint_names)
            v = None
            if self.estimator.config.use_measured_velocity:
                v = m.select(msg, "velocity", self.joint_names)
                _finite(v, "joint_states.velocity", self.joint_names)
        except ValueError as err:
            self.malformed[JOINT_STATES] += 1
            self._warn("malformed joint_states", f"dropped malformed joint_states: {err}")
            return
        self._offer(JOINT_STATES, m.stamp_ns(msg.header.stamp), (q, v))

    def _on_wrench(self, msg: WrenchStamped) -> None:
        try:
            frame = msg.header.frame_id
            if frame and frame != self.params["sensor_frame"]:
                raise ValueError(f"base_wrench is in frame '{frame}', not the sensor frame "
                                 f"'{self.params['sensor_frame']}'")
            w = m.wrench_array(msg)
            _finite(w, "base_wrench", list(AXES))
        except ValueError as err:
            self.malformed[WRENCH] += 1
            self._warn("malformed base_wrench", f"dropped malformed base_wrench: {err}")
            return
        self._offer(WRENCH, m.stamp_ns(msg.header.stamp), w)

    def _offer(self, topic: str, stamp: int, payload) -> None:
        res = self.join.offer(topic, stamp, payload)
        if res.dropped:
            self._warn(f"drop {topic}", f"dropped {topic}: {res.dropped}")
        if res.restarted:
            self.estimator.reset()
            self.monitor.reset()
            self.last_stamp = None
            self.origin = None
            self.get_logger().warn(f"clock jumped back on {topic} (to {stamp * 1e-9:.6f} s): buffers, "
                                   "filter and tare restarted")
        for sample in res.joined:
            self._estimate(sample)

    def _estimate(self, sample) -> None:
        """Estimate and publish the torques of one joined sample (wrench and joint state of one stamp)."""
        q, v = sample.values[JOINT_STATES]
        stamp = sample.stamp
        if self.origin is None:
            self.origin = stamp
        t = (stamp - self.origin) * 1e-9
        idx = self.estimator.output_index
        try:  # inputs are checked on arrival; kept so that one sample never kills the node
            wrench = self.estimator.calibration.apply(sample.values[WRENCH])
            terms = SampleTerms(self.model, q)  # evaluated once for the check and the estimate
            result = self.monitor.update(t, q, wrench, terms=terms)  # at rest: the same checks as offline
            if not result.ok:  # not fed to the estimator: its filter and tare never see the reading
                self._implausible(stamp, q[idx], result.failed)
                return
            est = self.estimator.update(t, q, sample.values[WRENCH], v, terms=terms)
        except ValueError as err:
            self._warn("estimate", f"no estimate for {stamp * 1e-9:.9f} s: {err}")
            return
        self.pub.publish(m.joint_state(self.estimator.output_names, m.time_from_ns(stamp),
                                       position=q[idx], effort=est.torque[idx]))
        self.last_stamp = stamp
        if self.monitor.changed:
            self.get_logger().info(f"base_wrench plausible again for {self.monitor.window:.3f} s (last failure: "
                                   f"{self.monitor.fault.message}; {self.monitor.invalid} implausible samples)")
            self._publish_diagnostics()

    def _implausible(self, stamp: int, q, verdict: Verdict) -> None:
        """Answer an implausible sample: every effort NaN (the positions used), diagnostics to ERROR."""
        self.pub.publish(m.joint_state(self.estimator.output_names, m.time_from_ns(stamp), position=q,
                                       effort=np.full(len(q), np.nan)))
        self.last_stamp = stamp
        self._warn(f"implausible {verdict.check}",
                   f"implausible base_wrench at {stamp * 1e-9:.9f} s, not used: {verdict.message}")
        if self.monitor.changed:
            self._publish_diagnostics()

    # ------------------------------------------------------------ services and diagnostics
    def _srv_tare(self, request, response):
        tare = self.estimator.tare()
        response.success = True
        if tare is None:
            response.message = "no sample yet: the next paired sample will be the tare"
        else:
            response.message = (f"tared at t = {tare.time + (self.origin or 0) * 1e-9:.6f} s: W_tare = "
                                f"{np.round(tare.wrench, 6).tolist()} (N, N·m)")
        self.get_logger().info(response.message)
        return response

    def _publish_diagnostics(self) -> None:
        c = self.join.counters
        cfg = self.estimator.config
        status = DiagnosticStatus(name="ft_estimator", hardware_id=self.model.source)
        bad = self.malformed[JOINT_STATES] + self.malformed[WRENCH]
        status.level = DiagnosticStatus.WARN if bad else DiagnosticStatus.OK
        status.message = f"{bad} malformed messages dropped" if bad else "ok"
        mon = self.monitor
        if mon.faulted:
            status.level = DiagnosticStatus.ERROR
            status.message = (f"implausible base_wrench ({mon.fault.message}): estimates with NaN efforts; "
                              f"{mon.invalid} implausible samples")
        f = mon.fault
        tare = self.estimator.tare_state
        values = {
            "mode": cfg.mode, "remove_gravity": str(cfg.remove_gravity), "pairs": c.joined,
            "unpaired_joint_states": c.unpaired[JOINT_STATES], "unpaired_wrenches": c.unpaired[WRENCH],
            "malformed_joint_states": self.malformed[JOINT_STATES], "malformed_wrenches": self.malformed[WRENCH],
            "duplicates": c.duplicates, "stale": c.stale, "clock_resets": c.restarts,
            "last_stamp": "none" if self.last_stamp is None else f"{self.last_stamp * 1e-9:.9f}",
            "tare_time": "none" if tare is None else f"{tare.time + (self.origin or 0) * 1e-9:.9f}",
            "plausibility": ("off" if not self.plausibility.config.enabled else
                             "implausible" if mon.faulted else "ok"),
            "invalid_samples": mon.invalid,
            "check": "none" if f is None else f.check, "axis": "none" if f is None else f.axis,
            "value": "none" if f is None else f"{f.value:.6g}", "limit": "none" if f is None else f"{f.limit:.6g}",
            "plausible_for": "none" if mon.plausible_for is None else f"{mon.plausible_for:.3f}",
        }
        status.values = [KeyValue(key=k, value=str(v)) for k, v in values.items()]
        msg = DiagnosticArray(status=[status])
        msg.header.stamp = (self.get_clock().now().to_msg() if self.last_stamp is None
                            else m.time_from_ns(self.last_stamp))
        self.pub_diag.publish(msg)


def _finite(values: np.ndarray, what: str, names: list[str]) -> None:
    bad = np.flatnonzero(~np.isfinite(values))
    if bad.size:
        raise ValueError(f"{what} is not finite for {[names[i] for i in bad]}: {values[bad].tolist()}")


def main(argv=None) -> int:
    """Run the node until shutdown (``ros2 run ft_estimator ft_estimator``); the exit status."""
    return spin_main("ft_estimator", FtEstimatorNode, argv)


if __name__ == "__main__":
    sys.exit(main())
