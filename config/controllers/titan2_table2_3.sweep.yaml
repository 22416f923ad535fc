# Sweep record of titan2_table2_3.yaml (not a params file).
experiment: table2_3
description: 'thesis Table 2.3: Titan II joint 3, 1.5 deg triangular wave at 0.1 Hz;
  PI, P + base-sensor torque loop (and torque_pd: PD + base-sensor torque loop)'
robot: titan2
joints: [joint_3]
command: python -m experiments.tuning --experiment table2_3
used_by: [titan-triangle-1.5, titan-triangle-0.5, titan-payload]
sim_overrides: {}
control_period: 0.007
design_period: 0.007
command_delay: 1
budget_per_controller: 13
test_duration: 20.0
criterion:
  output: encoder position
  motion_frequency_hz: 0.1
  amplitude: {joint_3: 0.0261799}
  divergence_bound: {joint_3: 0.1309}
  reversal_hysteresis: {joint_3: 0.0045552}
  oscillation: '>= max(6, 3 x the motion''s own) reversals over the second half'
  oscillation_threshold_reversals: 6.0
  saturation_fraction: 0.01
outer_loop:
  joint_1: {kp: 4030.8, kd: 635.697, omega: 8.87706, inertia: 51.1509, phase_margin_deg: 30.0,
    gain_margin: 3.74677, crossover: 13.0815}
  joint_2: {kp: 4058.42, kd: 640.053, omega: 8.87706, inertia: 51.5014, phase_margin_deg: 30.0,
    gain_margin: 3.74677, crossover: 13.0815}
  joint_3: {kp: 1492.08, kd: 235.315, omega: 8.87706, inertia: 18.9345, phase_margin_deg: 30.0,
    gain_margin: 3.74677, crossover: 13.0815}
  joint_4: {kp: 83.5658, kd: 13.1792, omega: 8.87706, inertia: 1.06045, phase_margin_deg: 30.0,
    gain_margin: 3.74677, crossover: 13.0815}
  joint_5: {kp: 25.788, kd: 4.06703, omega: 8.87706, inertia: 0.32725, phase_margin_deg: 30.0,
    gain_margin: 3.74677, crossover: 13.0815}
  joint_6: {kp: 0.866824, kd: 0.136707, omega: 8.87706, inertia: 0.011, phase_margin_deg: 30.0,
    gain_margin: 3.74677, crossover: 13.0815}
