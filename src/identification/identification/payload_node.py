"""payload_estimator node: the payload held by the arm, estimated from the base wrench at rest, and its
acceptance into the estimator's and the controller's model.

A thin node over :class:`identification.payload.RestPayload`: it joins ``joint_states`` and
``base_wrench`` by stamp (sensor_msgs/JointState, geometry_msgs/WrenchStamped); ``~/capture_reference``
(std_srvs/Trigger, the arm unloaded and at rest) takes the reference; from then on every rest window of
the loaded arm is averaged into a stop and the estimate (mass, COM in ``frame``) is published on
``payload`` (geometry_msgs/InertiaStamped: ``m`` kg, ``com`` m, header.frame_id = ``frame``; the
inertia fields stay 0, at rest it is not observable; stamped with the sample) at most every
``publish_period`` s of sample time, and in ``diagnostics``.

``~/accept_payload`` (std_srvs/Trigger) sets the latest estimate as ``payload.mass``, ``payload.com``,
``payload.frame`` (the parameters of :mod:`basesense_ros.payload`) on every node of ``accept.nodes``
(default ft_estimator and joint_controller: the gravity feed-forward and the estimator's gravity
removal) with their standard ``set_parameters`` service (rcl_interfaces/SetParameters), and answers
success only when every node accepted them (else the reasons). In ``tare`` mode the estimator's tare
already holds the load's weight; re-tare (``/ft_estimator/tare``) with the arm at rest if the load was
taken up after the tare.

Parameters: ``robot``, ``frame`` (tool0), ``rest.time`` (s), ``rest.tolerance`` (rad), ``com_prior`` (m, the
COM components a single pose cannot see), ``sigma`` (sensor noise, the fit's weights), ``publish_period``
(s), ``accept.nodes``, ``accept.timeout`` (s).
"""
from __future__ import annotations

import sys

import numpy as np
import rclpy
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import InertiaStamped, WrenchStamped
from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue
from rcl_interfaces.srv import SetParameters
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from sensor_msgs.msg import JointState
from std_srvs.srv import Trigger

from basesense_ros import messages as m
from basesense_ros.param_spec import Param
from basesense_ros.robot import load_model, robot_description_params
from basesense_ros.params import ParamSet
from basesense_ros.qos import loop_qos
from basesense_ros.spin import main as spin_main
from basesense_ros.stamp_join import StampJoin
from identification.payload import DEFAULT_SIGMA, PayloadError, RestPayload

JOINT_STATES, WRENCH = "joint_states", "base_wrench"
NS = 1_000_000_000


def params() -> list[Param]:
    """The node's parameters."""
    return [
        *robot_description_params(),
        Param("frame", "tool0", "frame of the estimated COM (fixed to the last link)", read_only=True),
        Param("rest.time", 0.5, "a rest window: this long with every joint within rest.tolerance", 0.01, 60.0,
              unit="s", read_only=True),
        Param("rest.tolerance", 2e-3, "joint motion allowed in a rest window; a stop further than this from the "
              "last one is a new stop", 1e-6, 1.0, unit="rad", read_only=True),
        Param("com_prior", [0.0, 0.0, 0.0], "COM in frame for the components the stops cannot see (along "
              "gravity, one orientation of the last link)", -10.0, 10.0, length=3, unit="m", read_only=True),
        Param("sigma", list(DEFAULT_SIGMA), "sensor noise (fx..mz), the weights of the fit", 1e-9, 1e6, length=6,
              read_only=True),
        Param("publish_period", 0.5, "sample time between two payload messages", 0.0, 1e6, unit="s"),
        Param("accept.nodes", ["ft_estimator", "joint_controller"], "nodes whose payload.* parameters "
              "~/accept_payload sets"),
        Param("accept.timeout", 5.0, "wait per node for its set_parameters answer", 0.1, 60.0, unit="s"),
    ]


