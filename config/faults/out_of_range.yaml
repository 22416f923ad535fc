# An implausible wrench for 5 s: Fz -1e7 N and Mz 1e6 N·m, far outside any sensor's range.
description: Fz -1e7 N and Mz 1e6 N·m for 5 s
seed: 0
faults:
  - class: out_of_range
    name: fz-out-of-range
    onset: 2.0
    duration: 5.0
    axis: force.z
    size: -1.0e+7          # N: the value the axis reads
  - class: out_of_range
    name: mz-out-of-range
    onset: 2.0
    duration: 5.0
    axis: torque.z
    size: 1.0e+6           # N·m
