# Sweep record of titan2_circle.yaml (not a params file).
experiment: titan-circle
description: 'thesis Table 2.5: Titan II joints 2-3 draw a 15 mm radius circle at
  0.166 rev/min with tool0 (start on the circle, elbow at 90 deg); PI vs P + base-sensor
  torque loop (and torque_pd: PD + base-sensor torque loop)'
robot: titan2
joints: [joint_2, joint_3]
command: python -m experiments.tuning --experiment titan-circle --candidates
  pi,torque --out /tmp/t5/titan2_circle.pi_torque.yaml; python -m experiments.tuning
  --experiment titan-circle --candidates torque_pd --out /tmp/t5/titan2_circle.torque_pd.yaml;
  then python -m experiments.tuning --merge /tmp/t5/titan2_circle.pi_torque.sweep.yaml
  /tmp/t5/titan2_circle.torque_pd.sweep.yaml
used_by: [titan-circle]
sim_overrides:
  initial_positions: [0.0, -0.3, 0.0, 0.0, 0.0, 0.0]
control_period: 0.007
design_period: 0.007
command_delay: 1
budget_per_controller: 13
test_duration: 120.0
criterion:
  output: encoder position
  motion_frequency_hz: 0.00276667
  amplitude: {joint_2: 0.027281, joint_3: 0.029652}
  divergence_bound: {joint_2: 0.136405, joint_3: 0.14826}
  reversal_hysteresis: {joint_2: 0.0045552, joint_3: 0.0045552}
  oscillation: '>= max(6, 3 x the motion''s own) reversals over the second half'
  oscillation_threshold_reversals: 6
  saturation_fraction: 0.01
