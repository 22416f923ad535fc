# Sweep record of titan2_calibrated_table2_3.yaml (not a params file).
experiment: table2_3_calibrated
description: 'thesis Table 2.3: Titan II joint 3, 1.5 deg triangular wave at 0.1 Hz;
  PI, P + base-sensor torque loop (and torque_pd: PD + base-sensor torque loop) --
  on the calibrated stand-in (config/titan2_calibrated.yaml)'
robot: titan2
joints: [joint_3]
command: python -m experiments.tuning --experiment table2_3_calibrated --candidates
  pi,torque --out runs/tcal/titan2_calibrated_table2_3.pi_torque.yaml; python -m experiments.tuning
  --experiment table2_3_calibrated --candidates torque_pd --out runs/tcal/titan2_calibrated_table2_3.torque_pd.yaml;
  then python -m experiments.tuning --experiment table2_3_calibrated --merge runs/tcal/titan2_calibrated_table2_3.pi_torque.sweep.yaml
  runs/tcal/titan2_calibrated_table2_3.torque_pd.sweep.yaml
used_by: [titan-calibrated-triangle-1.5, titan-calibrated-triangle-0.5]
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
  reversal_hysteresis: {joint_3: 0.00455531}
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
  limit: 8549.27
  tuned: 6411.95
  verified: true
  trials:
  - gain: 2131.54
    verdict: stable
    reason: ''
    max_error_deg: 0.8514
    rms_error_deg: 0.320922
    at_limit: 0.0
    reversals: {joint_3: 2}
    osc_hz: {joint_3: 0.1}
    gains: {joint_3: 2131.54}
    unit: deg
  - gain: 8526.15
    verdict: stable
    reason: ''
    max_error_deg: 0.9576
    rms_error_deg: 0.441599
    at_limit: 0.0
    reversals: {joint_3: 4}
    osc_hz: {joint_3: 0.2}
    gains: {joint_3: 8526.15}
    unit: deg
  - gain: 34104.6
    verdict: unstable
    reason: 'joint_3: error 15.25 deg > bound 7.5 deg'
    max_error_deg: 15.2484
    rms_error_deg: 4.72432
    at_limit: 0.0150376
    reversals: {}
    osc_hz: {}
    gains: {joint_3: 34104.6}
    unit: deg
  - gain: 17052.3
    verdict: unstable
    reason: 'joint_3: error 15.03 deg > bound 7.5 deg'
    max_error_deg: 15.0252
    rms_error_deg: 4.55272
    at_limit: 0.0
    reversals: {}
    osc_hz: {}
    gains: {joint_3: 17052.3}
    unit: deg
  - gain: 12057.8
    verdict: unstable
    reason: 'joint_3: error 15.02 deg > bound 7.5 deg'
    max_error_deg: 15.0168
    rms_error_deg: 4.42722
    at_limit: 0.0
    reversals: {joint_3: 15}
    osc_hz: {joint_3: 0.75}
    gains: {joint_3: 12057.8}
    unit: deg
  - gain: 10139.4
    verdict: unstable
    reason: 'joint_3: structural oscillation, 19 reversals of the encoder position
      in the last 10 s (>= 6: 0.95 Hz vs the motion''s 0.1 Hz)'
    max_error_deg: 1.0026
    rms_error_deg: 0.649775
    at_limit: 0.0
    reversals: {joint_3: 19}
    osc_hz: {joint_3: 0.95}
    gains: {joint_3: 10139.4}
    unit: deg
  - gain: 9297.83
    verdict: unstable
    reason: 'joint_3: structural oscillation, 15 reversals of the encoder position
      in the last 10 s (>= 6: 0.75 Hz vs the motion''s 0.1 Hz)'
    max_error_deg: 0.9876
    rms_error_deg: 0.535904
    at_limit: 0.0
    reversals: {joint_3: 15}
    osc_hz: {joint_3: 0.75}
    gains: {joint_3: 9297.83}
    unit: deg
  - gain: 8903.63
    verdict: unstable
    reason: 'joint_3: structural oscillation, 15 reversals of the encoder position
      in the last 10 s (>= 6: 0.75 Hz vs the motion''s 0.1 Hz)'
    max_error_deg: 0.8922
    rms_error_deg: 0.525516
    at_limit: 0.0
    reversals: {joint_3: 15}
    osc_hz: {joint_3: 0.75}
    gains: {joint_3: 8903.63}
    unit: deg
  - gain: 8712.85
    verdict: unstable
    reason: 'joint_3: structural oscillation, 15 reversals of the encoder position
      in the last 10 s (>= 6: 0.75 Hz vs the motion''s 0.1 Hz)'
    max_error_deg: 0.9114
    rms_error_deg: 0.513578
    at_limit: 0.0
    reversals: {joint_3: 15}
    osc_hz: {joint_3: 0.75}
    gains: {joint_3: 8712.85}
    unit: deg
  - gain: 8618.99
    verdict: unstable
    reason: 'joint_3: structural oscillation, 10 reversals of the encoder position
      in the last 10 s (>= 6: 0.5 Hz vs the motion''s 0.1 Hz)'
    max_error_deg: 0.8136
    rms_error_deg: 0.479122
    at_limit: 0.0
    reversals: {joint_3: 10}
    osc_hz: {joint_3: 0.5}
    gains: {joint_3: 8618.99}
    unit: deg
  - gain: 8572.45
    verdict: unstable
    reason: 'joint_3: structural oscillation, 11 reversals of the encoder position
      in the last 10 s (>= 6: 0.55 Hz vs the motion''s 0.1 Hz)'
    max_error_deg: 0.9408
    rms_error_deg: 0.494871
    at_limit: 0.0
    reversals: {joint_3: 11}
    osc_hz: {joint_3: 0.55}
    gains: {joint_3: 8572.45}
    unit: deg
  - gain: 8549.27
    verdict: unstable
    reason: 'joint_3: structural oscillation, 11 reversals of the encoder position
      in the last 10 s (>= 6: 0.55 Hz vs the motion''s 0.1 Hz)'
    max_error_deg: 0.861
    rms_error_deg: 0.48704
    at_limit: 0.0
    reversals: {joint_3: 11}
    osc_hz: {joint_3: 0.55}
    gains: {joint_3: 8549.27}
    unit: deg
  - gain: 6411.95
    verdict: stable
    reason: ''
    max_error_deg: 0.7422
    rms_error_deg: 0.312072
    at_limit: 0.0
    reversals: {joint_3: 2}
    osc_hz: {joint_3: 0.1}
    gains: {joint_3: 6411.95}
    unit: deg