sweeps:
- law: pi
  label: pi
  outer: pd
  gain: ki
  limit: 5781.11
  tuned: 4335.84
  verified: true
  trials:
  - gain: 2131.54
    verdict: stable
    reason: ''
    max_error_deg: 2.27994
    rms_error_deg: 1.17615
    at_limit: 0.0
    reversals: {joint_3: 2}
    osc_hz: {joint_3: 0.1}
    gains: {joint_3: 2131.54}
    unit: deg
  - gain: 8526.15
    verdict: unstable
    reason: 'joint_3: structural oscillation, 13 reversals of the encoder position
      in the last 10 s (>= 6: 0.65 Hz vs the motion''s 0.1 Hz)'
    max_error_deg: 2.63331
    rms_error_deg: 1.90618
    at_limit: 0.0
    reversals: {joint_3: 13}
    osc_hz: {joint_3: 0.65}
    gains: {joint_3: 8526.15}
    unit: deg
  - gain: 4263.07
    verdict: stable
    reason: ''
    max_error_deg: 1.54434
    rms_error_deg: 0.777623
    at_limit: 0.0
    reversals: {joint_3: 1}
    osc_hz: {joint_3: 0.05}
    gains: {joint_3: 4263.07}
    unit: deg
  - gain: 6028.9
    verdict: unstable
    reason: 'joint_3: structural oscillation, 8 reversals of the encoder position
      in the last 10 s (>= 6: 0.4 Hz vs the motion''s 0.1 Hz)'
    max_error_deg: 2.01353
    rms_error_deg: 1.32334
    at_limit: 0.0
    reversals: {joint_3: 8}
    osc_hz: {joint_3: 0.4}
    gains: {joint_3: 6028.9}
    unit: deg
  - gain: 5069.68
    verdict: stable
    reason: ''
    max_error_deg: 1.92355
    rms_error_deg: 0.800316
    at_limit: 0.0
    reversals: {joint_3: 0}
    osc_hz: {joint_3: 0.0}
    gains: {joint_3: 5069.68}
    unit: deg
  - gain: 5528.52
    verdict: stable
    reason: ''
    max_error_deg: 1.88757
    rms_error_deg: 1.10018
    at_limit: 0.0
    reversals: {joint_3: 5}
    osc_hz: {joint_3: 0.25}
    gains: {joint_3: 5528.52}
    unit: deg
  - gain: 5773.29
    verdict: stable
    reason: ''
    max_error_deg: 1.90376
    rms_error_deg: 1.12041
    at_limit: 0.0
    reversals: {joint_3: 5}
    osc_hz: {joint_3: 0.25}
    gains: {joint_3: 5773.29}
    unit: deg
  - gain: 5899.71
    verdict: unstable
    reason: 'joint_3: structural oscillation, 8 reversals of the encoder position
      in the last 10 s (>= 6: 0.4 Hz vs the motion''s 0.1 Hz)'
    max_error_deg: 2.14552
    rms_error_deg: 1.27246
    at_limit: 0.0
    reversals: {joint_3: 8}
    osc_hz: {joint_3: 0.4}
    gains: {joint_3: 5899.71}
    unit: deg
  - gain: 5836.16
    verdict: unstable
    reason: 'joint_3: structural oscillation, 7 reversals of the encoder position
      in the last 10 s (>= 6: 0.35 Hz vs the motion''s 0.1 Hz)'
    max_error_deg: 1.95954
    rms_error_deg: 1.23831
    at_limit: 0.0
    reversals: {joint_3: 7}
    osc_hz: {joint_3: 0.35}
    gains: {joint_3: 5836.16}
    unit: deg
  - gain: 5804.64
    verdict: unstable
    reason: 'joint_3: structural oscillation, 6 reversals of the encoder position
      in the last 10 s (>= 6: 0.3 Hz vs the motion''s 0.1 Hz)'
    max_error_deg: 1.91936
    rms_error_deg: 1.12648
    at_limit: 0.0
    reversals: {joint_3: 6}
    osc_hz: {joint_3: 0.3}
    gains: {joint_3: 5804.64}
    unit: deg
  - gain: 5788.95
    verdict: unstable
    reason: 'joint_3: structural oscillation, 6 reversals of the encoder position
      in the last 10 s (>= 6: 0.3 Hz vs the motion''s 0.1 Hz)'
    max_error_deg: 1.87797
    rms_error_deg: 1.13702
    at_limit: 0.0
    reversals: {joint_3: 6}
    osc_hz: {joint_3: 0.3}
    gains: {joint_3: 5788.95}
    unit: deg
  - gain: 5781.11
    verdict: unstable
    reason: 'joint_3: structural oscillation, 6 reversals of the encoder position
      in the last 10 s (>= 6: 0.3 Hz vs the motion''s 0.1 Hz)'
    max_error_deg: 1.88276
    rms_error_deg: 1.13326
    at_limit: 0.0
    reversals: {joint_3: 6}
    osc_hz: {joint_3: 0.3}
    gains: {joint_3: 5781.11}
    unit: deg
  - gain: 4335.84
    verdict: stable
    reason: ''
    max_error_deg: 1.97095
    rms_error_deg: 0.883888
    at_limit: 0.0
    reversals: {joint_3: 1}
    osc_hz: {joint_3: 0.05}
    gains: {joint_3: 4335.84}
    unit: deg
