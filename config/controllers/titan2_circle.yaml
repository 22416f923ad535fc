# Tuned gains for the joint_controller node: thesis Table 2.5: Titan II joints 2-3 draw a 15 mm radius circle at 0.166 rev/min with tool0 (start on the circle, elbow at 90 deg); PI vs P + base-sensor torque loop (and torque_pd: PD + base-sensor torque loop).
# Reproduce: python -m experiments.tuning --experiment titan-circle --candidates pi,torque --out /tmp/t5/titan2_circle.pi_torque.yaml; python -m experiments.tuning --experiment titan-circle --candidates torque_pd --out /tmp/t5/titan2_circle.torque_pd.yaml; then python -m experiments.tuning --merge /tmp/t5/titan2_circle.pi_torque.sweep.yaml /tmp/t5/titan2_circle.torque_pd.sweep.yaml
# Used by: basesense experiment titan-circle.
# arm_sim: config/titan2.yaml with {'initial_positions': [0.0, -0.3, 0.0, 0.0, 0.0, 0.0]} -- run the sim with the same.
# Procedure (experiments.tuning): shared outer loop Kp = J_eff w^2, Kd = 2 zeta J_eff w,
# zeta = 0.7, w = largest frequency with phase margin >= 30 deg and gain margin >= 2 on the
# frictionless discrete model (T = 7 ms, delay 1 period(s)) at the start
# configuration; joint_2: J_eff = 29.67 kg m^2, w = 8.877 rad/s, PM 30.0 deg, GM 3.75.
# Each integral gain = 75 % of its own instability limit: sweep of 12 trials + 1 verification on the same 120 s
# of the test motion, control period 7 ms; joint_2, joint_3 share one dimensionless sweep (Ki = g Kp_j / T, K_int = g / T).
# Unstable if, on any joint under test: a non-finite command; the error the controller sees > 5x the
# motion's amplitude; the command at the effort limit on >= 1 % of samples; or STRUCTURAL OSCILLATION:
# over the second half (60 s) its encoder position reverses direction (hysteresis 3 encoder counts:
# joint_2 0.004555 rad, joint_3 0.004555 rad) >= max(6, 3x as often as the motion, 0.00277 Hz) = 6 times.
# (If 75 % of the limit is unstable, it becomes the limit and 75 % of it is verified, <= 4 times.)
# Select the controller with controller.<joint>: pi, torque (torque, p outer), torque_pd (torque, pd outer).
# Node sections: joint_controller (torque, pi); joint_controller_torque_pd (torque_pd: its own k_int, selected) -- each complete; run the node with -r __node:=<section> for another one.
# Sweep record (value -> verdict); full record in the .sweep.yaml next to this file:
#   pi/ki: 3340 U, 835 S, 1670 S, 2362 U, 1986 U, 1821 U, 1744 U, 1707 U, 1688 U, 1679 U, 1675 U, 1672 U, 1254 U, 940.7 S  -> limit 1254.2, tuned 940.67, verified True
#   torque/k_int: 1.429 U, 0.3571 S, 0.7143 U, 0.5051 S, 0.6006 S, 0.655 S, 0.684 U, 0.6693 S, 0.6766 S, 0.6803 S, 0.6822 S, 0.6831 U, 0.5123 S  -> limit 0.68308, tuned 0.51231, verified True
#   torque_pd/k_int: 1.429 S, 5.714 U, 2.857 S, 4.041 U, 3.398 U, 3.116 U, 2.984 S, 3.049 U, 3.016 U, 3 U, 2.992 S, 2.996 U, 2.247 S  -> limit 2.9958, tuned 2.2468, verified True
joint_controller:
  ros__parameters:
    robot: titan2
    control_period: 0.007
    command_delay: 1
    gravity_feedforward: true
    anti_windup: clamp
    controller: {joint_2: torque, joint_3: torque}
    outer_loop: {joint_2: p, joint_3: p}
    gains:
      joint_1: {kp: 1430.95, kd: 225.675}
      joint_2: {kp: 2338.06, kd: 368.735, ki: 940.67, k_int: 0.512308}
      joint_3: {kp: 1492.08, kd: 235.315, ki: 600.307, k_int: 0.512308}
      joint_4: {kp: 83.5658, kd: 13.1792}
      joint_5: {kp: 25.788, kd: 4.06703}
      joint_6: {kp: 0.866824, kd: 0.136707}
    trajectory:
      type: circle
      joints: [joint_2, joint_3]
      circle: {start_on_circle: true, radius: 0.015, speed: 0.000260752, frame: tool0}
joint_controller_torque_pd:
  ros__parameters:
    robot: titan2
    control_period: 0.007
    command_delay: 1
    gravity_feedforward: true
    anti_windup: clamp
    controller: {joint_2: torque, joint_3: torque}
    outer_loop: {joint_2: pd, joint_3: pd}
    gains:
      joint_1: {kp: 1430.95, kd: 225.675}
      joint_2: {kp: 2338.06, kd: 368.735, k_int: 2.24684}
      joint_3: {kp: 1492.08, kd: 235.315, k_int: 2.24684}
      joint_4: {kp: 83.5658, kd: 13.1792}
      joint_5: {kp: 25.788, kd: 4.06703}
      joint_6: {kp: 0.866824, kd: 0.136707}
    trajectory:
      type: circle
      joints: [joint_2, joint_3]
      circle: {start_on_circle: true, radius: 0.015, speed: 0.000260752, frame: tool0}
