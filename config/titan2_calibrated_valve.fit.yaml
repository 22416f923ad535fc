# Fit record of config/titan2_calibrated_valve.yaml (experiments.titan_calibration; not a params file).
command: python -m experiments.titan_calibration --valve --write --cache runs/titan_calibration_valve.json
thesis_pi:
  rms_1.5: 0.3671
  max_1.5: 0.786
  rms_0.5: 0.1863
  max_0.5: 0.448
  t_track: 6.0
thesis_torque:
  rms_1.5: 0.0861
  max_1.5: 0.346
  rms_0.5: 0.0845
  max_0.5: 0.252
time_weight: 0.5
grid:
  friction_scale:
  - 0.22
  - 0.5
  - 0.8
  - 1.0
  valve_damping:
  - 0.0
  - 1500.0
  - 4000.0
chosen: 1/0.03/1500
points:
  0.15/0.03:
    friction_scale: 0.15
    time_constant: 0.03
    kp: 1492.08
    kd: 235.315
    pi_ki: 6274.55
    pi_verified: true
    pi_rms_1.5: 0.234419
    pi_max_1.5: 0.55429
    pi_t_track: 0.7
    pi_rms_0.5: 0.145149
    pi_max_0.5: 0.297371
    torque_k_int: 9.78751
    torque_verified: true
    torque_rms_1.5: 0.219836
    torque_max_1.5: 0.57636
    torque_t_track: 0.56
    torque_rms_0.5: 0.15394
    torque_max_0.5: 0.373411
    valve_damping: 0.0
    residuals:
      rms_1.5: -0.36143
      max_1.5: -0.294796
      rms_0.5: -0.220886
      max_0.5: -0.336225
      t_track: -0.883333
    cost: 0.574444
  0.22/0.03:
    friction_scale: 0.22
    time_constant: 0.03
    kp: 1492.08
    kd: 235.315
    pi_ki: 6411.95
    pi_verified: true
    pi_rms_1.5: 0.312072
    pi_max_1.5: 0.715545
    pi_t_track: 0.805
    pi_rms_0.5: 0.246926
    pi_max_0.5: 0.429993
    torque_k_int: 7.81759
    torque_verified: true
    torque_rms_1.5: 0.233686
    torque_max_1.5: 0.555997
    torque_t_track: 0.679
    torque_rms_0.5: 0.141431
    torque_max_0.5: 0.366958
    valve_damping: 0.0
    residuals:
      rms_1.5: -0.149899
      max_1.5: -0.0896374
      rms_0.5: 0.325421
      max_0.5: -0.0401942
      t_track: -0.865833
    cost: 0.325436
  0.3/0.03:
    friction_scale: 0.3
    time_constant: 0.03
    kp: 1492.08
    kd: 235.315
    pi_ki: 5121.42
    pi_verified: true
    pi_rms_1.5: 0.326259
    pi_max_1.5: 0.937135
    pi_t_track: 0.98
    pi_rms_0.5: 0.263051
    pi_max_0.5: 0.560109
    torque_k_int: 7.88135
    torque_verified: true
    torque_rms_1.5: 0.341917
    torque_max_1.5: 0.698848
    torque_t_track: 0.756
    torque_rms_0.5: 0.246439
    torque_max_0.5: 0.549944
    valve_damping: 0.0
    residuals:
      rms_1.5: -0.111253
      max_1.5: 0.192284
      rms_0.5: 0.411975
      max_0.5: 0.250243
      t_track: -0.836667
    cost: 0.456698
  0.5/0.03/1500:
    friction_scale: 0.5
    time_constant: 0.03
    valve_damping: 1500.0
    kp: 1492.08
    kd: 235.315
    pi_ki: 41417.5
    pi_verified: true
    pi_rms_1.5: 0.244909
    pi_max_1.5: 0.640294
    pi_t_track: 0.693
    pi_rms_0.5: 0.0993047
    pi_max_0.5: 0.229792
    torque_k_int: 42.3194
    torque_verified: true
    torque_rms_1.5: 0.184731
    torque_max_1.5: 0.433677
    torque_t_track: 0.63
    torque_rms_0.5: 0.140418
    torque_max_0.5: 0.286946
    residuals:
      rms_1.5: -0.332855
      max_1.5: -0.185377
      rms_0.5: -0.466964
      max_0.5: -0.487072
      t_track: -0.8845
    cost: 0.796036
  0.5/0.03/4000:
    friction_scale: 0.5
    time_constant: 0.03
    valve_damping: 4000.0
    kp: 1492.08
    kd: 235.315
    pi_ki: 70033.9
    pi_verified: true
    pi_rms_1.5: 0.229584
    pi_max_1.5: 0.514295
    pi_t_track: 0.728
    pi_rms_0.5: 0.104113
    pi_max_0.5: 0.254134
    torque_k_int: 29.462
    torque_verified: true
    torque_rms_1.5: 0.238445
    torque_max_1.5: 0.547307
    torque_t_track: 0.987
    torque_rms_0.5: 0.0932409
    torque_max_0.5: 0.211335
    residuals:
      rms_1.5: -0.374601
      max_1.5: -0.34568
      rms_0.5: -0.441155
      max_0.5: -0.432737
      t_track: -0.878667
    cost: 0.834714
  0.8/0.03/1500:
    friction_scale: 0.8
    time_constant: 0.03
    valve_damping: 1500.0
    kp: 1492.08
    kd: 235.315
    pi_ki: 43251.2
    pi_verified: true
    pi_rms_1.5: 0.314715
    pi_max_1.5: 0.676048
    pi_t_track: 0.763
    pi_rms_0.5: 0.121126
    pi_max_0.5: 0.241104
    torque_k_int: 742.906
    torque_verified: true
    torque_rms_1.5: 0.0718492
    torque_max_1.5: 0.200884
    torque_t_track: 0.679
    torque_rms_0.5: 0.0459405
    torque_max_0.5: 0.18756
    residuals:
      rms_1.5: -0.1427
      max_1.5: -0.139888
      rms_0.5: -0.349835
      max_0.5: -0.461821
      t_track: -0.872833
    cost: 0.566055
  1/0.03/1500:
    friction_scale: 1.0
    time_constant: 0.03
    valve_damping: 1500.0
    kp: 1492.08
    kd: 235.315
    pi_ki: 38393.6
    pi_verified: true
    pi_rms_1.5: 0.312504
    pi_max_1.5: 0.723901
    pi_t_track: 0.854
    pi_rms_0.5: 0.181509
    pi_max_0.5: 0.37088
    torque_k_int: 726.987
    torque_verified: true
    torque_rms_1.5: 0.0832787
    torque_max_1.5: 0.284282
    torque_t_track: 1.407
    torque_rms_0.5: 0.0448835
    torque_max_0.5: 0.174054
    residuals:
      rms_1.5: -0.148723
      max_1.5: -0.0790061
      rms_0.5: -0.0257151
      max_0.5: -0.172142
      t_track: -0.857667
    cost: 0.242553
sensitivity_table: "P + base sensor RMS improvement over PI, % (Table 2.3 / Table 2.4; thesis 77 / 54); K_int of P + base\
  \ sensor in brackets\n friction scale                 tau 15 ms                 tau 30 ms                 tau 60 ms\n  \
  \         0.15                         -            +6 / -6 [9.79]                         -\n           0.22          \
  \               -          +25 / +43 [7.82]                         -\n            0.3                         -       \
  \     -5 / +6 [7.88]                         -"
valve_sensitivity_table: "P + base sensor RMS improvement over PI, % (Table 2.3 / Table 2.4; thesis 77 / 54), valve tau 30\
  \ ms; K_int of P + base sensor in brackets\n friction scale                     B_v 0                  B_v 1500        \
  \          B_v 4000\n           0.22          +25 / +43 [7.82]                         -                         -\n   \
  \         0.5                         -          +25 / -41 [42.3]           -4 / +10 [29.5]\n            0.8           \
  \              -           +77 / +62 [743]                         -\n              1                         -        \
  \   +73 / +75 [727]                         -"
