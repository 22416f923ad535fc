# ft_estimator for the Schilling Titan II (thesis ch. 2.5), next to arm_sim with config/titan2.yaml
# (7 ms sample period, resolvers at 0.087 deg). The thesis' Titan II experiments use the fine-motion
# tare form (eqs 2.22-2.25) with gravity removed at the tare.
ft_estimator:
  ros__parameters:
    robot: titan2
    sensor_frame: base_ft_sensor
    mode: tare
    remove_gravity: true
    joints: [all]
    filter:
      method: svf
      cutoff: 5.0               # coarser encoders (1.5e-3 rad): a lower cut-off
      damping: 1.0
      window: 15
      order: 2
      max_gap: 0.1
    use_measured_velocity: false
    stamp_tolerance: 0.001
    parameters_file: ""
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
