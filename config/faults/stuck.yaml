# The sensor freezes: every axis repeats the reading of the sample before t = 2 s for 2 s.
description: every axis frozen for 2 s
seed: 0
faults:
  - class: stuck
    onset: 2.0
    duration: 2.0          # axis: default every axis
