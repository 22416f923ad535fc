# Tuned gains for the joint_controller node: thesis Table 2.3: Titan II joint 3, 1.5 deg triangular wave at 0.1 Hz; PI, P + base-sensor torque loop (and torque_pd: PD + base-sensor torque loop) -- on the valve-calibrated stand-in (config/titan2_calibrated_valve.yaml).
# Reproduce: python -m experiments.tuning --experiment table2_3_calibrated_valve --candidates pi,torque --out runs/tcalv/titan2_calibrated_valve_table2_3.pi_torque.yaml; python -m experiments.tuning --experiment table2_3_calibrated_valve --candidates torque_pd --out runs/tcalv/titan2_calibrated_valve_table2_3.torque_pd.yaml; then python -m experiments.tuning --experiment table2_3_calibrated_valve --merge runs/tcalv/titan2_calibrated_valve_table2_3.pi_torque.sweep.yaml runs/tcalv/titan2_calibrated_valve_table2_3.torque_pd.sweep.yaml
# Used by: basesense experiment titan-calibrated-triangle-1.5, titan-calibrated-triangle-0.5.
# arm_sim: config/titan2_calibrated_valve.yaml -- run the sim with the same.
# Procedure (experiments.tuning): shared outer loop Kp = J_eff w^2, Kd = 2 zeta J_eff w,
# zeta = 0.7, w = largest frequency with phase margin >= 30 deg and gain margin >= 2 on the
# frictionless discrete model (T = 7 ms, delay 1 period(s)) at the start
# configuration; joint_3: J_eff = 18.93 kg m^2, w = 8.877 rad/s, PM 30.0 deg, GM 3.75.
# Each integral gain = 75 % of its own instability limit: sweep of 12 trials + 1 verification on the same 20 s
# of the test motion, control period 7 ms.
# Unstable if, on any joint under test: a non-finite command; the error the controller sees > 5x the
# motion's amplitude; the command at the effort limit on >= 1 % of samples; or STRUCTURAL OSCILLATION:
# over the second half (10 s) its encoder position reverses direction (hysteresis 3 encoder counts:
# joint_3 0.004555 rad) >= max(6, 3x as often as the motion, 0.1 Hz) = 6 times.
# (If 75 % of the limit is unstable, it becomes the limit and 75 % of it is verified, <= 4 times.)
# Select the controller with controller.<joint>: pi, torque (torque, p outer), torque_pd (torque, pd outer).
# Node sections: joint_controller (torque, pi); joint_controller_torque_pd (torque_pd: its own k_int, selected) -- each complete; run the node with -r __node:=<section> for another one.
# Sweep record (value -> verdict); full record in the .sweep.yaml next to this file:
#   pi/ki: 2132 S, 8526 S, 3.41e+04 S, 1.364e+05 U, 6.821e+04 U, 4.823e+04 S, 5.736e+04 U, 5.26e+04 U, 5.037e+04 S, 5.147e+04 U, 5.092e+04 S, 5.119e+04 U, 3.839e+04 S  -> limit 51192, tuned 38394, verified True
#   torque/k_int: 1.429 S, 5.714 S, 22.86 S, 91.43 S, 365.7 S, 1463 U, 731.4 S, 1034 U, 869.8 S, 948.5 S, 990.5 U, 969.3 U, 727 S  -> limit 969.32, tuned 726.99, verified True
#   torque_pd/k_int: 1.429 S, 5.714 S, 22.86 S, 91.43 S, 365.7 S, 1463 U, 731.4 U, 517.2 S, 615.1 U, 564 S, 589 S, 601.9 U, 451.4 S  -> limit 601.88, tuned 451.41, verified True
joint_controller:
  ros__parameters:
    robot: titan2
    control_period: 0.007
    command_delay: 1
    gravity_feedforward: true
    anti_windup: clamp
    controller: {joint_3: torque}
    outer_loop: {joint_3: p}
    gains:
      joint_1: {kp: 4030.8, kd: 635.697}
      joint_2: {kp: 4058.42, kd: 640.053}
      joint_3: {kp: 1492.08, kd: 235.315, ki: 38393.6, k_int: 726.987}
      joint_4: {kp: 83.5658, kd: 13.1792}
      joint_5: {kp: 25.788, kd: 4.06703}
      joint_6: {kp: 0.866824, kd: 0.136707}
    trajectory:
      type: triangle
      joints: [joint_3]
      amplitude: [0.0261799]
      frequency: [0.1]
joint_controller_torque_pd:
  ros__parameters:
    robot: titan2
    control_period: 0.007
    command_delay: 1
    gravity_feedforward: true
    anti_windup: clamp
    controller: {joint_3: torque}
    outer_loop: {joint_3: pd}
    gains:
      joint_1: {kp: 4030.8, kd: 635.697}
      joint_2: {kp: 4058.42, kd: 640.053}
      joint_3: {kp: 1492.08, kd: 235.315, k_int: 451.407}
      joint_4: {kp: 83.5658, kd: 13.1792}
      joint_5: {kp: 25.788, kd: 4.06703}
      joint_6: {kp: 0.866824, kd: 0.136707}
    trajectory:
      type: triangle
      joints: [joint_3]
      amplitude: [0.0261799]
      frequency: [0.1]
