"""The QoS of the lockstep loop's topics (joint_states, base_wrench, estimated_joint_torque,
effort_command, controller_state, sim/*): reliable, keep the last 1000 samples.

Reliable delivery resends a sample a reader missed only while the writer still holds it. With 100
samples (0.8 s at 8 ms, less when the loop runs faster than real time) a recorder starved of CPU for
a moment on a loaded machine loses samples of a long run; 1000 samples give it 8 control seconds to
catch up. The loop itself never falls behind by more than one sample (each node answers each
sample), so the depth costs it nothing. The stamp join holds as many messages per stream
(:data:`basesense_ros.stamp_join.CAPACITY`).
"""
from rclpy.qos import QoSProfile, ReliabilityPolicy

LOOP_DEPTH = 1000


def loop_qos() -> QoSProfile:
    """Reliable, depth :data:`LOOP_DEPTH`: the QoS of every topic of the lockstep loop."""
    return QoSProfile(depth=LOOP_DEPTH, reliability=ReliabilityPolicy.RELIABLE)