- law: torque
  label: torque
  outer: p
  gain: k_int
  limit: 10.4234
  tuned: 7.81759
  verified: true
  trials:
  - gain: 1.42857
    verdict: stable
    reason: ''
    max_error_deg: 0.8496
    rms_error_deg: 0.320418
    at_limit: 0.0
    reversals: {joint_3: 2}
    osc_hz: {joint_3: 0.1}
    gains: {joint_3: 1.42857}
    unit: deg
  - gain: 5.71429
    verdict: stable
    reason: ''
    max_error_deg: 0.6276
    rms_error_deg: 0.233214
    at_limit: 0.0
    reversals: {joint_3: 2}
    osc_hz: {joint_3: 0.1}
    gains: {joint_3: 5.71429}
    unit: deg
  - gain: 22.8571
    verdict: unstable
    reason: 'joint_3: structural oscillation, 20 reversals of the encoder position
      in the last 10 s (>= 6: 1 Hz vs the motion''s 0.1 Hz)'
    max_error_deg: 0.7644
    rms_error_deg: 0.363659
    at_limit: 0.0
    reversals: {joint_3: 20}
    osc_hz: {joint_3: 1.0}
    gains: {joint_3: 22.8571}
    unit: deg
  - gain: 11.4286
    verdict: unstable
    reason: 'joint_3: structural oscillation, 6 reversals of the encoder position
      in the last 10 s (>= 6: 0.3 Hz vs the motion''s 0.1 Hz)'
    max_error_deg: 0.5148
    rms_error_deg: 0.233707
    at_limit: 0.0
    reversals: {joint_3: 6}
    osc_hz: {joint_3: 0.3}
    gains: {joint_3: 11.4286}
    unit: deg
  - gain: 8.08122
    verdict: stable
    reason: ''
    max_error_deg: 0.6462
    rms_error_deg: 0.245616
    at_limit: 0.0
    reversals: {joint_3: 2}
    osc_hz: {joint_3: 0.1}
    gains: {joint_3: 8.08122}
    unit: deg
  - gain: 9.61024
    verdict: stable
    reason: ''
    max_error_deg: 0.6324
    rms_error_deg: 0.288017
    at_limit: 0.0
    reversals: {joint_3: 5}
    osc_hz: {joint_3: 0.25}
    gains: {joint_3: 9.61024}
    unit: deg
  - gain: 10.48
    verdict: unstable
    reason: 'joint_3: structural oscillation, 11 reversals of the encoder position
      in the last 10 s (>= 6: 0.55 Hz vs the motion''s 0.1 Hz)'
    max_error_deg: 0.7008
    rms_error_deg: 0.314961
    at_limit: 0.0
    reversals: {joint_3: 11}
    osc_hz: {joint_3: 0.55}
    gains: {joint_3: 10.48}
    unit: deg
  - gain: 10.0357
    verdict: stable
    reason: ''
    max_error_deg: 0.4242
    rms_error_deg: 0.20038
    at_limit: 0.0
    reversals: {joint_3: 2}
    osc_hz: {joint_3: 0.1}
    gains: {joint_3: 10.0357}
    unit: deg
  - gain: 10.2555
    verdict: stable
    reason: ''
    max_error_deg: 0.441
    rms_error_deg: 0.193683
    at_limit: 0.0
    reversals: {joint_3: 2}
    osc_hz: {joint_3: 0.1}
    gains: {joint_3: 10.2555}
    unit: deg
  - gain: 10.3672
    verdict: stable
    reason: ''
    max_error_deg: 0.5616
    rms_error_deg: 0.265604
    at_limit: 0.0
    reversals: {joint_3: 3}
    osc_hz: {joint_3: 0.15}
    gains: {joint_3: 10.3672}
    unit: deg
  - gain: 10.4234
    verdict: unstable
    reason: 'joint_3: structural oscillation, 11 reversals of the encoder position
      in the last 10 s (>= 6: 0.55 Hz vs the motion''s 0.1 Hz)'
    max_error_deg: 0.6618
    rms_error_deg: 0.295366
    at_limit: 0.0
    reversals: {joint_3: 11}
    osc_hz: {joint_3: 0.55}
    gains: {joint_3: 10.4234}
    unit: deg
  - gain: 10.3953
    verdict: stable
    reason: ''
    max_error_deg: 0.5244
    rms_error_deg: 0.235891
    at_limit: 0.0
    reversals: {joint_3: 4}
    osc_hz: {joint_3: 0.2}
    gains: {joint_3: 10.3953}
    unit: deg
  - gain: 7.81759
    verdict: stable
    reason: ''
    max_error_deg: 0.555
    rms_error_deg: 0.233686
    at_limit: 0.0
    reversals: {joint_3: 4}
    osc_hz: {joint_3: 0.2}
    gains: {joint_3: 7.81759}
    unit: deg
