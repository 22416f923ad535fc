# Fit record of config/titan2_calibrated.yaml (experiments.titan_calibration; not a params file).
command: python -m experiments.titan_calibration --write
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
  - 0.15
  - 0.22
  - 0.3
  time_constant:
  - 0.015
  - 0.03
  - 0.06
chosen: 0.22/0.03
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
    residuals:
      rms_1.5: -0.361429
      max_1.5: -0.294796
      rms_0.5: -0.220888
      max_0.5: -0.336224
      t_track: -0.883333
    cost: 0.574443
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
    residuals:
      rms_1.5: -0.1499
      max_1.5: -0.0896371
      rms_0.5: 0.325419
      max_0.5: -0.0401952
      t_track: -0.865833
    cost: 0.325435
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
    residuals:
      rms_1.5: -0.111254
      max_1.5: 0.192284
      rms_0.5: 0.411974
      max_0.5: 0.250242
      t_track: -0.836667
    cost: 0.456698
  0.22/0.015:
    friction_scale: 0.22
    time_constant: 0.015
    kp: 3003.36
    kd: 333.855
    pi_ki: 15642.1
    pi_verified: true
    pi_rms_1.5: 0.169328
    pi_max_1.5: 0.425858
    pi_t_track: 0.497
    pi_rms_0.5: 0.143165
    pi_max_0.5: 0.319853
    torque_k_int: 102.371
    torque_verified: true
    torque_rms_1.5: 0.0719835
    torque_max_1.5: 0.206151
    torque_t_track: 2.786
    torque_rms_0.5: 0.047823
    torque_max_0.5: 0.134199
    residuals:
      rms_1.5: -0.538741
      max_1.5: -0.458196
      rms_0.5: -0.231533
      max_0.5: -0.286043
      t_track: -0.917167
    cost: 0.845913
  0.22/0.06:
    friction_scale: 0.22
    time_constant: 0.06
    kp: 596.727
    kd: 148.814
    pi_ki: 1948.14
    pi_verified: true
    pi_rms_1.5: 0.641098
    pi_max_1.5: 1.50138
    pi_t_track: 1.491
    pi_rms_0.5: 0.637608
    pi_max_0.5: 0.967077
    torque_k_int: 7.02941
    torque_verified: true
    torque_rms_1.5: 0.343306
    torque_max_1.5: 0.629943
    torque_t_track: 1.169
    torque_rms_0.5: 0.544985
    torque_max_0.5: 0.931527
    residuals:
      rms_1.5: 0.746386
      max_1.5: 0.910156
      rms_0.5: 2.42248
      max_0.5: 1.15865
      t_track: -0.7515
    cost: 8.73755
sensitivity_table: "P + base sensor RMS improvement over PI, % (Table 2.3 / Table 2.4; thesis 77 / 54); K_int of P + base\
  \ sensor in brackets\n friction scale                 tau 15 ms                 tau 30 ms                 tau 60 ms\n  \
  \         0.15                         -            +6 / -6 [9.79]                         -\n           0.22          \
  \ +57 / +67 [102]          +25 / +43 [7.82]          +46 / +15 [7.03]\n            0.3                         -       \
  \     -5 / +6 [7.88]                         -"
