# The wrench stamp stops advancing for 0.5 s: every sample repeats the stamp of the sample before
# t = 2 s (values current), so each one is a duplicate to its reader.
description: wrench stamp frozen for 0.5 s
seed: 0
faults:
  - class: duplicate_stamp
    onset: 2.0
    duration: 0.5
