# The wrench samples carry stamps 0.1 s old for 1 s (a driver whose clock lags); values are current.
description: wrench stamps 0.1 s late for 1 s
seed: 0
faults:
  - class: stale_stamp
    onset: 2.0
    duration: 1.0
    size: 0.1              # s the stamps lag
