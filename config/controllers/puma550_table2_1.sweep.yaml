# Sweep record of puma550_table2_1.yaml (not a params file).
experiment: table2_1
description: 'thesis Table 2.1: PUMA joint 1, 0.10 deg triangular wave at 0.08 deg/s;
  PD, PID, PD + base-sensor torque loop'
robot: puma550
joints: [joint_1]
command: python -m experiments.tuning --experiment table2_1
used_by: [puma-fine-triangle]
sim_overrides: {}
control_period: 0.008
design_period: 0.008
command_delay: 1
budget_per_controller: 13
test_duration: 10.0
criterion:
  output: encoder position
  motion_frequency_hz: 0.2
  amplitude: {joint_1: 0.00174533}
  divergence_bound: {joint_1: 0.00872665}
  reversal_hysteresis: {joint_1: 0.00030369}
  oscillation: '>= max(6, 3 x the motion''s own) reversals over the second half'
  oscillation_threshold_reversals: 6.0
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
- law: pid
  label: pid
  outer: pd
  gain: ki
  limit: 99934.7
  tuned: 74951.0
  verified: true
  trials:
  - gain: 4368.96
    verdict: stable
    reason: ''
    max_error_deg: 0.108921
    rms_error_deg: 0.0546229
    at_limit: 0.0
    reversals: {joint_1: 1}
    osc_hz: {joint_1: 0.1}
    gains: {joint_1: 4368.96}
    unit: deg
  - gain: 17475.8
    verdict: stable
    reason: ''
    max_error_deg: 0.0726809
    rms_error_deg: 0.0290037
    at_limit: 0.0
    reversals: {joint_1: 2}
    osc_hz: {joint_1: 0.2}
    gains: {joint_1: 17475.8}
    unit: deg
  - gain: 69903.3
    verdict: stable
    reason: ''
    max_error_deg: 0.0412808
    rms_error_deg: 0.0162435
    at_limit: 0.0
    reversals: {joint_1: 2}
    osc_hz: {joint_1: 0.2}
    gains: {joint_1: 69903.3}
    unit: deg
  - gain: 279613.0
    verdict: unstable
    reason: 'joint_1: error 1.033 deg > bound 0.5 deg'
    max_error_deg: 1.03261
    rms_error_deg: 0.240732
    at_limit: 0.039604
    reversals: {}
    osc_hz: {}
    gains: {joint_1: 279613.0}
    unit: deg
  - gain: 139807.0
    verdict: unstable
    reason: 'joint_1: structural oscillation, 38 reversals of the encoder position
      in the last 5 s (>= 6: 3.8 Hz vs the motion''s 0.2 Hz)'
    max_error_deg: 0.169202
    rms_error_deg: 0.107211
    at_limit: 0.0
    reversals: {joint_1: 38}
    osc_hz: {joint_1: 3.8}
    gains: {joint_1: 139807.0}
    unit: deg
  - gain: 98858.2
    verdict: stable
    reason: ''
    max_error_deg: 0.0498812
    rms_error_deg: 0.0213922
    at_limit: 0.0
    reversals: {joint_1: 2}
    osc_hz: {joint_1: 0.2}
    gains: {joint_1: 98858.2}
    unit: deg
  - gain: 117563.0
    verdict: unstable
    reason: 'joint_1: structural oscillation, 27 reversals of the encoder position
      in the last 5 s (>= 6: 2.7 Hz vs the motion''s 0.2 Hz)'
    max_error_deg: 0.0814803
    rms_error_deg: 0.0532692
    at_limit: 0.0
    reversals: {joint_1: 27}
    osc_hz: {joint_1: 2.7}
    gains: {joint_1: 117563.0}
    unit: deg
  - gain: 107806.0
    verdict: unstable
    reason: 'joint_1: structural oscillation, 20 reversals of the encoder position
      in the last 5 s (>= 6: 2 Hz vs the motion''s 0.2 Hz)'
    max_error_deg: 0.0626007
    rms_error_deg: 0.040204
    at_limit: 0.0
    reversals: {joint_1: 20}
    osc_hz: {joint_1: 2.0}
    gains: {joint_1: 107806.0}
    unit: deg
  - gain: 103235.0
    verdict: unstable
    reason: 'joint_1: structural oscillation, 16 reversals of the encoder position
      in the last 5 s (>= 6: 1.6 Hz vs the motion''s 0.2 Hz)'
    max_error_deg: 0.0573213
    rms_error_deg: 0.0350349
    at_limit: 0.0
    reversals: {joint_1: 16}
    osc_hz: {joint_1: 1.6}
    gains: {joint_1: 103235.0}
    unit: deg
  - gain: 101023.0
    verdict: unstable
    reason: 'joint_1: structural oscillation, 16 reversals of the encoder position
      in the last 5 s (>= 6: 1.6 Hz vs the motion''s 0.2 Hz)'
    max_error_deg: 0.0605613
    rms_error_deg: 0.0348028
    at_limit: 0.0
    reversals: {joint_1: 16}
    osc_hz: {joint_1: 1.6}
    gains: {joint_1: 101023.0}
    unit: deg
  - gain: 99934.7
    verdict: unstable
    reason: 'joint_1: structural oscillation, 12 reversals of the encoder position
      in the last 5 s (>= 6: 1.2 Hz vs the motion''s 0.2 Hz)'
    max_error_deg: 0.0495608
    rms_error_deg: 0.0288201
    at_limit: 0.0
    reversals: {joint_1: 12}
    osc_hz: {joint_1: 1.2}
    gains: {joint_1: 99934.7}
    unit: deg
  - gain: 99395.0
    verdict: stable
    reason: ''
    max_error_deg: 0.0439602
    rms_error_deg: 0.0221704
    at_limit: 0.0
    reversals: {joint_1: 2}
    osc_hz: {joint_1: 0.2}
    gains: {joint_1: 99395.0}
    unit: deg
  - gain: 74951.0
    verdict: stable
    reason: ''
    max_error_deg: 0.043681
    rms_error_deg: 0.0167992
    at_limit: 0.0
    reversals: {joint_1: 2}
    osc_hz: {joint_1: 0.2}
    gains: {joint_1: 74951.0}
    unit: deg