- law: torque
  label: torque
  outer: p
  gain: k_int
  limit: 6.01595
  tuned: 4.51196
  verified: true
  trials:
  - gain: 1.42857
    verdict: stable
    reason: ''
    max_error_deg: 2.19294
    rms_error_deg: 1.1103
    at_limit: 0.0
    reversals: {joint_3: 2}
    osc_hz: {joint_3: 0.1}
    gains: {joint_3: 1.42857}
    unit: deg
  - gain: 5.71429
    verdict: stable
    reason: ''
    max_error_deg: 1.64754
    rms_error_deg: 0.790708
    at_limit: 0.0
    reversals: {joint_3: 4}
    osc_hz: {joint_3: 0.2}
    gains: {joint_3: 5.71429}
    unit: deg
  - gain: 22.8571
    verdict: unstable
    reason: 'joint_3: structural oscillation, 21 reversals of the encoder position
      in the last 10 s (>= 6: 1.05 Hz vs the motion''s 0.1 Hz)'
    max_error_deg: 2.47611
    rms_error_deg: 1.58031
    at_limit: 0.0
    reversals: {joint_3: 21}
    osc_hz: {joint_3: 1.05}
    gains: {joint_3: 22.8571}
    unit: deg
  - gain: 11.4286
    verdict: unstable
    reason: 'joint_3: structural oscillation, 14 reversals of the encoder position
      in the last 10 s (>= 6: 0.7 Hz vs the motion''s 0.1 Hz)'
    max_error_deg: 2.02617
    rms_error_deg: 1.28209
    at_limit: 0.0
    reversals: {joint_3: 14}
    osc_hz: {joint_3: 0.7}
    gains: {joint_3: 11.4286}
    unit: deg
  - gain: 8.08122
    verdict: unstable
    reason: 'joint_3: structural oscillation, 9 reversals of the encoder position
      in the last 10 s (>= 6: 0.45 Hz vs the motion''s 0.1 Hz)'
    max_error_deg: 1.50718
    rms_error_deg: 0.859835
    at_limit: 0.0
    reversals: {joint_3: 9}
    osc_hz: {joint_3: 0.45}
    gains: {joint_3: 8.08122}
    unit: deg
  - gain: 6.79547
    verdict: unstable
    reason: 'joint_3: structural oscillation, 8 reversals of the encoder position
      in the last 10 s (>= 6: 0.4 Hz vs the motion''s 0.1 Hz)'
    max_error_deg: 1.60914
    rms_error_deg: 0.912913
    at_limit: 0.0
    reversals: {joint_3: 8}
    osc_hz: {joint_3: 0.4}
    gains: {joint_3: 6.79547}
    unit: deg
  - gain: 6.23147
    verdict: unstable
    reason: 'joint_3: structural oscillation, 7 reversals of the encoder position
      in the last 10 s (>= 6: 0.35 Hz vs the motion''s 0.1 Hz)'
    max_error_deg: 1.51679
    rms_error_deg: 0.85873
    at_limit: 0.0
    reversals: {joint_3: 7}
    osc_hz: {joint_3: 0.35}
    gains: {joint_3: 6.23147}
    unit: deg
  - gain: 5.96728
    verdict: stable
    reason: ''
    max_error_deg: 1.43458
    rms_error_deg: 0.697384
    at_limit: 0.0
    reversals: {joint_3: 3}
    osc_hz: {joint_3: 0.15}
    gains: {joint_3: 5.96728}
    unit: deg
  - gain: 6.09795
    verdict: unstable
    reason: 'joint_3: structural oscillation, 7 reversals of the encoder position
      in the last 10 s (>= 6: 0.35 Hz vs the motion''s 0.1 Hz)'
    max_error_deg: 1.71653
    rms_error_deg: 0.882366
    at_limit: 0.0
    reversals: {joint_3: 7}
    osc_hz: {joint_3: 0.35}
    gains: {joint_3: 6.09795}
    unit: deg
  - gain: 6.03226
    verdict: unstable
    reason: 'joint_3: structural oscillation, 6 reversals of the encoder position
      in the last 10 s (>= 6: 0.3 Hz vs the motion''s 0.1 Hz)'
    max_error_deg: 1.48495
    rms_error_deg: 0.821304
    at_limit: 0.0
    reversals: {joint_3: 6}
    osc_hz: {joint_3: 0.3}
    gains: {joint_3: 6.03226}
    unit: deg
  - gain: 5.99968
    verdict: stable
    reason: ''
    max_error_deg: 1.48137
    rms_error_deg: 0.739229
    at_limit: 0.0
    reversals: {joint_3: 4}
    osc_hz: {joint_3: 0.2}
    gains: {joint_3: 5.99968}
    unit: deg
  - gain: 6.01595
    verdict: unstable
    reason: 'joint_3: structural oscillation, 6 reversals of the encoder position
      in the last 10 s (>= 6: 0.3 Hz vs the motion''s 0.1 Hz)'
    max_error_deg: 1.50837
    rms_error_deg: 0.824222
    at_limit: 0.0
    reversals: {joint_3: 6}
    osc_hz: {joint_3: 0.3}
    gains: {joint_3: 6.01595}
    unit: deg
  - gain: 4.51196
    verdict: stable
    reason: ''
    max_error_deg: 1.67934
    rms_error_deg: 0.749227
    at_limit: 0.0
    reversals: {joint_3: 1}
    osc_hz: {joint_3: 0.05}
    gains: {joint_3: 4.51196}
    unit: deg
