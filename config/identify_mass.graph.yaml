# Live mass identification (thesis 4.2) on the simulated PUMA 550:
#     basesense launch config/identify_mass.graph.yaml
# arm_sim (lockstep, waits for /arm_sim/start) + joint_controller (Table 2.1 PD gains, following
# joint_setpoint) + identification (drives the thesis' stops, averages the base wrench at each,
# identifies, writes runs/identify_mass/mass.yaml (+ .png plot, .csv samples) and exits; the
# launcher then stops the graph). The identification node calls /arm_sim/start once every link of
# the loop is connected, so no sample is lost at start.
# Noise-free sensor and exact encoders here (the grouped truth is then recovered to about 1e-7 of
# the total mass; 50 stops take about 3 min on a loaded 2-core machine); for the
# thesis' 0.0058 deg encoders drop the encoder_resolution override.
env:
  RCUTILS_COLORIZED_OUTPUT: "0"
nodes:
  - package: arm_sim
    executable: arm_sim
    name: arm_sim
    params_files: [puma550.yaml]
    parameters:
      autostart: false
      encoder_resolution: [0.0, 0.0, 0.0, 0.0, 0.0]
      sensor:
        noise_sigma: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
  - package: joint_controllers
    executable: joint_controller
    name: joint_controller
    params_files: [controllers/puma550_table2_1.yaml]
    parameters:
      controller:
        joint_1: pd                # the file's joint_1 torque loop needs ft_estimator; PD here
      trajectory:
        type: setpoint
        setpoint: {wait: true}     # lockstep: each sample waits for the identification's stream
  - package: identification
    executable: identification
    name: identification
    params_files: [identification.yaml]
    parameters:
      mode: mass
      output: runs/identify_mass/mass.yaml
      start_service: /arm_sim/start
      mass:
        stops: 50
      settle_time: 1.0
