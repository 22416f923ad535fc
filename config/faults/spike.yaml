# One-sample spike of +200 N·m on the base sensor's Mz (the joint-1 torque axis of the PUMA) at t = 2 s.
#   basesense fault check config/faults/spike.yaml
description: a one-sample glitch of the sensor's Mz reading
seed: 0
faults:
  - class: spike
    onset: 2.0
    duration: 0.0          # one sample
    axis: torque.z
    size: 200.0            # N·m added
