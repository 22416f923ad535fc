"""contact_estimator node: whole-arm contact sensing from the base F/T sensor, over DDS.

Subscribes ``joint_states`` (sensor_msgs/JointState, joints matched by name) and ``base_wrench``
(geometry_msgs/WrenchStamped, frame ``sensor_frame``), joins them by stamp
(:class:`basesense_ros.stamp_join.StampJoin`) and runs :class:`contact_sensing.estimator.ContactEstimator`
once per joined sample. Publishes (stamp = the sample's):

- ``contact`` (diagnostic_msgs/DiagnosticArray, every sample): one status ``contact``, level OK (no
  contact), WARN (contact), ERROR (the force exceeds its link's limit, or a stop was requested);
  ``values``: detected, link (the reported one, "" if none), point (x y z in the sensor frame, m),
  force (N, sensor frame), force_norm, peak_force, limit (N), limit_exceeded, ambiguous, candidates
  ("link:x,y,z;..." every link the line of action enters), residual (6 values, N and N·m),
  statistic, threshold, confidence, stop_requested;
- ``contact/wrench`` (geometry_msgs/WrenchStamped, while a contact is detected): the identified force
  in the axes of the contact link (frame_id = the link), about the contact point (torque 0);
- ``contact/point`` (geometry_msgs/PointStamped, with it): the contact point in the link's frame;
- ``contact/wrist_wrench`` (geometry_msgs/WrenchStamped, frame ``tool_frame``, while a contact on the
  end effector is detected): the external wrench at the tool (a virtual wrist F/T sensor);
- ``contact/residual`` (geometry_msgs/WrenchStamped, frame ``sensor_frame``, every sample);
- ``diagnostics`` (1 Hz): samples, detections, stop calls, malformed/unpaired messages, the time
  spent per sample (estimate and publish; median and 99th percentile of the last 1000).

Reaction: with ``stop_service`` set (e.g. ``/joint_controller/emergency_stop`` or
``/arm_sim/emergency_stop``, std_srvs/Trigger), the node calls it on the sample a stop is requested
(``reaction``: ``stop`` on every detection, ``limit`` above the link's force limit); the request is
latched until ``~/clear_stop`` (std_srvs/Trigger). ``reaction: compliant`` instead sets the parameters
of ``compliant_controller`` (its standard rcl_interfaces/srv/SetParameters service) on the detecting
sample: every joint on ``pd`` with kp = 0 and kd = ``compliant.damping``, which with the controller's
gravity feed-forward is gravity compensation (the arm yields to the contact); a refused parameter is an
error. If the service is not available the failure is an ERROR in ``diagnostics`` and in the log,
never silent. ``~/reset`` restarts the estimator (filter,
tare, detection). Thresholds, band, limits and the reaction can be changed live (``ros2 param set``).
"""
from __future__ import annotations

import math
import sys
import time
from collections import deque

import numpy as np
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import PointStamped, WrenchStamped
from rcl_interfaces.srv import SetParameters
from rclpy.node import Node
from rclpy.parameter import Parameter
from sensor_msgs.msg import JointState
from std_srvs.srv import Trigger

from basesense_ros import messages as m
from basesense_ros.params import ParamSet
from basesense_ros.qos import loop_qos
from basesense_ros.robot import load_model
from basesense_ros.spin import main as spin_main
from basesense_ros.stamp_join import StampJoin
from contact_sensing.config import (LIVE, band, compliant_parameters, contact_config, filter_config, matched_config,
                                    params)
from contact_sensing.estimator import ContactEstimator
from contact_sensing.geometry import ArmGeometry
from contact_sensing.residual import ResidualModel
from ft_estimator.identified import load_parameters

JOINT_STATES, WRENCH = "joint_states", "base_wrench"
WARN_PERIOD = 1.0  # s between two warnings of the same kind


def _vec(x) -> str:
    return " ".join(f"{v:.6g}" for v in np.asarray(x, dtype=float))


