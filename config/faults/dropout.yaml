# No wrench sample reaches the estimator for 0.5 s.
description: wrench dropout for 0.5 s
seed: 0
faults:
  - class: dropout
    onset: 2.0
    duration: 0.5
