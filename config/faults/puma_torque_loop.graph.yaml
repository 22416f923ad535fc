# The PUMA base-sensor torque loop (puma-fine-triangle's torque controller: joint 1, 0.10 deg triangle)
# with the fault injector between the simulated sensor and the estimator:
#     basesense launch config/faults/puma_torque_loop.graph.yaml
# arm_sim's base_wrench is remapped to base_wrench_raw, which fault_injector relays to base_wrench
# (ft_estimator reads it) with the faults of scenario_file; the faults are on /fault_injector/faults.
# Pick another scenario with  -p scenario_file:=...  or by editing the line below (the path is relative
# to the folder you launch from). arm_sim starts (lockstep) once the controller publishes and both
# joint_states readers have matched.
env:
  RCUTILS_COLORIZED_OUTPUT: "0"
nodes:
  - package: arm_sim
    executable: arm_sim
    name: arm_sim
    params_files: [../puma550.yaml]
    parameters:
      autostart_subscribers: 2
    remappings:
      base_wrench: base_wrench_raw
  - package: fault_injection
    executable: fault_injector
    name: fault_injector
    parameters:
      scenario_file: config/faults/offset_mz.yaml
  - package: ft_estimator
    executable: ft_estimator
    name: ft_estimator
    params_files: [../ft_estimator.yaml]
    parameters:
      mode: tare
      remove_gravity: true
  - package: joint_controllers
    executable: joint_controller
    name: joint_controller
    params_files: [../controllers/puma550_table2_1.yaml]