class ContactEstimatorNode(Node):
    """The ``contact_estimator`` node (module docstring)."""

    def __init__(self):
        super().__init__("contact_estimator")
        self.params = ParamSet(self, params(), self._on_change)
        self.model = load_model(self.params.values, self.params["sensor_frame"])
        calibration = None
        if self.params["parameters_file"]:
            parameters = load_parameters(self.params["parameters_file"])
            parameters.apply(self.model)
            calibration = parameters.calibration
        self.joint_names = self.model.joint_names
        self.geometry = ArmGeometry(self.model)
        values = self.params.values
        self.residual = ResidualModel(self.model, band(values), filter_config(values), calibration,
                                      tare=int(values["tare_samples"]), matched=matched_config(values))
        self.estimator = ContactEstimator(self.residual, self.geometry, contact_config(values))
        self.join = StampJoin((WRENCH, JOINT_STATES), int(round(values["stamp_tolerance"] * 1e9)))
        self.malformed = {JOINT_STATES: 0, WRENCH: 0}
        self.samples = self.detections = 0
        self.compute_times: deque = deque(maxlen=1000)  # s per joined sample: estimate and publish
        self.stop_calls: list[str] = []
        self.stop_error = ""
        self._warned: dict[str, float] = {}
        self.origin: int | None = None
        self.last_stamp: int | None = None
        qos = loop_qos()
        self.pub_contact = self.create_publisher(DiagnosticArray, "contact", qos)
        self.pub_wrench = self.create_publisher(WrenchStamped, "contact/wrench", qos)
        self.pub_point = self.create_publisher(PointStamped, "contact/point", qos)
        self.pub_wrist = self.create_publisher(WrenchStamped, "contact/wrist_wrench", qos)
        self.pub_residual = self.create_publisher(WrenchStamped, "contact/residual", qos)
        self.pub_diag = self.create_publisher(DiagnosticArray, "diagnostics", qos)
        self.create_subscription(JointState, "joint_states", self._on_joint_state, qos)
        self.create_subscription(WrenchStamped, "base_wrench", self._on_wrench, qos)
        self.create_service(Trigger, "~/clear_stop", self._srv_clear)
        self.create_service(Trigger, "~/reset", self._srv_reset)
        self.stop_client = (self.create_client(Trigger, self.params["stop_service"])
                            if self.params["stop_service"] else None)
        controller = self.params["compliant_controller"].rstrip("/")
        self.compliant_service = f"{controller}/set_parameters" if controller else ""
        self.compliant_client = (self.create_client(SetParameters, self.compliant_service)
                                 if controller else None)
        self.create_timer(1.0, self._publish_diagnostics)
        self.get_logger().info(
            f"contact_estimator: {self.model.source}, links with geometry {self.geometry.links}, end effector "
            f"{self.geometry.end_effector}, threshold {self.estimator.detector.threshold:.2f} (false-alarm rate "
            f"{values['detection.false_alarm_rate']:g}/sample), reaction {values['reaction']}, stop service "
            f"'{values['stop_service'] or 'none'}'")

    # ------------------------------------------------------------ parameters
    def _on_change(self, changes: dict) -> None:
        if not hasattr(self, "estimator"):
            return
        values = {**self.params.values, **changes}
        config = contact_config(values)  # ValueError -> the reason the change is refused
        if any(k in LIVE for k in changes):
            self.estimator.configure(config)
            self.residual.band = band(values)
            self.join.tolerance_ns = int(round(values["stamp_tolerance"] * 1e9))
        self.get_logger().info(f"parameters changed: {changes}")

    # ------------------------------------------------------------ input
    def _warn(self, kind: str, text: str, error: bool = False) -> None:
        now = time.monotonic()
        if now - self._warned.get(kind, -math.inf) < WARN_PERIOD:
            return
        self._warned[kind] = now
        (self.get_logger().error if error else self.get_logger().warn)(text)

    def _on_joint_state(self, msg: JointState) -> None:
        try:
            q = m.select(msg, "position", self.joint_names)
            if not np.all(np.isfinite(q)):
                raise ValueError(f"joint_states.position is not finite: {q.tolist()}")
        except ValueError as err:
            self.malformed[JOINT_STATES] += 1
            self._warn("malformed joint_states", f"dropped malformed joint_states: {err}")
            return
        self._offer(JOINT_STATES, m.stamp_ns(msg.header.stamp), q)

    def _on_wrench(self, msg: WrenchStamped) -> None:
        try:
            frame = msg.header.frame_id
            if frame and frame != self.params["sensor_frame"]:
                raise ValueError(f"base_wrench is in frame '{frame}', not '{self.params['sensor_frame']}'")
            w = m.wrench_array(msg)
            if not np.all(np.isfinite(w)):
                raise ValueError(f"base_wrench is not finite: {w.tolist()}")
        except ValueError as err:
            self.malformed[WRENCH] += 1
            self._warn("malformed base_wrench", f"dropped malformed base_wrench: {err}")
            return
        self._offer(WRENCH, m.stamp_ns(msg.header.stamp), w)

    def _offer(self, topic: str, stamp: int, payload) -> None:
        res = self.join.offer(topic, stamp, payload)
        if res.restarted:
            self.estimator.reset()
            self.origin = None
            self.get_logger().warn(f"clock jumped back on {topic}: estimator restarted")
        for sample in res.joined:
            self._estimate(sample)

    # ------------------------------------------------------------ per sample
    def _estimate(self, sample) -> None:
        start = time.perf_counter()
        self._estimate_and_publish(sample)
        self.compute_times.append(time.perf_counter() - start)

    def _estimate_and_publish(self, sample) -> None:
        stamp = sample.stamp
        if self.origin is None:
            self.origin = stamp
        q = sample.values[JOINT_STATES]
        state = self.estimator.update((stamp - self.origin) * 1e-9, q, sample.values[WRENCH])
        self.samples += 1
        self.last_stamp = stamp
        t = m.time_from_ns(stamp)
        sensor = self.params["sensor_frame"]
        self.pub_residual.publish(m.wrench_stamped(state.residual, sensor, t))
        iso = state.isolation
        if state.onset:
            self.detections += 1
        if state.stop:
            self._call_stop(stamp, iso.link if iso else None, state.peak_force)
        link = iso.link if iso is not None and iso.link else ""
        if state.detected and link:
            X = self.model.frame_placement(q, link)
            R, p = np.asarray(X.rotation), np.asarray(X.translation)
            self.pub_wrench.publish(m.wrench_stamped(np.concatenate([R.T @ iso.force, np.zeros(3)]), link, t))
            point = PointStamped()
            point.header.stamp, point.header.frame_id = t, link
            point.point.x, point.point.y, point.point.z = (float(v) for v in R.T @ (iso.point - p))
            self.pub_point.publish(point)
            if iso.wrist_wrench is not None:
                self.pub_wrist.publish(m.wrench_stamped(iso.wrist_wrench, self.params["tool_frame"], t))
        self.pub_contact.publish(self._contact_message(state, link, t))

    def _contact_message(self, state, link: str, t) -> DiagnosticArray:
        iso = state.isolation
        status = DiagnosticStatus(name="contact", hardware_id=self.model.source)
        limit = self.estimator.config.limit(link or None)
        if state.limit_exceeded or self.estimator.stop_requested:
            status.level = DiagnosticStatus.ERROR
            status.message = (f"contact on {link or 'no link'}: {state.peak_force:.1f} N"
                              + (f" above the {limit:g} N limit" if state.limit_exceeded else "")
                              + ("; stop requested" if self.estimator.stop_requested else ""))
        elif state.detected:
            status.level = DiagnosticStatus.WARN
            status.message = f"contact on {link or 'no link'}"
        else:
            status.level = DiagnosticStatus.OK
            status.message = "no contact"
        force = iso.force if iso is not None else np.zeros(3)
        candidates = ";".join(f"{c.link}:{_vec(c.point).replace(' ', ',')}" for c in iso.candidates) if iso else ""
        values = {
            "detected": str(state.detected), "link": link,
            "point": _vec(iso.point) if iso is not None and iso.point is not None else "",
            "force": _vec(force), "force_norm": f"{np.linalg.norm(force):.6g}",
            "peak_force": f"{state.peak_force:.6g}", "limit": f"{limit:.6g}",
            "limit_exceeded": str(state.limit_exceeded), "ambiguous": str(bool(iso and iso.ambiguous)),
            "candidates": candidates, "residual": _vec(state.residual), "statistic": f"{state.statistic:.6g}",
            "threshold": f"{state.threshold:.6g}", "confidence": f"{state.confidence:.6g}",
            "stop_requested": str(self.estimator.stop_requested),
        }
        status.values = [KeyValue(key=k, value=v) for k, v in values.items()]
        msg = DiagnosticArray(status=[status])
        msg.header.stamp = t
        return msg

    def _call_stop(self, stamp: int, link, force: float) -> None:
        what = f"contact on {link or 'no link'} ({force:.1f} N) at {stamp * 1e-9:.6f} s"
        if self.params["reaction"] == "compliant":
            self._call_compliant(stamp, what)
            return
        if self.stop_client is None:
            self.get_logger().warn(f"{what}: stop requested, no stop_service configured")
            return
        if not self.stop_client.service_is_ready():
            self.stop_error = f"stop service {self.params['stop_service']} not available"
            self._warn("stop", f"{what}: {self.stop_error}", error=True)
            return
        self.stop_calls.append(f"{stamp * 1e-9:.9f}")
        future = self.stop_client.call_async(Trigger.Request())
        future.add_done_callback(self._stop_done)
        self.get_logger().error(f"{what}: called {self.params['stop_service']}")

    def compliant_parameters(self) -> list:
        """The controller parameters of the compliant law (:func:`contact_sensing.config.compliant_parameters`)."""
        values = compliant_parameters(self.joint_names, float(self.params["compliant.damping"]))
        return [Parameter(name, value=value) for name, value in values.items()]

    def _call_compliant(self, stamp: int, what: str) -> None:
        if self.compliant_client is None:
            self.stop_error = f"{what}: compliant reaction requested, no compliant_controller configured"
            self._warn("stop", self.stop_error, error=True)
            return
        if not self.compliant_client.service_is_ready():
            self.stop_error = f"compliant reaction: {self.compliant_service} not available"
            self._warn("stop", f"{what}: {self.stop_error}", error=True)
            return
        self.stop_calls.append(f"{stamp * 1e-9:.9f}")
        request = SetParameters.Request(parameters=[p.to_parameter_msg() for p in self.compliant_parameters()])
        future = self.compliant_client.call_async(request)
        future.add_done_callback(self._compliant_done)
        self.get_logger().error(f"{what}: compliant law set through {self.compliant_service}")

    def _compliant_done(self, future) -> None:
        try:
            results = future.result().results
        except Exception as err:  # a service failure is reported, never raised into the executor
            self.stop_error = f"compliant reaction: {self.compliant_service} call failed: {err}"
        else:
            refused = [f"{p.name}: {r.reason}" for p, r in zip(self.compliant_parameters(), results) if not r.successful]
            self.stop_error = f"compliant reaction refused: {'; '.join(refused)}" if refused else ""
        if self.stop_error:
            self.get_logger().error(self.stop_error)

    def _stop_done(self, future) -> None:
        try:
            response = future.result()
        except Exception as err:  # a service failure is reported, never raised into the executor
            self.stop_error = f"stop service call failed: {err}"
        else:
            self.stop_error = "" if response.success else f"stop refused: {response.message}"
        if self.stop_error:
            self.get_logger().error(self.stop_error)

    # ------------------------------------------------------------ services and diagnostics
    def _srv_clear(self, request, response):
        self.estimator.clear_stop()
        response.success, response.message = True, "stop request cleared"
        return response

    def _srv_reset(self, request, response):
        self.estimator.reset()
        self.origin = None
        response.success, response.message = True, "estimator restarted (filter, tare, detection)"
        return response

    def _publish_diagnostics(self) -> None:
        c = self.join.counters
        status = DiagnosticStatus(name="contact_estimator", hardware_id=self.model.source)
        bad = self.malformed[JOINT_STATES] + self.malformed[WRENCH]
        if self.stop_error:
            status.level, status.message = DiagnosticStatus.ERROR, self.stop_error
        elif self.estimator.stop_requested:
            status.level, status.message = DiagnosticStatus.ERROR, "contact: stop requested"
        elif bad:
            status.level, status.message = DiagnosticStatus.WARN, f"{bad} malformed messages dropped"
        else:
            status.level, status.message = DiagnosticStatus.OK, "ok"
        values = {"samples": self.samples, "detections": self.detections, "stop_calls": len(self.stop_calls),
                  "last_stop_call": self.stop_calls[-1] if self.stop_calls else "none",
                  "unpaired_joint_states": c.unpaired[JOINT_STATES], "unpaired_wrenches": c.unpaired[WRENCH],
                  "malformed_joint_states": self.malformed[JOINT_STATES], "malformed_wrenches": self.malformed[WRENCH],
                  "tared": str(self.residual.tared),
                  "compute_median_ms": f"{np.median(self.compute_times) * 1e3:.4f}" if self.compute_times else "none",
                  "compute_p99_ms": f"{np.percentile(self.compute_times, 99) * 1e3:.4f}" if self.compute_times else "none"}
        status.values = [KeyValue(key=k, value=str(v)) for k, v in values.items()]
        msg = DiagnosticArray(status=[status])
        msg.header.stamp = self.get_clock().now().to_msg()
        self.pub_diag.publish(msg)


def main(argv=None) -> int:
    """Run the node until shutdown (``ros2 run contact_sensing contact_estimator``); the exit status."""
    return spin_main("contact_estimator", ContactEstimatorNode, argv)


if __name__ == "__main__":
    sys.exit(main())
