"""trajectory.setpoint.wait: a sender streaming setpoints ahead (the identification node) is followed
the same way whatever the order its messages and the samples arrive in -- the lockstep loop waits
for the stream instead of racing it. The node's own callbacks, driven in-process (no DDS), with the
message orders a loaded machine can produce."""
import numpy as np
import rclpy

from basesense.compose import with_arguments
from basesense_ros import messages as m
from experiments.paths import config_root
from joint_controllers.node import JointControllerNode

T_NS = 8_000_000
LEAD = 3  # samples the sender streams ahead
Q0 = [-3.1416, 0.0, -1.5708, 0.0, 0.0]
NAMES = ["joint_1", "joint_2", "joint_3", "joint_4", "joint_5"]


def _commands(order: str, wait: bool) -> list[list[float]]:
    """Commands for 12 samples; setpoint k + LEAD is 'sent' when sample k is seen by the sender and
    reaches the controller: ``early`` before sample k, ``late`` after sample k, ``lagging`` four
    samples late (the sender starved of CPU)."""
    context = rclpy.Context()
    rclpy.init(context=context, args=[])
    args = ["--ros-args", "--params-file", str(config_root() / "config/controllers/puma550_table2_1.yaml"),
            "-p", "controller.joint_1:=pd", "-p", "trajectory.type:=setpoint",
            "-p", f"trajectory.setpoint.wait:={'true' if wait else 'false'}"]
    node = with_arguments(JointControllerNode, args)(context=context)
    sent = []
    node.pub_cmd.publish = lambda msg: sent.append(list(msg.data))
    try:
        def sample(k):
            q = np.array(Q0) + 1e-4 * k
            node._on_joint_states(m.joint_state(NAMES, m.time_from_ns(k * T_NS), q, np.zeros(5)))

        def setpoint(k):  # desired joint_1 for sample k: a ramp
            node._on_setpoint(m.joint_state(["joint_1"], m.time_from_ns(k * T_NS), [Q0[0] + 0.01 * k]))

        lag = {"early": 0, "late": 0, "lagging": 4}[order]
        for k in range(12):
            if order == "early":
                setpoint(k + LEAD)
            sample(k)
            if order != "early" and k - lag >= 0:
                setpoint(k - lag + LEAD)
        for k in range(12 - lag, 12):  # the lagging sender catches up
            if order == "lagging":
                setpoint(k + LEAD)
        return sent
    finally:
        node.destroy_node()
        rclpy.shutdown(context=context)


def test_waiting_controller_follows_the_stream_the_same_way_in_any_order():
    early = _commands("early", wait=True)
    assert len(early) == 12
    assert _commands("late", wait=True) == early
    assert _commands("lagging", wait=True) == early


def test_without_waiting_a_lagging_stream_changes_the_commands():
    """What the option is for: the same lagging sender, not waited for, moves the arm differently."""
    assert _commands("lagging", wait=False) != _commands("early", wait=False)
