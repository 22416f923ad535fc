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
