# Tuned gains for the joint_controller node: thesis Fig 2.8: PUMA joint 1 tracks a 5 N·m triangular torque wave at 0.25 Hz (below the 6.8 N·m static friction), the arm otherwise free; feed-forward alone vs the base-sensor torque loop.
# Reproduce: python -m experiments.tuning --experiment puma-torque-tracking
# Used by: basesense experiment puma-torque-tracking.
# arm_sim: config/puma550.yaml with {'initial_positions': [-4.0, 0.0, -1.5708, 0.0, 0.0]} -- run the sim with the same.
# Procedure (experiments.tuning): shared outer loop Kp = J_eff w^2, Kd = 2 zeta J_eff w,
# zeta = 0.7, w = largest frequency with phase margin >= 30 deg and gain margin >= 2 on the
# frictionless discrete model (T = 8 ms, delay 1 period(s)) at the start
# configuration; joint_1: J_eff = 5.348 kg m^2, w = 25.56 rad/s, PM 30.0 deg, GM 2.31.
# Each integral gain = 75 % of its own instability limit: sweep of 12 trials + 1 verification on the same 8 s
# of the test motion, control period 8 ms.
# Unstable if, on any joint under test: a non-finite command; the error the controller sees > 5x the
# motion's amplitude; the command at the effort limit on >= 1 % of samples; or STRUCTURAL OSCILLATION:
# over the second half (4 s) its base-sensor torque reverses direction (hysteresis 3 encoder counts:
# joint_1 1.061 N·m) >= max(6, 3x as often as the motion, 0.25 Hz) = 6 times.
# (If 75 % of the limit is unstable, it becomes the limit and 75 % of it is verified, <= 4 times.)
# Select the controller with controller.<joint>: feedforward (torque_tracking, k_int = 0), torque (torque_tracking).
# Sweep record (value -> verdict); full record in the .sweep.yaml next to this file:
#   torque/k_int: 1.25 S, 5 S, 20 S, 80 S, 320 U, 160 U, 113.1 S, 134.5 S, 146.7 U, 140.5 U, 137.5 U, 136 U, 102 S  -> limit 136.01, tuned 102.01, verified True
joint_controller:
  ros__parameters:
    robot: puma550
    control_period: 0.008
    command_delay: 1
    gravity_feedforward: true
    anti_windup: clamp
    controller: {joint_1: torque_tracking}
    outer_loop: {joint_1: pd}
    gains:
      joint_1: {kp: 3495.17, kd: 191.407, k_int: 102.006}
      joint_2: {kp: 4928.13, kd: 269.881}
      joint_3: {kp: 761.859, kd: 41.7219}
      joint_4: {kp: 131.782, kd: 7.21678}
      joint_5: {kp: 117.405, kd: 6.42947}
    trajectory:
      type: torque_triangle
      joints: [joint_1]
      amplitude: [5.0]
      frequency: [0.25]
      offset: [0.0]
