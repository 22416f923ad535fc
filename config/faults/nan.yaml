# Fz and Mz read NaN for 0.1 s (a driver reporting a failed conversion as NaN).
description: NaN on Fz and Mz for 0.1 s
seed: 0
faults:
  - class: nan
    onset: 2.0
    duration: 0.1
    axis: [force.z, torque.z]
    value: nan             # nan | inf | -inf
