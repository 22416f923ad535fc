# ft_estimator for the PUMA 550 of the thesis (ch. 2.2-2.3), next to arm_sim with config/puma550.yaml:
#   ros2_ws/install/ft_estimator/lib/ft_estimator/ft_estimator --ros-args --params-file config/ft_estimator.yaml
# Every value here is the node's default; per-joint arrays are in URDF joint order.
ft_estimator:
  ros__parameters:
    robot: puma550              # or a path to a URDF; robot_description (URDF XML) takes precedence
    sensor_frame: base_ft_sensor
    mode: static                # static | tare | dynamic (changeable live)
    remove_gravity: false       # true: subtract g(q) (eq 2.6); in tare mode: the thesis' A(q)(W - W_tare)
    joints: [all]               # or e.g. [joint_1, joint_2, joint_3]
    filter:                     # velocity/acceleration from joint positions (dynamic mode)
      method: svf               # svf (2nd-order state-variable filter) | savgol (causal Savitzky-Golay)
      cutoff: 10.0              # Hz (svf)
      damping: 1.0              # (svf)
      window: 15                # samples (savgol)
      order: 2                  # (savgol)
      max_gap: 0.1              # s: longer gaps restart the filter at rest
    use_measured_velocity: false
    stamp_tolerance: 0.001      # s, below half the 8 ms sample period
    parameters_file: ""         # identified parameters (identification package), empty: URDF values
    plausibility:               # checks of each wrench (README, ft_estimator.plausibility); all live
      enabled: true             # an implausible sample: estimate with NaN efforts, ERROR diagnostics
      range:
        force: [0.0, 0.0, 0.0]  # N, the sensor's rated range on Fx Fy Fz; 0 = factor x the static load
        moment: [0.0, 0.0, 0.0] # N·m, on Mx My Mz; 0 = factor x the static load at the arm's reach
        factor: 4.0
      rate:
        force: [0.0, 0.0, 0.0]  # N/s; 0 = the arm's torque envelope crossed in slew_time
        moment: [0.0, 0.0, 0.0] # N·m/s
        slew_time: 0.025        # s, the actuators' shortest zero-to-full-effort time
      # payload_mass: <kg>      # payload allowance; default the arm's moving mass
      effort_margin: 0.25       # above the URDF effort limits
      accuracy: 0.02            # sensor error, fraction of the rated range
      model_check: true
      torque_check: true
      window: 1.0               # s of plausible samples before diagnostics return to OK
