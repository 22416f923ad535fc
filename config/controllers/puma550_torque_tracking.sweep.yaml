# Sweep record of puma550_torque_tracking.yaml (not a params file).
experiment: puma-torque-tracking
description: 'thesis Fig 2.8: PUMA joint 1 tracks a 5 N·m triangular torque wave at
  0.25 Hz (below the 6.8 N·m static friction), the arm otherwise free; feed-forward
  alone vs the base-sensor torque loop'
robot: puma550
joints: [joint_1]
command: python -m experiments.tuning --experiment puma-torque-tracking
used_by: [puma-torque-tracking]
sim_overrides:
  initial_positions: [-4.0, 0.0, -1.5708, 0.0, 0.0]
control_period: 0.008
design_period: 0.008
command_delay: 1
budget_per_controller: 13
test_duration: 8.0
criterion:
  output: base-sensor torque
  motion_frequency_hz: 0.25
  amplitude: {joint_1: 5.0}
  divergence_bound: {joint_1: 25.0}
  reversal_hysteresis: {joint_1: 1.06145}
  oscillation: '>= max(6, 3 x the motion''s own) reversals over the second half'
  oscillation_threshold_reversals: 6
  saturation_fraction: 0.01
outer_loop:
  joint_1: {kp: 3495.17, kd: 191.407, omega: 25.5646, inertia: 5.34798, phase_margin_deg: 30.0,
    gain_margin: 2.30637, crossover: 41.1318}
  joint_2: {kp: 4928.13, kd: 269.881, omega: 25.5646, inertia: 7.54058, phase_margin_deg: 30.0,
    gain_margin: 2.30637, crossover: 41.1318}
  joint_3: {kp: 761.859, kd: 41.7219, omega: 25.5646, inertia: 1.16573, phase_margin_deg: 30.0,
    gain_margin: 2.30637, crossover: 41.1318}
  joint_4: {kp: 131.782, kd: 7.21678, omega: 25.5646, inertia: 0.20164, phase_margin_deg: 30.0,
    gain_margin: 2.30637, crossover: 41.1318}
  joint_5: {kp: 117.405, kd: 6.42947, omega: 25.5646, inertia: 0.179642, phase_margin_deg: 30.0,
    gain_margin: 2.30637, crossover: 41.1318}
sweeps:
- law: torque_tracking
  label: torque
  outer: pd
  gain: k_int
  limit: 136.009
  tuned: 102.006
  verified: true
  trials:
  - gain: 1.25
    verdict: stable
    reason: ''
    max_error_deg: 5.0
    rms_error_deg: 2.56648
    at_limit: 0.0
    reversals: {joint_1: 2}
    osc_hz: {joint_1: 0.25}
    gains: {joint_1: 1.25}
    unit: N·m
  - gain: 5.0
    verdict: stable
    reason: ''
    max_error_deg: 3.28
    rms_error_deg: 1.16691
    at_limit: 0.0
    reversals: {joint_1: 2}
    osc_hz: {joint_1: 0.25}
    gains: {joint_1: 5.0}
    unit: N·m
  - gain: 20.0
    verdict: stable
    reason: ''
    max_error_deg: 1.68
    rms_error_deg: 0.439576
    at_limit: 0.0
    reversals: {joint_1: 2}
    osc_hz: {joint_1: 0.25}
    gains: {joint_1: 20.0}
    unit: N·m
  - gain: 80.0
    verdict: stable
    reason: ''
    max_error_deg: 0.96
    rms_error_deg: 0.190127
    at_limit: 0.0
    reversals: {joint_1: 2}
    osc_hz: {joint_1: 0.25}
    gains: {joint_1: 80.0}
    unit: N·m
  - gain: 320.0
    verdict: unstable
    reason: 'joint_1: error 81.92 N·m > bound 25 N·m'
    max_error_deg: 81.9167
    rms_error_deg: 43.8563
    at_limit: 0.142857
    reversals: {}
    osc_hz: {}
    gains: {joint_1: 320.0}
    unit: N·m
  - gain: 160.0
    verdict: unstable
    reason: 'joint_1: structural oscillation, 156 reversals of the base-sensor torque
      in the last 4 s (>= 6: 19.5 Hz vs the motion''s 0.25 Hz)'
    max_error_deg: 3.09837
    rms_error_deg: 1.21695
    at_limit: 0.0
    reversals: {joint_1: 156}
    osc_hz: {joint_1: 19.5}
    gains: {joint_1: 160.0}
    unit: N·m
  - gain: 113.137
    verdict: stable
    reason: ''
    max_error_deg: 1.00088
    rms_error_deg: 0.156995
    at_limit: 0.0
    reversals: {joint_1: 4}
    osc_hz: {joint_1: 0.5}
    gains: {joint_1: 113.137}
    unit: N·m
  - gain: 134.543
    verdict: stable
    reason: ''
    max_error_deg: 1.16134
    rms_error_deg: 0.160909
    at_limit: 0.0
    reversals: {joint_1: 4}
    osc_hz: {joint_1: 0.5}
    gains: {joint_1: 134.543}
    unit: N·m
  - gain: 146.721
    verdict: unstable
    reason: 'joint_1: structural oscillation, 8 reversals of the base-sensor torque
      in the last 4 s (>= 6: 1 Hz vs the motion''s 0.25 Hz)'
    max_error_deg: 1.18766
    rms_error_deg: 0.187373
    at_limit: 0.0
    reversals: {joint_1: 8}
    osc_hz: {joint_1: 1.0}
    gains: {joint_1: 146.721}
    unit: N·m
  - gain: 140.5
    verdict: unstable
    reason: 'joint_1: structural oscillation, 6 reversals of the base-sensor torque
      in the last 4 s (>= 6: 0.75 Hz vs the motion''s 0.25 Hz)'
    max_error_deg: 1.15559
    rms_error_deg: 0.171988
    at_limit: 0.0
    reversals: {joint_1: 6}
    osc_hz: {joint_1: 0.75}
    gains: {joint_1: 140.5}
    unit: N·m
  - gain: 137.49
    verdict: unstable
    reason: 'joint_1: structural oscillation, 6 reversals of the base-sensor torque
      in the last 4 s (>= 6: 0.75 Hz vs the motion''s 0.25 Hz)'
    max_error_deg: 1.19228
    rms_error_deg: 0.166812
    at_limit: 0.0
    reversals: {joint_1: 6}
    osc_hz: {joint_1: 0.75}
    gains: {joint_1: 137.49}
    unit: N·m
  - gain: 136.009
    verdict: unstable
    reason: 'joint_1: structural oscillation, 6 reversals of the base-sensor torque
      in the last 4 s (>= 6: 0.75 Hz vs the motion''s 0.25 Hz)'
    max_error_deg: 1.18486
    rms_error_deg: 0.164139
    at_limit: 0.0
    reversals: {joint_1: 6}
    osc_hz: {joint_1: 0.75}
    gains: {joint_1: 136.009}
    unit: N·m
  - gain: 102.006
    verdict: stable
    reason: ''
    max_error_deg: 0.917516
    rms_error_deg: 0.160529
    at_limit: 0.0
    reversals: {joint_1: 4}
    osc_hz: {joint_1: 0.5}
    gains: {joint_1: 102.006}
    unit: N·m