- law: torque
  label: torque_pd
  outer: pd
  gain: k_int
  limit: 153.764
  tuned: 115.323
  verified: true
  trials:
  - gain: 1.42857
    verdict: stable
    reason: ''
    max_error_deg: 1.86837
    rms_error_deg: 0.890572
    at_limit: 0.0
    reversals: {joint_3: 1}
    osc_hz: {joint_3: 0.05}
    gains: {joint_3: 1.42857}
    unit: deg
  - gain: 5.71429
    verdict: stable
    reason: ''
    max_error_deg: 1.03616
    rms_error_deg: 0.393315
    at_limit: 0.0
    reversals: {joint_3: 2}
    osc_hz: {joint_3: 0.1}
    gains: {joint_3: 5.71429}
    unit: deg
  - gain: 22.8571
    verdict: stable
    reason: ''
    max_error_deg: 0.505164
    rms_error_deg: 0.146244
    at_limit: 0.0
    reversals: {joint_3: 2}
    osc_hz: {joint_3: 0.1}
    gains: {joint_3: 22.8571}
    unit: deg
  - gain: 91.4286
    verdict: stable
    reason: ''
    max_error_deg: 0.593387
    rms_error_deg: 0.0721368
    at_limit: 0.0
    reversals: {joint_3: 2}
    osc_hz: {joint_3: 0.1}
    gains: {joint_3: 91.4286}
    unit: deg
  - gain: 365.714
    verdict: unstable
    reason: 'joint_3: command at the effort limit 1200 N·m on 50.8 % of samples'
    max_error_deg: 4.1399
    rms_error_deg: 2.20641
    at_limit: 0.508475
    reversals: {}
    osc_hz: {}
    gains: {joint_3: 365.714}
    unit: deg
  - gain: 182.857
    verdict: unstable
    reason: 'joint_3: command at the effort limit 1200 N·m on 20.0 % of samples'
    max_error_deg: 3.8471
    rms_error_deg: 2.27779
    at_limit: 0.2
    reversals: {}
    osc_hz: {}
    gains: {joint_3: 182.857}
    unit: deg
  - gain: 129.3
    verdict: stable
    reason: ''
    max_error_deg: 0.920379
    rms_error_deg: 0.0681861
    at_limit: 0.0
    reversals: {joint_3: 2}
    osc_hz: {joint_3: 0.1}
    gains: {joint_3: 129.3}
    unit: deg
  - gain: 153.764
    verdict: unstable
    reason: 'joint_3: command at the effort limit 1200 N·m on 12.7 % of samples'
    max_error_deg: 2.45332
    rms_error_deg: 1.24797
    at_limit: 0.127119
    reversals: {}
    osc_hz: {}
    gains: {joint_3: 153.764}
    unit: deg
  - gain: 141.002
    verdict: stable
    reason: ''
    max_error_deg: 1.00318
    rms_error_deg: 0.0680961
    at_limit: 0.0
    reversals: {joint_3: 2}
    osc_hz: {joint_3: 0.1}
    gains: {joint_3: 141.002}
    unit: deg
  - gain: 147.245
    verdict: stable
    reason: ''
    max_error_deg: 1.00318
    rms_error_deg: 0.0655516
    at_limit: 0.0
    reversals: {joint_3: 2}
    osc_hz: {joint_3: 0.1}
    gains: {joint_3: 147.245}
    unit: deg
  - gain: 150.469
    verdict: stable
    reason: ''
    max_error_deg: 0.916179
    rms_error_deg: 0.0879758
    at_limit: 0.0
    reversals: {joint_3: 2}
    osc_hz: {joint_3: 0.1}
    gains: {joint_3: 150.469}
    unit: deg
  - gain: 152.108
    verdict: stable
    reason: ''
    max_error_deg: 0.916179
    rms_error_deg: 0.0858466
    at_limit: 0.0
    reversals: {joint_3: 2}
    osc_hz: {joint_3: 0.1}
    gains: {joint_3: 152.108}
    unit: deg
  - gain: 115.323
    verdict: stable
    reason: ''
    max_error_deg: 0.837581
    rms_error_deg: 0.0744357
    at_limit: 0.0
    reversals: {joint_3: 2}
    osc_hz: {joint_3: 0.1}
    gains: {joint_3: 115.323}
    unit: deg
