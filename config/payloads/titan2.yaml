# The Titan II payload as estimated from the base wrench at rest (6 poses, 1 s each, sensor noise
# 0.5 N / 0.05 N·m, seed 1; true: 21.41 kg at tool0's origin). Written by
# python -m experiments.payload_estimation --write-payload config/payloads/titan2.yaml
payload:
  mass: 21.410002
  com:
  - 7.4e-05
  - -0.000137
  - -8.5e-05
  frame: tool0
