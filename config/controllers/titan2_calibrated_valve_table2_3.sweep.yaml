# Sweep record of titan2_calibrated_valve_table2_3.yaml (not a params file).
experiment: table2_3_calibrated_valve
description: 'thesis Table 2.3: Titan II joint 3, 1.5 deg triangular wave at 0.1 Hz;
  PI, P + base-sensor torque loop (and torque_pd: PD + base-sensor torque loop) --
  on the valve-calibrated stand-in (config/titan2_calibrated_valve.yaml)'
robot: titan2
joints: [joint_3]
command: python -m experiments.tuning --experiment table2_3_calibrated_valve --candidates
  pi,torque --out runs/tcalv/titan2_calibrated_valve_table2_3.pi_torque.yaml; python
  -m experiments.tuning --experiment table2_3_calibrated_valve --candidates torque_pd
  --out runs/tcalv/titan2_calibrated_valve_table2_3.torque_pd.yaml; then python -m
  experiments.tuning --experiment table2_3_calibrated_valve --merge runs/tcalv/titan2_calibrated_valve_table2_3.pi_torque.sweep.yaml
  runs/tcalv/titan2_calibrated_valve_table2_3.torque_pd.sweep.yaml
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
  limit: 51191.5
  tuned: 38393.6
  verified: true
  trials:
  - gain: 2131.54
    verdict: stable
    reason: ''
    max_error_deg: 2.346
    rms_error_deg: 1.33037
    at_limit: 0.0
    reversals: {joint_3: 1}
    osc_hz: {joint_3: 0.05}
    gains: {joint_3: 2131.54}
    unit: deg
  - gain: 8526.15
    verdict: stable
    reason: ''
    max_error_deg: 1.26
    rms_error_deg: 0.56582
    at_limit: 0.0
    reversals: {joint_3: 2}
    osc_hz: {joint_3: 0.1}
    gains: {joint_3: 8526.15}
    unit: deg
  - gain: 34104.6
    verdict: stable
    reason: ''
    max_error_deg: 0.732
    rms_error_deg: 0.312622
    at_limit: 0.0
    reversals: {joint_3: 2}
    osc_hz: {joint_3: 0.1}
    gains: {joint_3: 34104.6}
    unit: deg
  - gain: 136418.0
    verdict: unstable
    reason: 'joint_3: command at the effort limit 1200 N·m on 2.5 % of samples'
    max_error_deg: 4.3302
    rms_error_deg: 1.69208
    at_limit: 0.0253593
    reversals: {}
    osc_hz: {}
    gains: {joint_3: 136418.0}
    unit: deg
  - gain: 68209.2
    verdict: unstable
    reason: 'joint_3: structural oscillation, 15 reversals of the encoder position
      in the last 10 s (>= 6: 0.75 Hz vs the motion''s 0.1 Hz)'
    max_error_deg: 1.122
    rms_error_deg: 0.622698
    at_limit: 0.0
    reversals: {joint_3: 15}
    osc_hz: {joint_3: 0.75}
    gains: {joint_3: 68209.2}
    unit: deg
  - gain: 48231.2
    verdict: stable
    reason: ''
    max_error_deg: 0.6876
    rms_error_deg: 0.326168
    at_limit: 0.0
    reversals: {joint_3: 4}
    osc_hz: {joint_3: 0.2}
    gains: {joint_3: 48231.2}
    unit: deg
  - gain: 57356.9
    verdict: unstable
    reason: 'joint_3: structural oscillation, 14 reversals of the encoder position
      in the last 10 s (>= 6: 0.7 Hz vs the motion''s 0.1 Hz)'
    max_error_deg: 1.1316
    rms_error_deg: 0.625661
    at_limit: 0.0
    reversals: {joint_3: 14}
    osc_hz: {joint_3: 0.7}
    gains: {joint_3: 57356.9}
    unit: deg
  - gain: 52596.5
    verdict: unstable
    reason: 'joint_3: structural oscillation, 6 reversals of the encoder position
      in the last 10 s (>= 6: 0.3 Hz vs the motion''s 0.1 Hz)'
    max_error_deg: 0.7344
    rms_error_deg: 0.366263
    at_limit: 0.0
    reversals: {joint_3: 6}
    osc_hz: {joint_3: 0.3}
    gains: {joint_3: 52596.5}
    unit: deg
  - gain: 50366.6
    verdict: stable
    reason: ''
    max_error_deg: 0.675
    rms_error_deg: 0.289133
    at_limit: 0.0
    reversals: {joint_3: 2}
    osc_hz: {joint_3: 0.1}
    gains: {joint_3: 50366.6}
    unit: deg
  - gain: 51469.4
    verdict: unstable
    reason: 'joint_3: structural oscillation, 6 reversals of the encoder position
      in the last 10 s (>= 6: 0.3 Hz vs the motion''s 0.1 Hz)'
    max_error_deg: 0.813
    rms_error_deg: 0.354021
    at_limit: 0.0
    reversals: {joint_3: 6}
    osc_hz: {joint_3: 0.3}
    gains: {joint_3: 51469.4}
    unit: deg
  - gain: 50915.0
    verdict: stable
    reason: ''
    max_error_deg: 0.6708
    rms_error_deg: 0.319008
    at_limit: 0.0
    reversals: {joint_3: 4}
    osc_hz: {joint_3: 0.2}
    gains: {joint_3: 50915.0}
    unit: deg
  - gain: 51191.5
    verdict: unstable
    reason: 'joint_3: structural oscillation, 6 reversals of the encoder position
      in the last 10 s (>= 6: 0.3 Hz vs the motion''s 0.1 Hz)'
    max_error_deg: 0.675
    rms_error_deg: 0.336666
    at_limit: 0.0
    reversals: {joint_3: 6}
    osc_hz: {joint_3: 0.3}
    gains: {joint_3: 51191.5}
    unit: deg
  - gain: 38393.6
    verdict: stable
    reason: ''
    max_error_deg: 0.7326
    rms_error_deg: 0.312504
    at_limit: 0.0
    reversals: {joint_3: 2}
    osc_hz: {joint_3: 0.1}
    gains: {joint_3: 38393.6}
    unit: deg
