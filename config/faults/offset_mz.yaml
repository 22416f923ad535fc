# A +50 N·m step in the sensor's Mz zero for 1 s (the offset that left the PUMA torque loop in a
# bang-bang limit cycle at its effort limit when nothing checked the input).
description: +50 N·m offset on Mz for 1 s
seed: 0
faults:
  - class: offset
    onset: 2.0
    duration: 1.0
    axis: torque.z
    size: 50.0             # N·m added