def _value(v) -> ParameterValue:
    if isinstance(v, str):
        return ParameterValue(type=ParameterType.PARAMETER_STRING, string_value=v)
    if isinstance(v, list):
        return ParameterValue(type=ParameterType.PARAMETER_DOUBLE_ARRAY, double_array_value=[float(x) for x in v])
    return ParameterValue(type=ParameterType.PARAMETER_DOUBLE, double_value=float(v))


class PayloadNode(Node):
    """The ``payload_estimator`` node (see the module docstring)."""

    def __init__(self):
        super().__init__("payload_estimator")
        self.params = ParamSet(self, params())
        model = load_model(self.params.values)
        self.names = model.joint_names
        try:
            self.rest = RestPayload(model, self.params["frame"], self.params["rest.time"],
                                    self.params["rest.tolerance"], self.params["com_prior"], self.params["sigma"])
        except PayloadError as err:
            raise ValueError(str(err)) from None
        self.join = StampJoin((WRENCH, JOINT_STATES), int(0.001 * NS))
        self.latest = None  # (estimate, stamp ns)
        self.last_published: int | None = None
        self.error = ""
        self.accepted = "none"
        qos = loop_qos()
        self.pub = self.create_publisher(InertiaStamped, "payload", 10)
        self.pub_diag = self.create_publisher(DiagnosticArray, "diagnostics", 10)
        self.create_subscription(JointState, "joint_states", self._on_joint_states, qos)
        self.create_subscription(WrenchStamped, "base_wrench", self._on_wrench, qos)
        self.create_service(Trigger, "~/capture_reference", self._srv_reference)
        self.create_service(Trigger, "~/accept_payload", self._srv_accept)
        self.create_timer(1.0, self._publish_diagnostics)
        # the set_parameters calls of ~/accept_payload run on a node of their own, spun inside the
        # service callback (this node's executor is busy running that callback)
        self.caller = rclpy.create_node("payload_estimator_accept", context=self.context)
        self.caller_executor = SingleThreadedExecutor(context=self.context)
        self.caller_executor.add_node(self.caller)
        self.get_logger().info(f"payload_estimator: {self.params['robot']}, COM in {self.params['frame']}, "
                               f"accepts into {list(self.params['accept.nodes'])}")

    # ------------------------------------------------------------------ input
    def _on_joint_states(self, msg: JointState) -> None:
        try:
            q = m.select(msg, "position", self.names)
            if not np.all(np.isfinite(q)):
                raise ValueError("non-finite positions")
        except ValueError as err:
            self.get_logger().warn(f"dropped joint_states: {err}", throttle_duration_sec=2.0)
            return
        self._offer(JOINT_STATES, m.stamp_ns(msg.header.stamp), q)

    def _on_wrench(self, msg: WrenchStamped) -> None:
        w = m.wrench_array(msg)
        if not np.all(np.isfinite(w)):
            self.get_logger().warn("dropped base_wrench: non-finite values", throttle_duration_sec=2.0)
            return
        self._offer(WRENCH, m.stamp_ns(msg.header.stamp), w)

    def _offer(self, topic: str, stamp: int, value) -> None:
        res = self.join.offer(topic, stamp, value)
        if res.restarted:
            self.rest.reset()
            self.latest = self.last_published = None
            self.get_logger().warn("the sample time went back: reference and stops dropped")
        for sample in res.joined:
            if JOINT_STATES not in sample.values:
                continue
            if self.rest.add(sample.stamp / NS, sample.values[JOINT_STATES], sample.values[WRENCH]) \
                    and self.rest.reference is not None:
                self._update(sample.stamp)

    def _update(self, stamp: int) -> None:
        try:
            est = self.rest.estimate()
        except PayloadError as err:
            self.error = str(err)
            return
        if est is None:
            return
        self.error = ""
        self.latest = (est, stamp)
        period = int(self.params["publish_period"] * NS)
        if self.last_published is None or stamp - self.last_published >= period:
            self.last_published = stamp
            msg = InertiaStamped()
            msg.header.stamp = m.time_from_ns(stamp)
            msg.header.frame_id = est.frame
            msg.inertia.m = float(est.mass)
            msg.inertia.com.x, msg.inertia.com.y, msg.inertia.com.z = (float(x) for x in est.com)
            self.pub.publish(msg)

    # ------------------------------------------------------------------ services
    def _srv_reference(self, request, response):
        rest = self.rest.capture_reference()
        response.success = rest is not None
        response.message = ("reference taken: the arm at rest, unloaded" if rest is not None else
                            f"not at rest: no {self.params['rest.time']} s window within "
                            f"{self.params['rest.tolerance']} rad yet")
        self.latest = self.last_published = None
        self.get_logger().info(response.message)
        return response

    def _srv_accept(self, request, response):
        if self.latest is None:
            response.success = False
            response.message = ("no payload estimate yet: ~/capture_reference unloaded at rest, then load the arm "
                                "and hold it at rest" + (f" ({self.error})" if self.error else ""))
            return response
        est, _ = self.latest
        values = {"payload.mass": float(est.mass), "payload.com": [float(x) for x in est.com],
                  "payload.frame": est.frame}
        request_params = [Parameter(name=k, value=_value(v)) for k, v in values.items()]
        problems = []
        for name in self.params["accept.nodes"]:
            service = f"/{name.lstrip('/')}/set_parameters"
            client = self.caller.create_client(SetParameters, service)
            try:
                if not client.wait_for_service(timeout_sec=self.params["accept.timeout"]):
                    problems.append(f"{service}: no such service")
                    continue
                future = client.call_async(SetParameters.Request(parameters=request_params))
                self.caller_executor.spin_until_future_complete(future, timeout_sec=self.params["accept.timeout"])
                if not future.done():
                    problems.append(f"{service}: no answer within {self.params['accept.timeout']} s")
                    continue
                refused = [r.reason for r in future.result().results if not r.successful]
                if refused:
                    problems.append(f"{name} refused: {'; '.join(refused)}")
            finally:
                self.caller.destroy_client(client)
        response.success = not problems
        text = f"{est.mass:.4f} kg at {np.round(est.com, 4).tolist()} m in {est.frame}"
        response.message = (f"accepted {text} by {list(self.params['accept.nodes'])}" if not problems
                            else f"payload {text} not accepted: " + " | ".join(problems))
        if not problems:
            self.accepted = text
        (self.get_logger().info if not problems else self.get_logger().error)(response.message)
        return response

    def _publish_diagnostics(self) -> None:
        status = DiagnosticStatus(name="payload_estimator", hardware_id=self.params["robot"])
        est = self.latest[0] if self.latest else None
        if self.error:
            status.level, status.message = DiagnosticStatus.WARN, self.error
        elif self.rest.reference is None:
            status.level, status.message = DiagnosticStatus.OK, "no reference: ~/capture_reference unloaded at rest"
        else:
            status.level = DiagnosticStatus.OK
            status.message = "no stop of the loaded arm yet" if est is None else f"{est.mass:.4f} kg"
        status.values = [KeyValue(key="stops", value=str(len(self.rest.stops))),
                         KeyValue(key="mass", value="none" if est is None else f"{est.mass:.6f}"),
                         KeyValue(key="com", value="none" if est is None else str(np.round(est.com, 6).tolist())),
                         KeyValue(key="com_observed", value="none" if est is None else str(est.observed)),
                         KeyValue(key="accepted", value=self.accepted)]
        msg = DiagnosticArray(status=[status])
        msg.header.stamp = self.get_clock().now().to_msg()
        self.pub_diag.publish(msg)


def main(argv=None) -> int:
    return spin_main("payload_estimator", PayloadNode, argv)


if __name__ == "__main__":
    sys.exit(main())