- law: torque
  label: torque
  outer: p
  gain: k_int
  limit: 969.316
  tuned: 726.987
  verified: true
  trials:
  - gain: 1.42857
    verdict: stable
    reason: ''
    max_error_deg: 2.3334
    rms_error_deg: 1.32357
    at_limit: 0.0
    reversals: {joint_3: 1}
    osc_hz: {joint_3: 0.05}
    gains: {joint_3: 1.42857}
    unit: deg
  - gain: 5.71429
    verdict: stable
    reason: ''
    max_error_deg: 1.245
    rms_error_deg: 0.558178
    at_limit: 0.0
    reversals: {joint_3: 2}
    osc_hz: {joint_3: 0.1}
    gains: {joint_3: 5.71429}
    unit: deg
  - gain: 22.8571
    verdict: stable
    reason: ''
    max_error_deg: 0.7158
    rms_error_deg: 0.300371
    at_limit: 0.0
    reversals: {joint_3: 2}
    osc_hz: {joint_3: 0.1}
    gains: {joint_3: 22.8571}
    unit: deg
  - gain: 91.4286
    verdict: stable
    reason: ''
    max_error_deg: 0.5706
    rms_error_deg: 0.241267
    at_limit: 0.0
    reversals: {joint_3: 5}
    osc_hz: {joint_3: 0.25}
    gains: {joint_3: 91.4286}
    unit: deg
  - gain: 365.714
    verdict: stable
    reason: ''
    max_error_deg: 0.3282
    rms_error_deg: 0.113294
    at_limit: 0.0
    reversals: {joint_3: 2}
    osc_hz: {joint_3: 0.1}
    gains: {joint_3: 365.714}
    unit: deg
  - gain: 1462.86
    verdict: unstable
    reason: 'joint_3: command at the effort limit 1200 N·m on 15.2 % of samples'
    max_error_deg: 0.9102
    rms_error_deg: 0.363809
    at_limit: 0.151515
    reversals: {}
    osc_hz: {}
    gains: {joint_3: 1462.86}
    unit: deg
  - gain: 731.429
    verdict: stable
    reason: ''
    max_error_deg: 0.273
    rms_error_deg: 0.0859456
    at_limit: 0.0
    reversals: {joint_3: 2}
    osc_hz: {joint_3: 0.1}
    gains: {joint_3: 731.429}
    unit: deg
  - gain: 1034.4
    verdict: unstable
    reason: 'joint_3: structural oscillation, 20 reversals of the encoder position
      in the last 10 s (>= 6: 1 Hz vs the motion''s 0.1 Hz)'
    max_error_deg: 0.4788
    rms_error_deg: 0.134006
    at_limit: 0.00140007
    reversals: {joint_3: 20}
    osc_hz: {joint_3: 1.0}
    gains: {joint_3: 1034.4}
    unit: deg
  - gain: 869.82
    verdict: stable
    reason: ''
    max_error_deg: 0.3054
    rms_error_deg: 0.0765578
    at_limit: 0.0
    reversals: {joint_3: 2}
    osc_hz: {joint_3: 0.1}
    gains: {joint_3: 869.82}
    unit: deg
  - gain: 948.546
    verdict: stable
    reason: ''
    max_error_deg: 0.4284
    rms_error_deg: 0.0927797
    at_limit: 0.0
    reversals: {joint_3: 2}
    osc_hz: {joint_3: 0.1}
    gains: {joint_3: 948.546}
    unit: deg
  - gain: 990.541
    verdict: unstable
    reason: 'joint_3: structural oscillation, 14 reversals of the encoder position
      in the last 10 s (>= 6: 0.7 Hz vs the motion''s 0.1 Hz)'
    max_error_deg: 0.5928
    rms_error_deg: 0.12776
    at_limit: 0.000350018
    reversals: {joint_3: 14}
    osc_hz: {joint_3: 0.7}
    gains: {joint_3: 990.541}
    unit: deg
  - gain: 969.316
    verdict: unstable
    reason: 'joint_3: structural oscillation, 6 reversals of the encoder position
      in the last 10 s (>= 6: 0.3 Hz vs the motion''s 0.1 Hz)'
    max_error_deg: 0.5046
    rms_error_deg: 0.0971399
    at_limit: 0.000350018
    reversals: {joint_3: 6}
    osc_hz: {joint_3: 0.3}
    gains: {joint_3: 969.316}
    unit: deg
  - gain: 726.987
    verdict: stable
    reason: ''
    max_error_deg: 0.2652
    rms_error_deg: 0.0832787
    at_limit: 0.0
    reversals: {joint_3: 2}
    osc_hz: {joint_3: 0.1}
    gains: {joint_3: 726.987}
    unit: deg
