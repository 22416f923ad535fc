# Tuned gains for the joint_controller node: thesis Fig 2.13: PUMA joints 2-3 draw a 2 mm radius circle at 1 mm/s with tool0 (start on the circle, elbow at 90 deg); PID vs PD + base-sensor torque loop.
# Reproduce: python -m experiments.tuning --experiment puma-circle
# Used by: basesense experiment puma-circle.
# arm_sim: config/puma550.yaml with {'initial_positions': [-3.1416, 0.0, 0.0, 0.0, 0.0]} -- run the sim with the same.
# Procedure (experiments.tuning): shared outer loop Kp = J_eff w^2, Kd = 2 zeta J_eff w,
# zeta = 0.7, w = largest frequency with phase margin >= 30 deg and gain margin >= 2 on the
# frictionless discrete model (T = 8 ms, delay 1 period(s)) at the start
# configuration; joint_2: J_eff = 6.794 kg m^2, w = 25.56 rad/s, PM 30.0 deg, GM 2.31.
# Each integral gain = 75 % of its own instability limit: sweep of 12 trials + 1 verification on the same 25.13 s
# of the test motion, control period 8 ms; joint_2, joint_3 share one dimensionless sweep (Ki = g Kp_j / T, K_int = g / T).
# Unstable if, on any joint under test: a non-finite command; the error the controller sees > 5x the
# motion's amplitude; the command at the effort limit on >= 1 % of samples; or STRUCTURAL OSCILLATION:
# over the second half (12.57 s) its encoder position reverses direction (hysteresis 3 encoder counts:
# joint_2 0.0003037 rad, joint_3 0.0003037 rad) >= max(6, 3x as often as the motion, 0.0796 Hz) = 6 times.
# (If 75 % of the limit is unstable, it becomes the limit and 75 % of it is verified, <= 4 times.)
# Select the controller with controller.<joint>: pid, torque (torque, pd outer).
# Sweep record (value -> verdict); full record in the .sweep.yaml next to this file:
#   pid/ki: 5550 S, 2.22e+04 S, 8.88e+04 U, 4.44e+04 S, 6.279e+04 S, 7.467e+04 S, 8.143e+04 S, 8.504e+04 S, 8.69e+04 S, 8.785e+04 U, 8.737e+04 S, 8.761e+04 U, 6.571e+04 S  -> limit 87608, tuned 65706, verified True
#   torque/k_int: 1.25 S, 5 S, 20 S, 80 U, 40 S, 56.57 S, 67.27 S, 73.36 S, 76.61 S, 78.29 U, 77.44 S, 77.86 S, 58.71 S  -> limit 78.286, tuned 58.714, verified True
joint_controller:
  ros__parameters:
    robot: puma550
    control_period: 0.008
    command_delay: 1
    gravity_feedforward: true
    anti_windup: clamp
    controller: {joint_2: torque, joint_3: torque}
    outer_loop: {joint_2: pd, joint_3: pd}
    gains:
      joint_1: {kp: 2800.95, kd: 153.389}
      joint_2: {kp: 4440.11, kd: 243.155, ki: 65706.0, k_int: 58.7143}
      joint_3: {kp: 761.859, kd: 41.7219, ki: 11274.2, k_int: 58.7143}
      joint_4: {kp: 131.782, kd: 7.21678}
      joint_5: {kp: 117.405, kd: 6.42947}
    trajectory:
      type: circle
      joints: [joint_2, joint_3]
      circle: {start_on_circle: true, radius: 0.002, speed: 0.001, frame: tool0}
