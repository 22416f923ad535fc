# Sweep record of puma550_circle.yaml (not a params file).
experiment: puma-circle
description: 'thesis Fig 2.13: PUMA joints 2-3 draw a 2 mm radius circle at 1 mm/s
  with tool0 (start on the circle, elbow at 90 deg); PID vs PD + base-sensor torque
  loop'
robot: puma550
joints: [joint_2, joint_3]
command: python -m experiments.tuning --experiment puma-circle
used_by: [puma-circle]
sim_overrides:
  initial_positions: [-3.1416, 0.0, 0.0, 0.0, 0.0]
control_period: 0.008
design_period: 0.008
command_delay: 1
budget_per_controller: 13
test_duration: 25.1327
criterion:
  output: encoder position
  motion_frequency_hz: 0.0795775
  amplitude: {joint_2: 0.00463183, joint_3: 0.00616501}
  divergence_bound: {joint_2: 0.0231591, joint_3: 0.0308251}
  reversal_hysteresis: {joint_2: 0.00030369, joint_3: 0.00030369}
  oscillation: '>= max(6, 3 x the motion''s own) reversals over the second half'
  oscillation_threshold_reversals: 6
  saturation_fraction: 0.01
outer_loop:
  joint_1: {kp: 2800.95, kd: 153.389, omega: 25.5646, inertia: 4.28576, phase_margin_deg: 30.0,
    gain_margin: 2.30637, crossover: 41.1318}
  joint_2: {kp: 4440.11, kd: 243.155, omega: 25.5646, inertia: 6.79385, phase_margin_deg: 30.0,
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
  limit: 87608.0
  tuned: 65706.0
  verified: true
  trials:
  - gain: 5550.13
    verdict: stable
    reason: ''
    max_error_deg: 0.392615
    rms_error_deg: 0.160221
    at_limit: 0.0
    reversals: {joint_2: 2, joint_3: 2}
    osc_hz: {joint_2: 0.0796, joint_3: 0.0796}
    gains: {joint_2: 5550.13, joint_3: 952.324}
    unit: deg
  - gain: 22200.5
    verdict: stable
    reason: ''
    max_error_deg: 0.191106
    rms_error_deg: 0.0600051
    at_limit: 0.0
    reversals: {joint_2: 2, joint_3: 2}
    osc_hz: {joint_2: 0.0796, joint_3: 0.0796}
    gains: {joint_2: 22200.5, joint_3: 3809.29}
    unit: deg
  - gain: 88802.1
    verdict: unstable
    reason: 'joint_3: structural oscillation, 6 reversals of the encoder position
      in the last 12.57 s (>= 6: 0.239 Hz vs the motion''s 0.0796 Hz)'
    max_error_deg: 0.12673
    rms_error_deg: 0.0604257
    at_limit: 0.0
    reversals: {joint_2: 2, joint_3: 6}
    osc_hz: {joint_2: 0.0796, joint_3: 0.2387}
    gains: {joint_2: 88802.1, joint_3: 15237.2}
    unit: deg
  - gain: 44401.1
    verdict: stable
    reason: ''
    max_error_deg: 0.0951943
    rms_error_deg: 0.0420831
    at_limit: 0.0
    reversals: {joint_2: 2, joint_3: 2}
    osc_hz: {joint_2: 0.0796, joint_3: 0.0796}
    gains: {joint_2: 44401.1, joint_3: 7618.59}
    unit: deg
  - gain: 62792.6
    verdict: stable
    reason: ''
    max_error_deg: 0.12494
    rms_error_deg: 0.0418565
    at_limit: 0.0
    reversals: {joint_2: 2, joint_3: 2}
    osc_hz: {joint_2: 0.0796, joint_3: 0.0796}
    gains: {joint_2: 62792.6, joint_3: 10774.3}
    unit: deg
  - gain: 74673.4
    verdict: stable
    reason: ''
    max_error_deg: 0.120439
    rms_error_deg: 0.0504463
    at_limit: 0.0
    reversals: {joint_2: 2, joint_3: 2}
    osc_hz: {joint_2: 0.0796, joint_3: 0.0796}
    gains: {joint_2: 74673.4, joint_3: 12812.9}
    unit: deg
  - gain: 81431.9
    verdict: stable
    reason: ''
    max_error_deg: 0.123361
    rms_error_deg: 0.0496244
    at_limit: 0.0
    reversals: {joint_2: 2, joint_3: 2}
    osc_hz: {joint_2: 0.0796, joint_3: 0.0796}
    gains: {joint_2: 81431.9, joint_3: 13972.6}
    unit: deg
  - gain: 85037.2
    verdict: stable
    reason: ''
    max_error_deg: 0.115523
    rms_error_deg: 0.051261
    at_limit: 0.0
    reversals: {joint_2: 2, joint_3: 2}
    osc_hz: {joint_2: 0.0796, joint_3: 0.0796}
    gains: {joint_2: 85037.2, joint_3: 14591.2}
    unit: deg
  - gain: 86899.3
    verdict: stable
    reason: ''
    max_error_deg: 0.120183
    rms_error_deg: 0.0569766
    at_limit: 0.0
    reversals: {joint_2: 2, joint_3: 2}
    osc_hz: {joint_2: 0.0796, joint_3: 0.0796}
    gains: {joint_2: 86899.3, joint_3: 14910.7}
    unit: deg
  - gain: 87845.6
    verdict: unstable
    reason: 'joint_3: structural oscillation, 6 reversals of the encoder position
      in the last 12.57 s (>= 6: 0.239 Hz vs the motion''s 0.0796 Hz)'
    max_error_deg: 0.129891
    rms_error_deg: 0.061071
    at_limit: 0.0
    reversals: {joint_2: 2, joint_3: 6}
    osc_hz: {joint_2: 0.0796, joint_3: 0.2387}
    gains: {joint_2: 87845.6, joint_3: 15073.0}
    unit: deg
  - gain: 87371.2
    verdict: stable
    reason: ''
    max_error_deg: 0.121904
    rms_error_deg: 0.0544307
    at_limit: 0.0
    reversals: {joint_2: 2, joint_3: 2}
    osc_hz: {joint_2: 0.0796, joint_3: 0.0796}
    gains: {joint_2: 87371.2, joint_3: 14991.6}
    unit: deg
  - gain: 87608.0
    verdict: unstable
    reason: 'joint_3: structural oscillation, 6 reversals of the encoder position
      in the last 12.57 s (>= 6: 0.239 Hz vs the motion''s 0.0796 Hz)'
    max_error_deg: 0.123448
    rms_error_deg: 0.0610411
    at_limit: 0.0
    reversals: {joint_2: 2, joint_3: 6}
    osc_hz: {joint_2: 0.0796, joint_3: 0.2387}
    gains: {joint_2: 87608.0, joint_3: 15032.3}
    unit: deg
  - gain: 65706.0
    verdict: stable
    reason: ''
    max_error_deg: 0.094989
    rms_error_deg: 0.0422154
    at_limit: 0.0
    reversals: {joint_2: 2, joint_3: 2}
    osc_hz: {joint_2: 0.0796, joint_3: 0.0796}
    gains: {joint_2: 65706.0, joint_3: 11274.2}
    unit: deg
- law: torque
  label: torque
  outer: pd
  gain: k_int
  limit: 78.2858
  tuned: 58.7143
  verified: true
  trials:
  - gain: 1.25
    verdict: stable
    reason: ''
    max_error_deg: 0.381015
    rms_error_deg: 0.158312
    at_limit: 0.0
    reversals: {joint_2: 2, joint_3: 2}
    osc_hz: {joint_2: 0.0796, joint_3: 0.0796}
    gains: {joint_2: 1.25, joint_3: 1.25}
    unit: deg
  - gain: 5.0
    verdict: stable
    reason: ''
    max_error_deg: 0.204525
    rms_error_deg: 0.0623361
    at_limit: 0.0
    reversals: {joint_2: 2, joint_3: 2}
    osc_hz: {joint_2: 0.0796, joint_3: 0.0796}
    gains: {joint_2: 5.0, joint_3: 5.0}
    unit: deg
  - gain: 20.0
    verdict: stable
    reason: ''
    max_error_deg: 0.0745561
    rms_error_deg: 0.0273094
    at_limit: 0.0
    reversals: {joint_2: 2, joint_3: 2}
    osc_hz: {joint_2: 0.0796, joint_3: 0.0796}
    gains: {joint_2: 20.0, joint_3: 20.0}
    unit: deg
  - gain: 80.0
    verdict: unstable
    reason: 'joint_2: command at the effort limit 186.4 N·m on 16.1 % of samples'
    max_error_deg: 1.33616
    rms_error_deg: 0.465905
    at_limit: 0.160976
    reversals: {}
    osc_hz: {}
    gains: {joint_2: 80.0, joint_3: 80.0}
    unit: deg
  - gain: 40.0
    verdict: stable
    reason: ''
    max_error_deg: 0.0608897
    rms_error_deg: 0.0217621
    at_limit: 0.0
    reversals: {joint_2: 2, joint_3: 2}
    osc_hz: {joint_2: 0.0796, joint_3: 0.0796}
    gains: {joint_2: 40.0, joint_3: 40.0}
    unit: deg
  - gain: 56.5685
    verdict: stable
    reason: ''
    max_error_deg: 0.0503375
    rms_error_deg: 0.0190494
    at_limit: 0.0
    reversals: {joint_2: 2, joint_3: 2}
    osc_hz: {joint_2: 0.0796, joint_3: 0.0796}
    gains: {joint_2: 56.5685, joint_3: 56.5685}
    unit: deg
  - gain: 67.2717
    verdict: stable
    reason: ''
    max_error_deg: 0.0549162
    rms_error_deg: 0.0193168
    at_limit: 0.0
    reversals: {joint_2: 2, joint_3: 2}
    osc_hz: {joint_2: 0.0796, joint_3: 0.0796}
    gains: {joint_2: 67.2717, joint_3: 67.2717}
    unit: deg
  - gain: 73.3603
    verdict: stable
    reason: ''
    max_error_deg: 0.050152
    rms_error_deg: 0.0182869
    at_limit: 0.0
    reversals: {joint_2: 2, joint_3: 2}
    osc_hz: {joint_2: 0.0796, joint_3: 0.0796}
    gains: {joint_2: 73.3603, joint_3: 73.3603}
    unit: deg
  - gain: 76.6083
    verdict: stable
    reason: ''
    max_error_deg: 0.050152
    rms_error_deg: 0.0182998
    at_limit: 0.0
    reversals: {joint_2: 2, joint_3: 2}
    osc_hz: {joint_2: 0.0796, joint_3: 0.0796}
    gains: {joint_2: 76.6083, joint_3: 76.6083}
    unit: deg
  - gain: 78.2858
    verdict: unstable
    reason: 'joint_3: structural oscillation, 6 reversals of the encoder position
      in the last 12.57 s (>= 6: 0.239 Hz vs the motion''s 0.0796 Hz)'
    max_error_deg: 0.0548912
    rms_error_deg: 0.0180182
    at_limit: 0.0
    reversals: {joint_2: 2, joint_3: 6}
    osc_hz: {joint_2: 0.0796, joint_3: 0.2387}
    gains: {joint_2: 78.2858, joint_3: 78.2858}
    unit: deg
  - gain: 77.4425
    verdict: stable
    reason: ''
    max_error_deg: 0.050152
    rms_error_deg: 0.0168873
    at_limit: 0.0
    reversals: {joint_2: 2, joint_3: 4}
    osc_hz: {joint_2: 0.0796, joint_3: 0.1592}
    gains: {joint_2: 77.4425, joint_3: 77.4425}
    unit: deg
  - gain: 77.863
    verdict: stable
    reason: ''
    max_error_deg: 0.0548912
    rms_error_deg: 0.0183329
    at_limit: 0.0
    reversals: {joint_2: 2, joint_3: 2}
    osc_hz: {joint_2: 0.0796, joint_3: 0.0796}
    gains: {joint_2: 77.863, joint_3: 77.863}
    unit: deg
  - gain: 58.7143
    verdict: stable
    reason: ''
    max_error_deg: 0.0488353
    rms_error_deg: 0.01952
    at_limit: 0.0
    reversals: {joint_2: 2, joint_3: 2}
    osc_hz: {joint_2: 0.0796, joint_3: 0.0796}
    gains: {joint_2: 58.7143, joint_3: 58.7143}
    unit: deg
