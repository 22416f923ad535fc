# Tuned gains for the joint_controller node: thesis Table 2.1: PUMA joint 1, 0.10 deg triangular wave at 0.08 deg/s; PD, PID, PD + base-sensor torque loop.
# Reproduce: python -m experiments.tuning --experiment table2_1
# Used by: basesense experiment puma-fine-triangle.
# Procedure (experiments.tuning): shared outer loop Kp = J_eff w^2, Kd = 2 zeta J_eff w,
# zeta = 0.7, w = largest frequency with phase margin >= 30 deg and gain margin >= 2 on the
# frictionless discrete model (T = 8 ms, delay 1 period(s)) at the start
# configuration; joint_1: J_eff = 5.348 kg m^2, w = 25.56 rad/s, PM 30.0 deg, GM 2.31.
# Each integral gain = 75 % of its own instability limit: sweep of 12 trials + 1 verification on the same 10 s
# of the test motion, control period 8 ms.
# Unstable if, on any joint under test: a non-finite command; the error the controller sees > 5x the
# motion's amplitude; the command at the effort limit on >= 1 % of samples; or STRUCTURAL OSCILLATION:
# over the second half (5 s) its encoder position reverses direction (hysteresis 3 encoder counts:
# joint_1 0.0003037 rad) >= max(6, 3x as often as the motion, 0.2 Hz) = 6 times.
# (If 75 % of the limit is unstable, it becomes the limit and 75 % of it is verified, <= 4 times.)
# Select the controller with controller.<joint>: pd, pid, torque (torque, pd outer).
# Sweep record (value -> verdict); full record in the .sweep.yaml next to this file:
#   pid/ki: 4369 S, 1.748e+04 S, 6.99e+04 S, 2.796e+05 U, 1.398e+05 U, 9.886e+04 S, 1.176e+05 U, 1.078e+05 U, 1.032e+05 U, 1.01e+05 U, 9.993e+04 U, 9.939e+04 S, 7.495e+04 S  -> limit 99935, tuned 74951, verified True
#   torque/k_int: 1.25 S, 5 S, 20 S, 80 S, 320 U, 160 S, 226.3 U, 190.3 S, 207.5 U, 198.7 S, 203 S, 205.3 S, 155.6 S  -> limit 207.49, tuned 155.62, verified True
joint_controller:
  ros__parameters:
    robot: puma550
    control_period: 0.008
    command_delay: 1
    gravity_feedforward: true
    anti_windup: clamp
    controller: {joint_1: torque}
    outer_loop: {joint_1: pd}
    gains:
      joint_1: {kp: 3495.17, kd: 191.407, ki: 74951.0, k_int: 155.621}
      joint_2: {kp: 4928.13, kd: 269.881}
      joint_3: {kp: 761.859, kd: 41.7219}
      joint_4: {kp: 131.782, kd: 7.21678}
      joint_5: {kp: 117.405, kd: 6.42947}
    trajectory:
      type: triangle
      joints: [joint_1]
      amplitude: [0.00174533]
      speed: [0.00139626]