- law: torque
  label: torque_pd
  outer: pd
  gain: k_int
  limit: 601.876
  tuned: 451.407
  verified: true
  trials:
  - gain: 1.42857
    verdict: stable
    reason: ''
    max_error_deg: 2.1264
    rms_error_deg: 1.17437
    at_limit: 0.0
    reversals: {joint_3: 1}
    osc_hz: {joint_3: 0.05}
    gains: {joint_3: 1.42857}
    unit: deg
  - gain: 5.71429
    verdict: stable
    reason: ''
    max_error_deg: 1.1142
    rms_error_deg: 0.49531
    at_limit: 0.0
    reversals: {joint_3: 2}
    osc_hz: {joint_3: 0.1}
    gains: {joint_3: 5.71429}
    unit: deg
  - gain: 22.8571
    verdict: stable
    reason: ''
    max_error_deg: 0.5568
    rms_error_deg: 0.17621
    at_limit: 0.0
    reversals: {joint_3: 2}
    osc_hz: {joint_3: 0.1}
    gains: {joint_3: 22.8571}
    unit: deg
  - gain: 91.4286
    verdict: stable
    reason: ''
    max_error_deg: 0.2784
    rms_error_deg: 0.062761
    at_limit: 0.0
    reversals: {joint_3: 2}
    osc_hz: {joint_3: 0.1}
    gains: {joint_3: 91.4286}
    unit: deg
  - gain: 365.714
    verdict: stable
    reason: ''
    max_error_deg: 0.15
    rms_error_deg: 0.0408252
    at_limit: 0.0
    reversals: {joint_3: 2}
    osc_hz: {joint_3: 0.1}
    gains: {joint_3: 365.714}
    unit: deg
  - gain: 1462.86
    verdict: unstable
    reason: 'joint_3: command at the effort limit 1200 N·m on 37.0 % of samples'
    max_error_deg: 0.816
    rms_error_deg: 0.39825
    at_limit: 0.37037
    reversals: {}
    osc_hz: {}
    gains: {joint_3: 1462.86}
    unit: deg
  - gain: 731.429
    verdict: unstable
    reason: 'joint_3: command at the effort limit 1200 N·m on 15.0 % of samples'
    max_error_deg: 0.6726
    rms_error_deg: 0.282596
    at_limit: 0.15
    reversals: {}
    osc_hz: {}
    gains: {joint_3: 731.429}
    unit: deg
  - gain: 517.198
    verdict: stable
    reason: ''
    max_error_deg: 0.1806
    rms_error_deg: 0.0473632
    at_limit: 0.0
    reversals: {joint_3: 2}
    osc_hz: {joint_3: 0.1}
    gains: {joint_3: 517.198}
    unit: deg
  - gain: 615.056
    verdict: unstable
    reason: 'joint_3: structural oscillation, 12 reversals of the encoder position
      in the last 10 s (>= 6: 0.6 Hz vs the motion''s 0.1 Hz)'
    max_error_deg: 0.309
    rms_error_deg: 0.0746328
    at_limit: 0.00105005
    reversals: {joint_3: 12}
    osc_hz: {joint_3: 0.6}
    gains: {joint_3: 615.056}
    unit: deg
  - gain: 564.009
    verdict: stable
    reason: ''
    max_error_deg: 0.1776
    rms_error_deg: 0.0491732
    at_limit: 0.0
    reversals: {joint_3: 2}
    osc_hz: {joint_3: 0.1}
    gains: {joint_3: 564.009}
    unit: deg
  - gain: 588.979
    verdict: stable
    reason: ''
    max_error_deg: 0.2466
    rms_error_deg: 0.0557057
    at_limit: 0.0
    reversals: {joint_3: 4}
    osc_hz: {joint_3: 0.2}
    gains: {joint_3: 588.979}
    unit: deg
  - gain: 601.876
    verdict: unstable
    reason: 'joint_3: structural oscillation, 14 reversals of the encoder position
      in the last 10 s (>= 6: 0.7 Hz vs the motion''s 0.1 Hz)'
    max_error_deg: 0.4272
    rms_error_deg: 0.068866
    at_limit: 0.000350018
    reversals: {joint_3: 14}
    osc_hz: {joint_3: 0.7}
    gains: {joint_3: 601.876}
    unit: deg
  - gain: 451.407
    verdict: stable
    reason: ''
    max_error_deg: 0.1368
    rms_error_deg: 0.0442759
    at_limit: 0.0
    reversals: {joint_3: 2}
    osc_hz: {joint_3: 0.1}
    gains: {joint_3: 451.407}
    unit: deg
