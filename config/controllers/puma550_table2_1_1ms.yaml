# Tuned gains for the joint_controller node: thesis Table 2.1: PUMA joint 1, 0.10 deg triangular wave at 0.08 deg/s; PD, PID, PD + base-sensor torque loop.
# Reproduce: python -m experiments.tuning --experiment table2_1 --period 0.001 --design-period 0.008 --out config/controllers/puma550_table2_1_1ms.yaml
# Used by: basesense experiment puma-fine-triangle.
# arm_sim: config/puma550.yaml with {'control_period': 0.001} -- run the sim with the same.
# Procedure (experiments.tuning): shared outer loop Kp = J_eff w^2, Kd = 2 zeta J_eff w,
# zeta = 0.7, w = largest frequency with phase margin >= 30 deg and gain margin >= 2 on the
# frictionless discrete model (T = 8 ms, delay 1 period(s)) at the start
# configuration; joint_1: J_eff = 5.348 kg m^2, w = 25.56 rad/s, PM 30.0 deg, GM 2.31.
# Each integral gain = 75 % of its own instability limit: sweep of 12 trials + 1 verification on the same 10 s
# of the test motion, control period 1 ms.
# Unstable if, on any joint under test: a non-finite command; the error the controller sees > 5x the
# motion's amplitude; the command at the effort limit on >= 1 % of samples; or STRUCTURAL OSCILLATION:
# over the second half (5 s) its encoder position reverses direction (hysteresis 3 encoder counts:
# joint_1 0.0003037 rad) >= max(6, 3x as often as the motion, 0.2 Hz) = 6 times.
# (If 75 % of the limit is unstable, it becomes the limit and 75 % of it is verified, <= 4 times.)
# Select the controller with controller.<joint>: pd, pid, torque (torque, pd outer).
# Sweep record (value -> verdict); full record in the .sweep.yaml next to this file:
#   pid/ki: 3.495e+04 S, 1.398e+05 U, 6.99e+04 S, 9.886e+04 S, 1.176e+05 U, 1.078e+05 S, 1.126e+05 S, 1.15e+05 S, 1.163e+05 U, 1.157e+05 U, 1.154e+05 S, 1.155e+05 S, 8.675e+04 S  -> limit 1.1567e+05, tuned 86751, verified True
#   torque/k_int: 10 S, 40 S, 160 S, 640 S, 2560 U, 1280 U, 905.1 S, 1076 S, 1174 S, 1226 S, 1253 S, 1266 S, 960 S  -> limit 1280, tuned 960, verified True
joint_controller:
  ros__parameters:
    robot: puma550
    control_period: 0.001
    command_delay: 1
    gravity_feedforward: true
    anti_windup: clamp
    controller: {joint_1: torque}
    outer_loop: {joint_1: pd}
    gains:
      joint_1: {kp: 3495.17, kd: 191.407, ki: 86751.3, k_int: 960.0}
      joint_2: {kp: 4928.13, kd: 269.881}
      joint_3: {kp: 761.859, kd: 41.7219}
      joint_4: {kp: 131.782, kd: 7.21678}
      joint_5: {kp: 117.405, kd: 6.42947}
    trajectory:
      type: triangle
      joints: [joint_1]
      amplitude: [0.00174533]
      speed: [0.00139626]