- law: torque
  label: torque_pd
  outer: pd
  gain: k_int
  limit: 147.245
  tuned: 110.434
  verified: true
  trials:
  - gain: 1.42857
    verdict: stable
    reason: ''
    max_error_deg: 0.7686
    rms_error_deg: 0.299945
    at_limit: 0.0
    reversals: {joint_3: 2}
    osc_hz: {joint_3: 0.1}
    gains: {joint_3: 1.42857}
    unit: deg
  - gain: 5.71429
    verdict: stable
    reason: ''
    max_error_deg: 0.4464
    rms_error_deg: 0.118615
    at_limit: 0.0
    reversals: {joint_3: 2}
    osc_hz: {joint_3: 0.1}
    gains: {joint_3: 5.71429}
    unit: deg
  - gain: 22.8571
    verdict: stable
    reason: ''
    max_error_deg: 0.2424
    rms_error_deg: 0.0502057
    at_limit: 0.0
    reversals: {joint_3: 2}
    osc_hz: {joint_3: 0.1}
    gains: {joint_3: 22.8571}
    unit: deg
  - gain: 91.4286
    verdict: stable
    reason: ''
    max_error_deg: 0.1212
    rms_error_deg: 0.0278676
    at_limit: 0.0
    reversals: {joint_3: 2}
    osc_hz: {joint_3: 0.1}
    gains: {joint_3: 91.4286}
    unit: deg
  - gain: 365.714
    verdict: unstable
    reason: 'joint_3: command at the effort limit 1200 N·m on 37.5 % of samples'
    max_error_deg: 4.818
    rms_error_deg: 1.98528
    at_limit: 0.375
    reversals: {}
    osc_hz: {}
    gains: {joint_3: 365.714}
    unit: deg
  - gain: 182.857
    verdict: unstable
    reason: 'joint_3: command at the effort limit 1200 N·m on 16.1 % of samples'
    max_error_deg: 5.2596
    rms_error_deg: 1.55266
    at_limit: 0.16129
    reversals: {}
    osc_hz: {}
    gains: {joint_3: 182.857}
    unit: deg
  - gain: 129.3
    verdict: stable
    reason: ''
    max_error_deg: 0.1332
    rms_error_deg: 0.0292474
    at_limit: 0.0
    reversals: {joint_3: 2}
    osc_hz: {joint_3: 0.1}
    gains: {joint_3: 129.3}
    unit: deg
  - gain: 153.764
    verdict: unstable
    reason: 'joint_3: command at the effort limit 1200 N·m on 10.4 % of samples'
    max_error_deg: 6.3102
    rms_error_deg: 2.31979
    at_limit: 0.104167
    reversals: {}
    osc_hz: {}
    gains: {joint_3: 153.764}
    unit: deg
  - gain: 141.002
    verdict: stable
    reason: ''
    max_error_deg: 0.1386
    rms_error_deg: 0.0298426
    at_limit: 0.0
    reversals: {joint_3: 2}
    osc_hz: {joint_3: 0.1}
    gains: {joint_3: 141.002}
    unit: deg
  - gain: 147.245
    verdict: unstable
    reason: 'joint_3: command at the effort limit 1200 N·m on 11.5 % of samples'
    max_error_deg: 5.8524
    rms_error_deg: 2.22754
    at_limit: 0.114504
    reversals: {}
    osc_hz: {}
    gains: {joint_3: 147.245}
    unit: deg
  - gain: 144.09
    verdict: stable
    reason: ''
    max_error_deg: 0.1356
    rms_error_deg: 0.0308796
    at_limit: 0.0
    reversals: {joint_3: 2}
    osc_hz: {joint_3: 0.1}
    gains: {joint_3: 144.09}
    unit: deg
  - gain: 145.659
    verdict: stable
    reason: ''
    max_error_deg: 0.1272
    rms_error_deg: 0.0301273
    at_limit: 0.0
    reversals: {joint_3: 2}
    osc_hz: {joint_3: 0.1}
    gains: {joint_3: 145.659}
    unit: deg
  - gain: 110.434
    verdict: stable
    reason: ''
    max_error_deg: 0.1284
    rms_error_deg: 0.0308292
    at_limit: 0.0
    reversals: {joint_3: 2}
    osc_hz: {joint_3: 0.1}
    gains: {joint_3: 110.434}
    unit: deg