outer_loop:
  joint_1: {kp: 1430.95, kd: 225.675, omega: 8.87706, inertia: 18.1587, phase_margin_deg: 30.0,
    gain_margin: 3.74677, crossover: 13.0815}
  joint_2: {kp: 2338.06, kd: 368.735, omega: 8.87706, inertia: 29.67, phase_margin_deg: 30.0,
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
  limit: 1254.23
  tuned: 940.67
  verified: true
  trials:
  - gain: 3340.08
    verdict: unstable
    reason: 'joint_2: structural oscillation, 7 reversals of the encoder position
      in the last 60 s (>= 6: 0.0583 Hz vs the motion''s 0.00277 Hz)'
    max_error_deg: 1.5444
    rms_error_deg: 0.839111
    at_limit: 0.0
    reversals: {joint_2: 7, joint_3: 9}
    osc_hz: {joint_2: 0.0583, joint_3: 0.075}
    gains: {joint_2: 3340.08, joint_3: 2131.54}
    unit: deg
  - gain: 835.02
    verdict: stable
    reason: ''
    max_error_deg: 1.53171
    rms_error_deg: 0.8241
    at_limit: 0.0
    reversals: {joint_2: 3, joint_3: 1}
    osc_hz: {joint_2: 0.025, joint_3: 0.0083}
    gains: {joint_2: 835.02, joint_3: 532.884}
    unit: deg
  - gain: 1670.04
    verdict: stable
    reason: ''
    max_error_deg: 1.53344
    rms_error_deg: 0.672451
    at_limit: 0.0
    reversals: {joint_2: 3, joint_3: 3}
    osc_hz: {joint_2: 0.025, joint_3: 0.025}
    gains: {joint_2: 1670.04, joint_3: 1065.77}
    unit: deg
  - gain: 2361.79
    verdict: unstable
    reason: 'joint_2: structural oscillation, 10 reversals of the encoder position
      in the last 60 s (>= 6: 0.0833 Hz vs the motion''s 0.00277 Hz)'
    max_error_deg: 1.12498
    rms_error_deg: 0.730515
    at_limit: 0.0
    reversals: {joint_2: 10, joint_3: 2}
    osc_hz: {joint_2: 0.0833, joint_3: 0.0167}
    gains: {joint_2: 2361.79, joint_3: 1507.22}
    unit: deg
  - gain: 1986.02
    verdict: unstable
    reason: 'joint_2: structural oscillation, 9 reversals of the encoder position
      in the last 60 s (>= 6: 0.075 Hz vs the motion''s 0.00277 Hz)'
    max_error_deg: 1.33341
    rms_error_deg: 0.673171
    at_limit: 0.0
    reversals: {joint_2: 9, joint_3: 3}
    osc_hz: {joint_2: 0.075, joint_3: 0.025}
    gains: {joint_2: 1986.02, joint_3: 1267.42}
    unit: deg
  - gain: 1821.19
    verdict: unstable
    reason: 'joint_2: structural oscillation, 9 reversals of the encoder position
      in the last 60 s (>= 6: 0.075 Hz vs the motion''s 0.00277 Hz)'
    max_error_deg: 1.40188
    rms_error_deg: 0.724718
    at_limit: 0.0
    reversals: {joint_2: 9, joint_3: 2}
    osc_hz: {joint_2: 0.075, joint_3: 0.0167}
    gains: {joint_2: 1821.19, joint_3: 1162.23}
    unit: deg
  - gain: 1743.98
    verdict: unstable
    reason: 'joint_2: structural oscillation, 7 reversals of the encoder position
      in the last 60 s (>= 6: 0.0583 Hz vs the motion''s 0.00277 Hz)'
    max_error_deg: 1.47237
    rms_error_deg: 0.676716
    at_limit: 0.0
    reversals: {joint_2: 7, joint_3: 2}
    osc_hz: {joint_2: 0.0583, joint_3: 0.0167}
    gains: {joint_2: 1743.98, joint_3: 1112.95}
    unit: deg
  - gain: 1706.61
    verdict: unstable
    reason: 'joint_2: structural oscillation, 8 reversals of the encoder position
      in the last 60 s (>= 6: 0.0667 Hz vs the motion''s 0.00277 Hz)'
    max_error_deg: 1.45814
    rms_error_deg: 0.677376
    at_limit: 0.0
    reversals: {joint_2: 8, joint_3: 4}
    osc_hz: {joint_2: 0.0667, joint_3: 0.0333}
    gains: {joint_2: 1706.61, joint_3: 1089.11}
    unit: deg
  - gain: 1688.23
    verdict: unstable
    reason: 'joint_2: structural oscillation, 7 reversals of the encoder position
      in the last 60 s (>= 6: 0.0583 Hz vs the motion''s 0.00277 Hz)'
    max_error_deg: 1.39869
    rms_error_deg: 0.659786
    at_limit: 0.0
    reversals: {joint_2: 7, joint_3: 0}
    osc_hz: {joint_2: 0.0583, joint_3: 0.0}
    gains: {joint_2: 1688.23, joint_3: 1077.37}
    unit: deg
  - gain: 1679.11
    verdict: unstable
    reason: 'joint_2: structural oscillation, 7 reversals of the encoder position
      in the last 60 s (>= 6: 0.0583 Hz vs the motion''s 0.00277 Hz)'
    max_error_deg: 1.89105
    rms_error_deg: 0.748281
    at_limit: 0.0
    reversals: {joint_2: 7, joint_3: 4}
    osc_hz: {joint_2: 0.0583, joint_3: 0.0333}
    gains: {joint_2: 1679.11, joint_3: 1071.56}
    unit: deg
  - gain: 1674.57
    verdict: unstable
    reason: 'joint_2: structural oscillation, 7 reversals of the encoder position
      in the last 60 s (>= 6: 0.0583 Hz vs the motion''s 0.00277 Hz)'
    max_error_deg: 1.31085
    rms_error_deg: 0.680495
    at_limit: 0.0
    reversals: {joint_2: 7, joint_3: 1}
    osc_hz: {joint_2: 0.0583, joint_3: 0.0083}
    gains: {joint_2: 1674.57, joint_3: 1068.66}
    unit: deg
  - gain: 1672.3
    verdict: unstable
    reason: 'joint_2: structural oscillation, 6 reversals of the encoder position
      in the last 60 s (>= 6: 0.05 Hz vs the motion''s 0.00277 Hz)'
    max_error_deg: 1.5711
    rms_error_deg: 0.76854
    at_limit: 0.0
    reversals: {joint_2: 6, joint_3: 3}
    osc_hz: {joint_2: 0.05, joint_3: 0.025}
    gains: {joint_2: 1672.3, joint_3: 1067.21}
    unit: deg
  - gain: 1254.23
    verdict: unstable
    reason: 'joint_2: structural oscillation, 6 reversals of the encoder position
      in the last 60 s (>= 6: 0.05 Hz vs the motion''s 0.00277 Hz)'
    max_error_deg: 1.27271
    rms_error_deg: 0.67079
    at_limit: 0.0
    reversals: {joint_2: 6, joint_3: 1}
    osc_hz: {joint_2: 0.05, joint_3: 0.0083}
    gains: {joint_2: 1254.23, joint_3: 800.409}
    unit: deg
  - gain: 940.67
    verdict: stable
    reason: ''
    max_error_deg: 1.42631
    rms_error_deg: 0.705734
    at_limit: 0.0
    reversals: {joint_2: 1, joint_3: 1}
    osc_hz: {joint_2: 0.0083, joint_3: 0.0083}
    gains: {joint_2: 940.67, joint_3: 600.307}
    unit: deg
- law: torque
  label: torque
  outer: p
  gain: k_int
  limit: 0.683077
  tuned: 0.512308
  verified: true
  trials:
  - gain: 1.42857
    verdict: unstable
    reason: 'joint_2: structural oscillation, 16 reversals of the encoder position
      in the last 60 s (>= 6: 0.133 Hz vs the motion''s 0.00277 Hz)'
    max_error_deg: 1.27245
    rms_error_deg: 0.786124
    at_limit: 0.0
    reversals: {joint_2: 16, joint_3: 10}
    osc_hz: {joint_2: 0.1333, joint_3: 0.0833}
    gains: {joint_2: 1.42857, joint_3: 1.42857}
    unit: deg
  - gain: 0.357143
    verdict: stable
    reason: ''
    max_error_deg: 1.20982
    rms_error_deg: 0.675185
    at_limit: 0.0
    reversals: {joint_2: 1, joint_3: 1}
    osc_hz: {joint_2: 0.0083, joint_3: 0.0083}
    gains: {joint_2: 0.357143, joint_3: 0.357143}
    unit: deg
  - gain: 0.714286
    verdict: unstable
    reason: 'joint_2: structural oscillation, 6 reversals of the encoder position
      in the last 60 s (>= 6: 0.05 Hz vs the motion''s 0.00277 Hz)'
    max_error_deg: 1.41186
    rms_error_deg: 0.666443
    at_limit: 0.0
    reversals: {joint_2: 6, joint_3: 3}
    osc_hz: {joint_2: 0.05, joint_3: 0.025}
    gains: {joint_2: 0.714286, joint_3: 0.714286}
    unit: deg
  - gain: 0.505076
    verdict: stable
    reason: ''
    max_error_deg: 1.09695
    rms_error_deg: 0.693407
    at_limit: 0.0
    reversals: {joint_2: 4, joint_3: 2}
    osc_hz: {joint_2: 0.0333, joint_3: 0.0167}
    gains: {joint_2: 0.505076, joint_3: 0.505076}
    unit: deg
  - gain: 0.60064
    verdict: stable
    reason: ''
    max_error_deg: 1.44479
    rms_error_deg: 0.757654
    at_limit: 0.0
    reversals: {joint_2: 5, joint_3: 4}
    osc_hz: {joint_2: 0.0417, joint_3: 0.0333}
    gains: {joint_2: 0.60064, joint_3: 0.60064}
    unit: deg
  - gain: 0.655003
    verdict: stable
    reason: ''
    max_error_deg: 1.59878
    rms_error_deg: 0.745507
    at_limit: 0.0
    reversals: {joint_2: 3, joint_3: 3}
    osc_hz: {joint_2: 0.025, joint_3: 0.025}
    gains: {joint_2: 0.655003, joint_3: 0.655003}
    unit: deg
  - gain: 0.684002
    verdict: unstable
    reason: 'joint_2: structural oscillation, 7 reversals of the encoder position
      in the last 60 s (>= 6: 0.0583 Hz vs the motion''s 0.00277 Hz)'
    max_error_deg: 1.53344
    rms_error_deg: 0.807791
    at_limit: 0.0
    reversals: {joint_2: 7, joint_3: 4}
    osc_hz: {joint_2: 0.0583, joint_3: 0.0333}
    gains: {joint_2: 0.684002, joint_3: 0.684002}
    unit: deg
  - gain: 0.669346
    verdict: stable
    reason: ''
    max_error_deg: 1.46535
    rms_error_deg: 0.741425
    at_limit: 0.0
    reversals: {joint_2: 5, joint_3: 3}
    osc_hz: {joint_2: 0.0417, joint_3: 0.025}
    gains: {joint_2: 0.669346, joint_3: 0.669346}
    unit: deg
  - gain: 0.676634
    verdict: stable
    reason: ''
    max_error_deg: 1.51987
    rms_error_deg: 0.72892
    at_limit: 0.0
    reversals: {joint_2: 5, joint_3: 3}
    osc_hz: {joint_2: 0.0417, joint_3: 0.025}
    gains: {joint_2: 0.676634, joint_3: 0.676634}
    unit: deg
  - gain: 0.680308
    verdict: stable
    reason: ''
    max_error_deg: 1.50844
    rms_error_deg: 0.730339
    at_limit: 0.0
    reversals: {joint_2: 5, joint_3: 3}
    osc_hz: {joint_2: 0.0417, joint_3: 0.025}
    gains: {joint_2: 0.680308, joint_3: 0.680308}
    unit: deg
  - gain: 0.682153
    verdict: stable
    reason: ''
    max_error_deg: 1.50284
    rms_error_deg: 0.736284
    at_limit: 0.0
    reversals: {joint_2: 4, joint_3: 3}
    osc_hz: {joint_2: 0.0333, joint_3: 0.025}
    gains: {joint_2: 0.682153, joint_3: 0.682153}
    unit: deg
  - gain: 0.683077
    verdict: unstable
    reason: 'joint_2: structural oscillation, 6 reversals of the encoder position
      in the last 60 s (>= 6: 0.05 Hz vs the motion''s 0.00277 Hz)'
    max_error_deg: 1.4208
    rms_error_deg: 0.818053
    at_limit: 0.0
    reversals: {joint_2: 6, joint_3: 5}
    osc_hz: {joint_2: 0.05, joint_3: 0.0417}
    gains: {joint_2: 0.683077, joint_3: 0.683077}
    unit: deg
  - gain: 0.512308
    verdict: stable
    reason: ''
    max_error_deg: 1.18709
    rms_error_deg: 0.709089
    at_limit: 0.0
    reversals: {joint_2: 4, joint_3: 2}
    osc_hz: {joint_2: 0.0333, joint_3: 0.0167}
    gains: {joint_2: 0.512308, joint_3: 0.512308}
    unit: deg
- law: torque
  label: torque_pd
  outer: pd
  gain: k_int
  limit: 2.99578
  tuned: 2.24684
  verified: true
  trials:
  - gain: 1.42857
    verdict: stable
    reason: ''
    max_error_deg: 0.722175
    rms_error_deg: 0.34597
    at_limit: 0.0
    reversals: {joint_2: 4, joint_3: 1}
    osc_hz: {joint_2: 0.0333, joint_3: 0.0083}
    gains: {joint_2: 1.42857, joint_3: 1.42857}
    unit: deg
  - gain: 5.71429
    verdict: unstable
    reason: 'joint_2: structural oscillation, 11 reversals of the encoder position
      in the last 60 s (>= 6: 0.0917 Hz vs the motion''s 0.00277 Hz)'
    max_error_deg: 0.557662
    rms_error_deg: 0.264469
    at_limit: 0.0
    reversals: {joint_2: 11, joint_3: 6}
    osc_hz: {joint_2: 0.0917, joint_3: 0.05}
    gains: {joint_2: 5.71429, joint_3: 5.71429}
    unit: deg
  - gain: 2.85714
    verdict: stable
    reason: ''
    max_error_deg: 0.617782
    rms_error_deg: 0.327125
    at_limit: 0.0
    reversals: {joint_2: 2, joint_3: 3}
    osc_hz: {joint_2: 0.0167, joint_3: 0.025}
    gains: {joint_2: 2.85714, joint_3: 2.85714}
    unit: deg
  - gain: 4.04061
    verdict: unstable
    reason: 'joint_2: structural oscillation, 11 reversals of the encoder position
      in the last 60 s (>= 6: 0.0917 Hz vs the motion''s 0.00277 Hz)'
    max_error_deg: 0.688754
    rms_error_deg: 0.295893
    at_limit: 0.0
    reversals: {joint_2: 11, joint_3: 3}
    osc_hz: {joint_2: 0.0917, joint_3: 0.025}
    gains: {joint_2: 4.04061, joint_3: 4.04061}
    unit: deg
  - gain: 3.39773
    verdict: unstable
    reason: 'joint_2: structural oscillation, 10 reversals of the encoder position
      in the last 60 s (>= 6: 0.0833 Hz vs the motion''s 0.00277 Hz)'
    max_error_deg: 0.724519
    rms_error_deg: 0.271116
    at_limit: 0.0
    reversals: {joint_2: 10, joint_3: 2}
    osc_hz: {joint_2: 0.0833, joint_3: 0.0167}
    gains: {joint_2: 3.39773, joint_3: 3.39773}
    unit: deg
  - gain: 3.11574
    verdict: unstable
    reason: 'joint_2: structural oscillation, 9 reversals of the encoder position
      in the last 60 s (>= 6: 0.075 Hz vs the motion''s 0.00277 Hz)'
    max_error_deg: 0.814119
    rms_error_deg: 0.280341
    at_limit: 0.0
    reversals: {joint_2: 9, joint_3: 4}
    osc_hz: {joint_2: 0.075, joint_3: 0.0333}
    gains: {joint_2: 3.11574, joint_3: 3.11574}
    unit: deg
  - gain: 2.98364
    verdict: stable
    reason: ''
    max_error_deg: 0.80097
    rms_error_deg: 0.345436
    at_limit: 0.0
    reversals: {joint_2: 5, joint_3: 5}
    osc_hz: {joint_2: 0.0417, joint_3: 0.0417}
    gains: {joint_2: 2.98364, joint_3: 2.98364}
    unit: deg
  - gain: 3.04897
    verdict: unstable
    reason: 'joint_2: structural oscillation, 10 reversals of the encoder position
      in the last 60 s (>= 6: 0.0833 Hz vs the motion''s 0.00277 Hz)'
    max_error_deg: 0.80605
    rms_error_deg: 0.326039
    at_limit: 0.0
    reversals: {joint_2: 10, joint_3: 5}
    osc_hz: {joint_2: 0.0833, joint_3: 0.0417}
    gains: {joint_2: 3.04897, joint_3: 3.04897}
    unit: deg
  - gain: 3.01613
    verdict: unstable
    reason: 'joint_2: structural oscillation, 8 reversals of the encoder position
      in the last 60 s (>= 6: 0.0667 Hz vs the motion''s 0.00277 Hz)'
    max_error_deg: 0.745097
    rms_error_deg: 0.298427
    at_limit: 0.0
    reversals: {joint_2: 8, joint_3: 3}
    osc_hz: {joint_2: 0.0667, joint_3: 0.025}
    gains: {joint_2: 3.01613, joint_3: 3.01613}
    unit: deg
  - gain: 2.99984
    verdict: unstable
    reason: 'joint_2: structural oscillation, 6 reversals of the encoder position
      in the last 60 s (>= 6: 0.05 Hz vs the motion''s 0.00277 Hz)'
    max_error_deg: 0.750459
    rms_error_deg: 0.326292
    at_limit: 0.0
    reversals: {joint_2: 6, joint_3: 4}
    osc_hz: {joint_2: 0.05, joint_3: 0.0333}
    gains: {joint_2: 2.99984, joint_3: 2.99984}
    unit: deg
  - gain: 2.99173
    verdict: stable
    reason: ''
    max_error_deg: 0.807045
    rms_error_deg: 0.34424
    at_limit: 0.0
    reversals: {joint_2: 5, joint_3: 4}
    osc_hz: {joint_2: 0.0417, joint_3: 0.0333}
    gains: {joint_2: 2.99173, joint_3: 2.99173}
    unit: deg
  - gain: 2.99578
    verdict: unstable
    reason: 'joint_2: structural oscillation, 7 reversals of the encoder position
      in the last 60 s (>= 6: 0.0583 Hz vs the motion''s 0.00277 Hz)'
    max_error_deg: 0.749428
    rms_error_deg: 0.316604
    at_limit: 0.0
    reversals: {joint_2: 7, joint_3: 3}
    osc_hz: {joint_2: 0.0583, joint_3: 0.025}
    gains: {joint_2: 2.99578, joint_3: 2.99578}
    unit: deg
  - gain: 2.24684
    verdict: stable
    reason: ''
    max_error_deg: 0.83125
    rms_error_deg: 0.204588
    at_limit: 0.0
    reversals: {joint_2: 2, joint_3: 1}
    osc_hz: {joint_2: 0.0167, joint_3: 0.0083}
    gains: {joint_2: 2.24684, joint_3: 2.24684}
    unit: deg
