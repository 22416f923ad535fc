# Sweep record of puma550_table2_1_1ms.yaml (not a params file).
experiment: table2_1
description: 'thesis Table 2.1: PUMA joint 1, 0.10 deg triangular wave at 0.08 deg/s;
  PD, PID, PD + base-sensor torque loop'
robot: puma550
joints: [joint_1]
command: python -m experiments.tuning --experiment table2_1 --period 0.001 --design-period
  0.008 --out config/controllers/puma550_table2_1_1ms.yaml
used_by: [puma-fine-triangle]
sim_overrides: {control_period: 0.001}
control_period: 0.001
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
  limit: 115668.0
  tuned: 86751.3
  verified: true
  trials:
  - gain: 34951.7
    verdict: stable
    reason: ''
    max_error_deg: 0.0534809
    rms_error_deg: 0.0179688
    at_limit: 0.0
    reversals: {joint_1: 2}
    osc_hz: {joint_1: 0.2}
    gains: {joint_1: 34951.7}
    unit: deg
  - gain: 139807.0
    verdict: unstable
    reason: 'joint_1: structural oscillation, 23 reversals of the encoder position
      in the last 5 s (>= 6: 2.3 Hz vs the motion''s 0.2 Hz)'
    max_error_deg: 0.0634407
    rms_error_deg: 0.0404198
    at_limit: 0.0
    reversals: {joint_1: 23}
    osc_hz: {joint_1: 2.3}
    gains: {joint_1: 139807.0}
    unit: deg
  - gain: 69903.3
    verdict: stable
    reason: ''
    max_error_deg: 0.0390009
    rms_error_deg: 0.0152086
    at_limit: 0.0
    reversals: {joint_1: 2}
    osc_hz: {joint_1: 0.2}
    gains: {joint_1: 69903.3}
    unit: deg
  - gain: 98858.2
    verdict: stable
    reason: ''
    max_error_deg: 0.032401
    rms_error_deg: 0.0153029
    at_limit: 0.0
    reversals: {joint_1: 2}
    osc_hz: {joint_1: 0.2}
    gains: {joint_1: 98858.2}
    unit: deg
  - gain: 117563.0
    verdict: unstable
    reason: 'joint_1: structural oscillation, 6 reversals of the encoder position
      in the last 5 s (>= 6: 0.6 Hz vs the motion''s 0.2 Hz)'
    max_error_deg: 0.0405611
    rms_error_deg: 0.0196266
    at_limit: 0.0
    reversals: {joint_1: 6}
    osc_hz: {joint_1: 0.6}
    gains: {joint_1: 117563.0}
    unit: deg
  - gain: 107806.0
    verdict: stable
    reason: ''
    max_error_deg: 0.037881
    rms_error_deg: 0.0160575
    at_limit: 0.0
    reversals: {joint_1: 2}
    osc_hz: {joint_1: 0.2}
    gains: {joint_1: 107806.0}
    unit: deg
  - gain: 112579.0
    verdict: stable
    reason: ''
    max_error_deg: 0.0334811
    rms_error_deg: 0.0163002
    at_limit: 0.0
    reversals: {joint_1: 2}
    osc_hz: {joint_1: 0.2}
    gains: {joint_1: 112579.0}
    unit: deg
  - gain: 115044.0
    verdict: stable
    reason: ''
    max_error_deg: 0.0339609
    rms_error_deg: 0.0156053
    at_limit: 0.0
    reversals: {joint_1: 2}
    osc_hz: {joint_1: 0.2}
    gains: {joint_1: 115044.0}
    unit: deg
  - gain: 116296.0
    verdict: unstable
    reason: 'joint_1: structural oscillation, 6 reversals of the encoder position
      in the last 5 s (>= 6: 0.6 Hz vs the motion''s 0.2 Hz)'
    max_error_deg: 0.0404811
    rms_error_deg: 0.0201592
    at_limit: 0.0
    reversals: {joint_1: 6}
    osc_hz: {joint_1: 0.6}
    gains: {joint_1: 116296.0}
    unit: deg
  - gain: 115668.0
    verdict: unstable
    reason: 'joint_1: structural oscillation, 9 reversals of the encoder position
      in the last 5 s (>= 6: 0.9 Hz vs the motion''s 0.2 Hz)'
    max_error_deg: 0.0471612
    rms_error_deg: 0.0208205
    at_limit: 0.0
    reversals: {joint_1: 9}
    osc_hz: {joint_1: 0.9}
    gains: {joint_1: 115668.0}
    unit: deg
  - gain: 115356.0
    verdict: stable
    reason: ''
    max_error_deg: 0.0414811
    rms_error_deg: 0.0186047
    at_limit: 0.0
    reversals: {joint_1: 4}
    osc_hz: {joint_1: 0.4}
    gains: {joint_1: 115356.0}
    unit: deg
  - gain: 115512.0
    verdict: stable
    reason: ''
    max_error_deg: 0.0342809
    rms_error_deg: 0.016173
    at_limit: 0.0
    reversals: {joint_1: 2}
    osc_hz: {joint_1: 0.2}
    gains: {joint_1: 115512.0}
    unit: deg
  - gain: 86751.3
    verdict: stable
    reason: ''
    max_error_deg: 0.039441
    rms_error_deg: 0.0164861
    at_limit: 0.0
    reversals: {joint_1: 2}
    osc_hz: {joint_1: 0.2}
    gains: {joint_1: 86751.3}
    unit: deg
