# arm_sim for the Schilling Titan II, CALIBRATED on the thesis' PI baselines only (issue 16; the
# stand-in of config/titan2.yaml with its unpublished friction and valve values fitted):
# Reproduce: python -m experiments.titan_calibration --valve --write --cache runs/titan_calibration_valve.json
# Fitted (experiments.titan_calibration, a documented grid, least squares on relative residuals):
#   friction scale 1 x config/titan2.yaml's joint 2-3 friction levels and valve
#   dead bands (F(0) joint 3 = 95 N·m, dead band 15 N·m), valve time constant 30 ms,
#   valve preloaded (the arm starts held by its controller), encoders 0.087 deg (thesis ch. 2.5.1).
#   valve pressure-flow damping B_v 1500 N·m·s/rad on joints 2-3 (valve.flow_pressure_damping, arm_sim.hydraulics:
#   T dtau/dt = u_db - B_v qdot - tau).
# PI tuned inside the fit by experiments.tuning (Kp 1492.1, Ki 38394):
#   rms_1.5  thesis 0.3671  calibrated 0.3125 (-14.9 %)
#   max_1.5  thesis 0.786   calibrated 0.7239 (-7.9 %)
#   rms_0.5  thesis 0.1863  calibrated 0.1815 (-2.6 %)
#   max_0.5  thesis 0.448   calibrated 0.3709 (-17.2 %)
#   t_track  thesis 6       calibrated 0.854 (-85.8 %)
# The base-sensor rows of Tables 2.3-2.5 are not used in the fit (they are the prediction).
arm_sim:
  ros__parameters:
    robot: titan2
    mode: lockstep
    physics_rate: 1000.0
    control_period: 0.007
    command_delay: 1
    actuator: hydraulic
    encoder_resolution: [0.0015184364, 0.0015184364, 0.0015184364, 0.0015184364, 0.0015184364,
      0.0015184364]
    initial_positions: [0.0, -0.3, -1.2, 0.0, 0.0, 0.0]
    valve:
      dead_band: [10.0, 25.0, 15.0, 5.6, 4.4, 1.9]
      time_constant: [0.03, 0.03, 0.03, 0.03, 0.03, 0.03]
      preload: true
      flow_pressure_damping: [0.0, 1500.0, 1500.0, 0.0, 0.0, 0.0]
    friction:
      joint_1:
        model: lorentzian
        values: [36.0, 90.0, 15.0, 0.005, 6.0, 0.05]
      joint_2:
        model: lorentzian
        values: [60.0, 150.0, 25.0, 0.005, 10.0, 0.05]
      joint_3:
        model: lorentzian
        values: [60.0, 150.0, 25.0, 0.005, 10.0, 0.05]
      joint_4:
        model: coulomb_viscous
        values: [8.0, 10.0, 12.0]
      joint_5:
        model: coulomb_viscous
        values: [6.0, 8.0, 9.0]
      joint_6:
        model: coulomb_viscous
        values: [3.0, 4.0, 4.5]
    sensor:
      frame: base_ft_sensor
      noise_sigma: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
      bandwidth: 0.0
    seed: 1
    payload: {mass: 21.41, attached: false}
