# A slow drift of the sensor's Mz: 5 N·m/s for 4 s (20 N·m at its end), then back to the true reading.
description: Mz drifting at 5 N·m/s for 4 s
seed: 0
faults:
  - class: drift
    onset: 2.0
    duration: 4.0
    axis: torque.z
    size: 5.0              # N·m per s