- law: torque
  label: torque
  outer: pd
  gain: k_int
  limit: 1280.0
  tuned: 960.0
  verified: true
  trials:
  - gain: 10.0
    verdict: stable
    reason: ''
    max_error_deg: 0.0511609
    rms_error_deg: 0.0173437
    at_limit: 0.0
    reversals: {joint_1: 2}
    osc_hz: {joint_1: 0.2}
    gains: {joint_1: 10.0}
    unit: deg
  - gain: 40.0
    verdict: stable
    reason: ''
    max_error_deg: 0.0261209
    rms_error_deg: 0.0064672
    at_limit: 0.0
    reversals: {joint_1: 2}
    osc_hz: {joint_1: 0.2}
    gains: {joint_1: 40.0}
    unit: deg
  - gain: 160.0
    verdict: stable
    reason: ''
    max_error_deg: 0.0136409
    rms_error_deg: 0.00307403
    at_limit: 0.0
    reversals: {joint_1: 2}
    osc_hz: {joint_1: 0.2}
    gains: {joint_1: 160.0}
    unit: deg
  - gain: 640.0
    verdict: stable
    reason: ''
    max_error_deg: 0.00764088
    rms_error_deg: 0.00190324
    at_limit: 0.0
    reversals: {joint_1: 2}
    osc_hz: {joint_1: 0.2}
    gains: {joint_1: 640.0}
    unit: deg
  - gain: 2560.0
    verdict: unstable
    reason: 'joint_1: command at the effort limit 97.6 N·m on 31.7 % of samples'
    max_error_deg: 0.0450405
    rms_error_deg: 0.0236822
    at_limit: 0.31677
    reversals: {}
    osc_hz: {}
    gains: {joint_1: 2560.0}
    unit: deg
  - gain: 1280.0
    verdict: unstable
    reason: 'joint_1: command at the effort limit 97.6 N·m on 1.1 % of samples'
    max_error_deg: 0.0161607
    rms_error_deg: 0.0031961
    at_limit: 0.010772
    reversals: {joint_1: 2}
    osc_hz: {joint_1: 0.2}
    gains: {joint_1: 1280.0}
    unit: deg
  - gain: 905.097
    verdict: stable
    reason: ''
    max_error_deg: 0.00684088
    rms_error_deg: 0.00180627
    at_limit: 0.0
    reversals: {joint_1: 2}
    osc_hz: {joint_1: 0.2}
    gains: {joint_1: 905.097}
    unit: deg
  - gain: 1076.35
    verdict: stable
    reason: ''
    max_error_deg: 0.00652088
    rms_error_deg: 0.00175471
    at_limit: 0.0
    reversals: {joint_1: 2}
    osc_hz: {joint_1: 0.2}
    gains: {joint_1: 1076.35}
    unit: deg
  - gain: 1173.77
    verdict: stable
    reason: ''
    max_error_deg: 0.00636088
    rms_error_deg: 0.00172225
    at_limit: 0.0
    reversals: {joint_1: 2}
    osc_hz: {joint_1: 0.2}
    gains: {joint_1: 1173.77}
    unit: deg
  - gain: 1225.73
    verdict: stable
    reason: ''
    max_error_deg: 0.00636088
    rms_error_deg: 0.0017624
    at_limit: 0.0
    reversals: {joint_1: 2}
    osc_hz: {joint_1: 0.2}
    gains: {joint_1: 1225.73}
    unit: deg
  - gain: 1252.57
    verdict: stable
    reason: ''
    max_error_deg: 0.00644088
    rms_error_deg: 0.00174909
    at_limit: 0.0
    reversals: {joint_1: 2}
    osc_hz: {joint_1: 0.2}
    gains: {joint_1: 1252.57}
    unit: deg
  - gain: 1266.21
    verdict: stable
    reason: ''
    max_error_deg: 0.0226407
    rms_error_deg: 0.00228308
    at_limit: 0.002
    reversals: {joint_1: 2}
    osc_hz: {joint_1: 0.2}
    gains: {joint_1: 1266.21}
    unit: deg
  - gain: 960.0
    verdict: stable
    reason: ''
    max_error_deg: 0.00676088
    rms_error_deg: 0.00177954
    at_limit: 0.0
    reversals: {joint_1: 2}
    osc_hz: {joint_1: 0.2}
    gains: {joint_1: 960.0}
    unit: deg