- law: torque
  label: torque
  outer: pd
  gain: k_int
  limit: 207.494
  tuned: 155.621
  verified: true
  trials:
  - gain: 1.25
    verdict: stable
    reason: ''
    max_error_deg: 0.104081
    rms_error_deg: 0.053233
    at_limit: 0.0
    reversals: {joint_1: 1}
    osc_hz: {joint_1: 0.1}
    gains: {joint_1: 1.25}
    unit: deg
  - gain: 5.0
    verdict: stable
    reason: ''
    max_error_deg: 0.0688409
    rms_error_deg: 0.027638
    at_limit: 0.0
    reversals: {joint_1: 2}
    osc_hz: {joint_1: 0.2}
    gains: {joint_1: 5.0}
    unit: deg
  - gain: 20.0
    verdict: stable
    reason: ''
    max_error_deg: 0.0371609
    rms_error_deg: 0.0105782
    at_limit: 0.0
    reversals: {joint_1: 2}
    osc_hz: {joint_1: 0.2}
    gains: {joint_1: 20.0}
    unit: deg
  - gain: 80.0
    verdict: stable
    reason: ''
    max_error_deg: 0.0189209
    rms_error_deg: 0.00486428
    at_limit: 0.0
    reversals: {joint_1: 2}
    osc_hz: {joint_1: 0.2}
    gains: {joint_1: 80.0}
    unit: deg
  - gain: 320.0
    verdict: unstable
    reason: 'joint_1: command at the effort limit 97.6 N·m on 25.5 % of samples'
    max_error_deg: 0.183441
    rms_error_deg: 0.0633865
    at_limit: 0.254545
    reversals: {}
    osc_hz: {}
    gains: {joint_1: 320.0}
    unit: deg
  - gain: 160.0
    verdict: stable
    reason: ''
    max_error_deg: 0.0112409
    rms_error_deg: 0.00404785
    at_limit: 0.0
    reversals: {joint_1: 2}
    osc_hz: {joint_1: 0.2}
    gains: {joint_1: 160.0}
    unit: deg
  - gain: 226.274
    verdict: unstable
    reason: 'joint_1: command at the effort limit 97.6 N·m on 6.2 % of samples'
    max_error_deg: 0.150041
    rms_error_deg: 0.022666
    at_limit: 0.0622222
    reversals: {}
    osc_hz: {}
    gains: {joint_1: 226.274}
    unit: deg
  - gain: 190.273
    verdict: stable
    reason: ''
    max_error_deg: 0.0105608
    rms_error_deg: 0.00495086
    at_limit: 0.0
    reversals: {joint_1: 2}
    osc_hz: {joint_1: 0.2}
    gains: {joint_1: 190.273}
    unit: deg
  - gain: 207.494
    verdict: unstable
    reason: 'joint_1: command at the effort limit 97.6 N·m on 4.6 % of samples'
    max_error_deg: 0.0796808
    rms_error_deg: 0.0140241
    at_limit: 0.0462046
    reversals: {}
    osc_hz: {}
    gains: {joint_1: 207.494}
    unit: deg
  - gain: 198.697
    verdict: stable
    reason: ''
    max_error_deg: 0.0105608
    rms_error_deg: 0.00508417
    at_limit: 0.0
    reversals: {joint_1: 2}
    osc_hz: {joint_1: 0.2}
    gains: {joint_1: 198.697}
    unit: deg
  - gain: 203.048
    verdict: stable
    reason: ''
    max_error_deg: 0.0107607
    rms_error_deg: 0.00526622
    at_limit: 0.0
    reversals: {joint_1: 2}
    osc_hz: {joint_1: 0.2}
    gains: {joint_1: 203.048}
    unit: deg
  - gain: 205.259
    verdict: stable
    reason: ''
    max_error_deg: 0.0111207
    rms_error_deg: 0.00546103
    at_limit: 0.0
    reversals: {joint_1: 2}
    osc_hz: {joint_1: 0.2}
    gains: {joint_1: 205.259}
    unit: deg
  - gain: 155.621
    verdict: stable
    reason: ''
    max_error_deg: 0.0106409
    rms_error_deg: 0.00411427
    at_limit: 0.0
    reversals: {joint_1: 2}
    osc_hz: {joint_1: 0.2}
    gains: {joint_1: 155.621}
    unit: deg
