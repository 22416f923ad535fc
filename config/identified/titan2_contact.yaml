# basesense identification (inertial parameters), thesis chapter 4.3.
# robot: /work/wt/contact/src/arm_description/urdf/titan2.urdf
# data: arm_sim titan2 excitation (experiments.contact_ident)
# Base parameters: phi_b = K phi, each a combination of standard parameters (per link: m, m*c (link
# frame), inertia about the link origin) that the data determine; 'expression' is the readable form,
# 'coefficients' the exact one. They are valid for motions of the moving joints with the fixed joints
# at the angles listed under data.fixed_joints.
# Grouped parameters suffice for: the base wrench, and the torques of the joints marked true under
# 'determined' (their proximal chain is covered by the experiment), for such motions.
# They do not suffice for: the joints marked false (e.g. a wrist held during the experiment), poses
# with a fixed joint at another angle, or anything needing the individual link values.
# 'links' is one physically plausible standard realisation (the URDF prior moved the least onto the
# identified base parameters): exact where the grouped parameters suffice, the prior elsewhere.
# 'sensor.offset' is the identified sensor offset where it is separable (Fx, Fy, Mz); on Fz, Mx, My
# it is grouped with the total mass and the pedestal's first moments and only the group is known.
kind: inertial
created: '2026-12-22T03:43:01'
robot:
  name: titan2
  urdf: /work/wt/contact/src/arm_description/urdf/titan2.urdf
data:
  source: /tmp/tmpk2umfs7u/titan2_excitation.csv
  samples: 4286
  time_span:
  - 0.007
  - 30.002
  duration: 29.994999999999997
  sample_period: 0.006999999999999673
  moving_joints:
  - joint_1
  - joint_2
  - joint_3
  - joint_4
  - joint_5
  - joint_6
  fixed_joints: {}
  static_pass: null
  velocity: central differences of positions
  residual_autocorrelation_samples:
    fx: 135.6314184124229
    fy: 3.285339183414102
    fz: 241.32827832981914
    mx: 123.00178900971535
    my: 244.36473205826326
    mz: 3.0254756645377685
method:
  regressor: w = G(q) phi - d/dt(H(q, qdot) phi) from the URDF; filtered form ((w)_l)_d = ((G)_l - l (H - (H)_l))_d phi (eqs 4.19-4.28), no accelerations
  structure: full
  gravity_and_offset: gravity and offset columns in the regression
  filter:
    l: 1.0
    d: 50.0
    sampling: sensor
    wrench_delay: 0.0
    sensor_bandwidth: 30.0
    discretisation: sensor's first-order filter, then l and d; first-order hold
  solver: weighted least squares (QR), eq 4.34
  std: residual covariance per axis, inflated by the residual autocorrelation time
condition_number: 1569.952781792396
condition_number_scaled: 431.52165343970125
residual_rms:
  filtered:
    fx: 0.2612746115767939
    fy: 0.37152444534095463
    fz: 1.8154224957671268
    mx: 0.5233354696099712
    my: 2.098982085296028
    mz: 0.4509766990396618
base_parameters:
- name: m_base_ft_sensor
  expression: (m_base_ft_sensor + m_link_1 + m_link_2 + m_link_3 + m_link_4 + m_link_5 + m_link_6) - 0.10194*offset_fz
  coefficients:
    m_base_ft_sensor: 1.0
    m_link_1: 1.0
    m_link_2: 1.0
    m_link_3: 1.0
    m_link_4: 1.0
    m_link_5: 1.0
    m_link_6: 1.0
    offset_fz: -0.101936799185
  value: 76.98533173515926
  std: 0.045109503249332626
  least_squares: 76.98535967090379
- name: m_base_ft_sensor*cx_base_ft_sensor
  expression: m_base_ft_sensor*cx_base_ft_sensor + 0.10194*offset_my
  coefficients:
    m_base_ft_sensor*cx_base_ft_sensor: 1.0
    offset_my: 0.101936799185
  value: 0.06609742418212507
  std: 0.056814675849627794
  least_squares: 0.05972896299269583
- name: m_base_ft_sensor*cy_base_ft_sensor
  expression: m_base_ft_sensor*cy_base_ft_sensor - 0.10194*offset_mx
  coefficients:
    m_base_ft_sensor*cy_base_ft_sensor: 1.0
    offset_mx: -0.101936799185
  value: 0.03690737715631797
  std: 0.061729614803126616
  least_squares: 0.042873879388943284
- name: m_link_1*cx_link_1
  expression: m_link_1*cx_link_1
  coefficients:
    m_link_1*cx_link_1: 1.0
  value: -0.2384674960314144
  std: 0.19786446676232997
  least_squares: -0.1917360073728675
- name: m_link_1*cy_link_1
  expression: (m_link_1*cy_link_1 + m_link_2*cy_link_2 + m_link_3*cy_link_3 + m_link_4*cy_link_4)
  coefficients:
    m_link_1*cy_link_1: 1.0
    m_link_2*cy_link_2: 1.0
    m_link_3*cy_link_3: 1.0
    m_link_4*cy_link_4: 1.0
  value: -0.02741027010586483
  std: 0.061289898411611615
  least_squares: -0.032334508377041986
- name: Ixz_link_1
  expression: Ixz_link_1
  coefficients:
    Ixz_link_1: 1.0
  value: 0.09378768843741872
  std: 0.23996149439766265
  least_squares: 0.10312164813744129
- name: Iyz_link_1
  expression: Iyz_link_1 - 0.25*(m_link_2*cy_link_2 + m_link_3*cy_link_3 + m_link_4*cy_link_4)
  coefficients:
    Iyz_link_1: 1.0
    m_link_2*cy_link_2: -0.25
    m_link_3*cy_link_3: -0.25
    m_link_4*cy_link_4: -0.25
  value: 0.22626978078887122
  std: 0.5784883647823724
  least_squares: -0.04135046954633214
- name: Izz_link_1
  expression: (Izz_link_1 + Izz_link_2 + Izz_link_3 + Izz_link_4 + Izz_link_5) + 0.3025*(m_link_3 + m_link_4 + m_link_5 + m_link_6)
  coefficients:
    Izz_link_1: 1.0
    Izz_link_2: 1.0
    m_link_3: 0.3025
    Izz_link_3: 1.0
    m_link_4: 0.3025
    Izz_link_4: 1.0
    m_link_5: 0.3025
    Izz_link_5: 1.0
    m_link_6: 0.3025
  value: 11.055306373993341
  std: 1.732205889994918
  least_squares: 10.285993513714246
- name: m_link_2*cx_link_2
  expression: m_link_2*cx_link_2 - 0.55*(m_link_3 + m_link_4 + m_link_5 + m_link_6)
  coefficients:
    m_link_2*cx_link_2: 1.0
    m_link_3: -0.55
    m_link_4: -0.55
    m_link_5: -0.55
    m_link_6: -0.55
  value: -21.84411840277042
  std: 0.31466196151599646
  least_squares: -21.83123404241855
- name: m_link_2*cz_link_2
  expression: m_link_2*cz_link_2
  coefficients:
    m_link_2*cz_link_2: 1.0
  value: -0.2819314292470846
  std: 0.1490423263089803
  least_squares: -0.23837682286812964
- name: Ixx_link_2
  expression: Ixx_link_2 - Izz_link_2 - 0.3025*(m_link_3 + m_link_4 + m_link_5 + m_link_6)
  coefficients:
    Ixx_link_2: 1.0
    Izz_link_2: -1.0
    m_link_3: -0.3025
    m_link_4: -0.3025
    m_link_5: -0.3025
    m_link_6: -0.3025
  value: -10.58449082603237
  std: 2.225796383971205
  least_squares: -10.895514289757415
- name: Ixy_link_2
  expression: Ixy_link_2 + 0.55*(m_link_3*cy_link_3 + m_link_4*cy_link_4)
  coefficients:
    Ixy_link_2: 1.0
    m_link_3*cy_link_3: 0.55
    m_link_4*cy_link_4: 0.55
  value: 0.18707686365031415
  std: 0.14129634205072075
  least_squares: 0.21917758402970144
- name: Iyy_link_2
  expression: Iyy_link_2 + 0.3025*(m_link_3 + m_link_4 + m_link_5 + m_link_6)
  coefficients:
    Iyy_link_2: 1.0
    m_link_3: 0.3025
    m_link_4: 0.3025
    m_link_5: 0.3025
    m_link_6: 0.3025
  value: 10.834773745897262
  std: 1.4938210816965931
  least_squares: 8.817420700045954
- name: Ixz_link_2
  expression: Ixz_link_2
  coefficients:
    Ixz_link_2: 1.0
  value: 0.22614913991045518
  std: 0.6391813401692091
  least_squares: 0.2754529370702813
- name: Iyz_link_2
  expression: Iyz_link_2
  coefficients:
    Iyz_link_2: 1.0
  value: 0.017847406886564793
  std: 0.0890695609484218
  least_squares: 0.03685133328022974
- name: m_link_3*cx_link_3
  expression: m_link_3*cx_link_3
  coefficients:
    m_link_3*cx_link_3: 1.0
  value: 0.3153006762638847
  std: 0.056797993120536266
  least_squares: 0.3201351773921137
- name: m_link_3*cz_link_3
  expression: m_link_3*cz_link_3 - 0.8*(m_link_4 + m_link_5 + m_link_6)
  coefficients:
    m_link_3*cz_link_3: 1.0
    m_link_4: -0.8
    m_link_5: -0.8
    m_link_6: -0.8
  value: -18.004001945955864
  std: 0.21454094922659275
  least_squares: -18.056265616365963
- name: Ixx_link_3
  expression: Ixx_link_3 - Izz_link_3 + 0.64*(m_link_4 + m_link_5 + m_link_6)
  coefficients:
    Ixx_link_3: 1.0
    Izz_link_3: -1.0
    m_link_4: 0.64
    m_link_5: 0.64
    m_link_6: 0.64
  value: 12.685219461645648
  std: 1.7400170245249262
  least_squares: 12.789672764903623
- name: Ixy_link_3
  expression: Ixy_link_3
  coefficients:
    Ixy_link_3: 1.0
  value: -0.02406487648499637
  std: 0.03175455729351907
  least_squares: -0.021320511049669456
- name: Iyy_link_3
  expression: Iyy_link_3 + 0.64*(m_link_4 + m_link_5 + m_link_6)
  coefficients:
    Iyy_link_3: 1.0
    m_link_4: 0.64
    m_link_5: 0.64
    m_link_6: 0.64
  value: 13.005738452475041
  std: 0.5714805513839101
  least_squares: 13.277852906030178
- name: Ixz_link_3
  expression: Ixz_link_3
  coefficients:
    Ixz_link_3: 1.0
  value: 0.36379705142255314
  std: 0.2543567268551269
  least_squares: 0.43610054665221876
- name: Iyz_link_3
  expression: Iyz_link_3 + 0.8*m_link_4*cy_link_4
  coefficients:
    Iyz_link_3: 1.0
    m_link_4*cy_link_4: 0.8
  value: 0.008588006139850475
  std: 0.1040336943684456
  least_squares: -0.012487648687538443
- name: m_link_4*cx_link_4
  expression: (m_link_4*cx_link_4 + m_link_5*cx_link_5)
  coefficients:
    m_link_4*cx_link_4: 1.0
    m_link_5*cx_link_5: 1.0
  value: -0.6475164491907781
  std: 0.11909736144812257
  least_squares: -0.7137975183501089
- name: m_link_4*cz_link_4
  expression: m_link_4*cz_link_4 - 0.16*(m_link_5 + m_link_6)
  coefficients:
    m_link_4*cz_link_4: 1.0
    m_link_5: -0.16
    m_link_6: -0.16
  value: -1.9224826897310743
  std: 0.024496977039885653
  least_squares: -1.9351373882486733
- name: Ixx_link_4
  expression: Ixx_link_4 - (Izz_link_4 + Izz_link_5) + 0.0256*(m_link_5 + m_link_6)
  coefficients:
    Ixx_link_4: 1.0
    Izz_link_4: -1.0
    m_link_5: 0.0256
    Izz_link_5: -1.0
    m_link_6: 0.0256
  value: 0.2335633963201259
  std: 0.923749436340974
  least_squares: 0.8772744830160847
- name: Ixy_link_4
  expression: Ixy_link_4
  coefficients:
    Ixy_link_4: 1.0
  value: -0.003266830490148718
  std: 0.03551928253274917
  least_squares: -0.003520605677561616
- name: Iyy_link_4
  expression: (Iyy_link_4 + Izz_link_5) + 0.0256*(m_link_5 + m_link_6)
  coefficients:
    Iyy_link_4: 1.0
    m_link_5: 0.0256
    Izz_link_5: 1.0
    m_link_6: 0.0256
  value: 0.32791348524206276
  std: 0.8693865662168812
  least_squares: -0.5774628900566788
- name: Ixz_link_4
  expression: Ixz_link_4 + 0.16*m_link_5*cx_link_5
  coefficients:
    Ixz_link_4: 1.0
    m_link_5*cx_link_5: 0.16
  value: -0.048033893970615645
  std: 0.06886297776813384
  least_squares: -0.033322319041365914
- name: Iyz_link_4
  expression: Iyz_link_4
  coefficients:
    Iyz_link_4: 1.0
  value: 0.02850290384570472
  std: 0.04298764730339895
  least_squares: 0.03634722651274112
- name: m_link_5*cy_link_5
  expression: m_link_5*cy_link_5
  coefficients:
    m_link_5*cy_link_5: 1.0
  value: -0.0013882583199720134
  std: 0.10022635714318308
  least_squares: -0.011199837846534949
- name: m_link_5*cz_link_5
  expression: (m_link_5*cz_link_5 + m_link_6*cz_link_6) - 0.14*m_link_6
  coefficients:
    m_link_5*cz_link_5: 1.0
    m_link_6: -0.14
    m_link_6*cz_link_6: 1.0
  value: -1.4183705547295933
  std: 0.005341352232419394
  least_squares: -1.4173916225040506
- name: Ixx_link_5
  expression: (Ixx_link_5 + Iyy_link_6) + 0.0196*m_link_6 - 0.28*m_link_6*cz_link_6
  coefficients:
    Ixx_link_5: 1.0
    m_link_6: 0.0196
    m_link_6*cz_link_6: -0.28
    Iyy_link_6: 1.0
  value: 0.34879902050941314
  std: 0.054475023941500486
  least_squares: 0.3355119648809976
- name: Ixy_link_5
  expression: Ixy_link_5
  coefficients:
    Ixy_link_5: 1.0
  value: -0.00014188999586061071
  std: 0.08398107273170462
  least_squares: -0.056997019078632576
- name: Iyy_link_5
  expression: (Iyy_link_5 + Iyy_link_6) - Izz_link_5 + 0.0196*m_link_6 - 0.28*m_link_6*cz_link_6
  coefficients:
    Iyy_link_5: 1.0
    Izz_link_5: -1.0
    m_link_6: 0.0196
    m_link_6*cz_link_6: -0.28
    Iyy_link_6: 1.0
  value: 0.3487415509495071
  std: 0.863553661378886
  least_squares: 0.9246975114080738
- name: Ixz_link_5
  expression: Ixz_link_5
  coefficients:
    Ixz_link_5: 1.0
  value: -0.05519022608976822
  std: 0.1988894073675514
  least_squares: 0.003443693905629645
- name: Iyz_link_5
  expression: Iyz_link_5
  coefficients:
    Iyz_link_5: 1.0
  value: -0.0004958563056558437
  std: 0.17056836861171204
  least_squares: -0.0539952336773571
- name: m_link_6*cx_link_6
  expression: m_link_6*cx_link_6
  coefficients:
    m_link_6*cx_link_6: 1.0
  value: 0.6297595972319127
  std: 0.11985813971277659
  least_squares: 0.6902102019007784
- name: m_link_6*cy_link_6
  expression: m_link_6*cy_link_6
  coefficients:
    m_link_6*cy_link_6: 1.0
  value: 0.006407090882405772
  std: 0.10077135443973366
  least_squares: 0.01559011495762967
- name: Ixx_link_6
  expression: Ixx_link_6 - Iyy_link_6
  coefficients:
    Ixx_link_6: 1.0
    Iyy_link_6: -1.0
  value: -0.042380373553379834
  std: 0.05399496346314066
  least_squares: -0.027607093419478583
- name: Ixy_link_6
  expression: Ixy_link_6
  coefficients:
    Ixy_link_6: 1.0
  value: 0.0009555118095468819
  std: 0.08352916176539543
  least_squares: 0.0569129591140409
- name: Ixz_link_6
  expression: Ixz_link_6
  coefficients:
    Ixz_link_6: 1.0
  value: -0.025258451071769553
  std: 0.20821852171735408
  least_squares: -0.09264387025696154
- name: Iyz_link_6
  expression: Iyz_link_6
  coefficients:
    Iyz_link_6: 1.0
  value: 0.008993313465608313
  std: 0.16931846439199916
  least_squares: 0.05165790831298089
- name: Izz_link_6
  expression: Izz_link_6
  coefficients:
    Izz_link_6: 1.0
  value: 0.05249605362160559
  std: 0.8635774973833478
  least_squares: 0.620069121884954
- name: offset_fx
  expression: offset_fx
  coefficients:
    offset_fx: 1.0
  value: 0.06379058209317115
  std: 0.04775705293930141
  least_squares: 0.0640308072266072
- name: offset_fy
  expression: offset_fy
  coefficients:
    offset_fy: 1.0
  value: 0.0019317017618990277
  std: 0.01057312167035323
  least_squares: 0.002088364093586641
- name: offset_mz
  expression: offset_mz
  coefficients:
    offset_mz: 1.0
  value: -0.021629289996319946
  std: 0.012332680851140221
  least_squares: -0.021659584081710825
unidentifiable:
- m_base_ft_sensor*cz_base_ft_sensor
- Ixx_base_ft_sensor
- Ixy_base_ft_sensor
- Iyy_base_ft_sensor
- Ixz_base_ft_sensor
- Iyz_base_ft_sensor
- Izz_base_ft_sensor
- m_link_1*cz_link_1
- Ixx_link_1
- Ixy_link_1
- Iyy_link_1
determined:
  torque:
    joint_1: true
    joint_2: true
    joint_3: true
    joint_4: true
    joint_5: true
    joint_6: true
fit:
  method: 'weighted least squares constrained to physical links: every link''s pseudo-inertia positive definite (LMI, Wensing, Kim and Slotine
    2017); no prior in the fit'
  solver: cvxpy clarabel (semidefinite program)
  constraints_active: true
  delta_chi2: 6.146481765539196
  delta_chi2_per_parameter: 0.13361916881606947
  least_squares_values:
  - 76.98535967090379
  - 0.05972896299269583
  - 0.042873879388943284
  - -0.1917360073728675
  - -0.032334508377041986
  - 0.10312164813744129
  - -0.04135046954633214
  - 10.285993513714246
  - -21.83123404241855
  - -0.23837682286812964
  - -10.895514289757415
  - 0.21917758402970144
  - 8.817420700045954
  - 0.2754529370702813
  - 0.03685133328022974
  - 0.3201351773921137
  - -18.056265616365963
  - 12.789672764903623
  - -0.021320511049669456
  - 13.277852906030178
  - 0.43610054665221876
  - -0.012487648687538443
  - -0.7137975183501089
  - -1.9351373882486733
  - 0.8772744830160847
  - -0.003520605677561616
  - -0.5774628900566788
  - -0.033322319041365914
  - 0.03634722651274112
  - -0.011199837846534949
  - -1.4173916225040506
  - 0.3355119648809976
  - -0.056997019078632576
  - 0.9246975114080738
  - 0.003443693905629645
  - -0.0539952336773571
  - 0.6902102019007784
  - 0.01559011495762967
  - -0.027607093419478583
  - 0.0569129591140409
  - -0.09264387025696154
  - 0.05165790831298089
  - 0.620069121884954
  - 0.0640308072266072
  - 0.002088364093586641
  - -0.021659584081710825
  min_pseudo_inertia_eigenvalue: 8.340446631017788e-07
  residual_rms:
    least_squares:
      fx: 0.2612746115768013
      fy: 0.3715244453406998
      fz: 1.8154224957502445
      mx: 0.5233354696188735
      my: 2.0989820853052823
      mz: 0.45097669903993476
    consistent:
      fx: 0.2599236909471242
      fy: 0.3714638252378875
      fz: 1.8153252784639904
      mx: 0.5412963355642586
      my: 2.1624657672504854
      mz: 0.4507360118582417
  loss_increase: 0.019901295299269803
validation:
  source: /tmp/tmpk2umfs7u/titan2_excitation.csv
  samples: 4286
  rms_error:
    fx: 0.2599236909471242
    fy: 0.3714638252378875
    fz: 1.8153252784639904
    mx: 0.5412963355642586
    my: 2.1624657672504854
    mz: 0.4507360118582417
  rms_measured_motion:
    fx: 8.097025215211495
    fy: 18.259620072986653
    fz: 32.92093560604028
    mx: 15.134981652984361
    my: 32.70833564218615
    mz: 21.46213612426823
  relative_rms_error:
    fx: 0.03210113393976073
    fy: 0.020343458612670284
    fz: 0.055141971060230666
    mx: 0.03576458485217418
    my: 0.06611359840827263
    mz: 0.02100145154463789
  'on': identification data (no --validate)
sensor:
  offset:
  - 0.06379058209317115
  - 0.0019317017618990277
  - 26537.09619453108
  - -0.3620556609091714
  - 0.6484055069883661
  - -0.021629289996319946
  calibration_matrix:
  - 1.0
  - 0.0
  - 0.0
  - 0.0
  - 0.0
  - 0.0
  - 0.0
  - 1.0
  - 0.0
  - 0.0
  - 0.0
  - 0.0
  - 0.0
  - 0.0
  - 1.0
  - 0.0
  - 0.0
  - 0.0
  - 0.0
  - 0.0
  - 0.0
  - 1.0
  - 0.0
  - 0.0
  - 0.0
  - 0.0
  - 0.0
  - 0.0
  - 1.0
  - 0.0
  - 0.0
  - 0.0
  - 0.0
  - 0.0
  - 0.0
  - 1.0
links:
  base_ft_sensor:
    mass: 0.02810633178308386
    com:
    - 3.708154207039262e-05
    - 2.070553392559904e-05
    - 1.4434487215770748
    inertia:
    - 0.037348337984454756
    - 1.3079977810793819e-11
    - 6.304153705290227e-07
    - 0.037348337963117165
    - 3.520103564759357e-07
    - 0.07385170256682837
  link_1:
    mass: 537.2245364384775
    com:
    - -0.0004438879460203574
    - -4.246358713726902e-05
    - 0.05389450851485142
    inertia:
    - 89.82211438851243
    - -0.00020174181548835652
    - 0.08093559994203836
    - 89.8216292420518
    - 0.22389086604430156
    - 0.0007640345164818688
  link_2:
    mass: 2210.8080898961803
    com:
    - -0.0014143849854094956
    - -0.00018306234855019137
    - -0.00012752415306220636
    inertia:
    - 0.1277436124067704
    - -0.03241557507715481
    - 0.2265478994908973
    - 0.5358635555190238
    - 0.017899017916132878
    - 0.4133961541944447
  link_3:
    mass: 16.145203128790858
    com:
    - 0.019529062208057713
    - 0.03635354034063284
    - -0.2288709895488161
    inertia:
    - 0.5537707351654075
    - -0.012602580631008421
    - 0.29163387364062693
    - 0.7067973646115137
    - 0.023709433821016396
    - 0.1551773083411694
  link_4:
    mass: 7.934698451619262
    com:
    - -0.06214523012523189
    - -0.023544355522730515
    - -0.04162322968205441
    inertia:
    - 0.1200827317576873
    - 0.00834297741988607
    - -0.0028032809508435202
    - 0.012926020435506877
    - 0.03627884578413047
    - 0.108534265993011
  link_5:
    mass: 1.5101137982206927
    com:
    - -0.10225241840880896
    - -0.0009193070890470262
    - -0.3574144476738864
    inertia:
    - 5.301005421409766e-05
    - 6.277473267777786e-08
    - -8.6477420159492e-07
    - 4.996235135490412e-05
    - 3.272750056309507e-07
    - 5.186938561672905e-05
  link_6:
    mass: 8.441227411913598
    com:
    - 0.07460521633892911
    - 0.0007590236075577197
    - 0.03591166749354906
    inertia:
    - 0.021994098601941407
    - 0.0014335142109319448
    - -0.0026427338151057272
    - 0.01739598429555303
    - 0.009223402782978219
    - 0.0055078374953663675
realisation:
  method: physically consistent fit (every link's pseudo-inertia positive definite (LMI, Wensing, Kim and Slotine 2017); no prior in the fit),
    the links nearest the URDF among those with its base parameters
  max_base_parameter_mismatch: 0.0
consistency:
  base_ft_sensor:
    mass_positive: true
    inertia_positive_definite: true
    triangle_inequalities: true
    principal_moments:
    - 0.037348337956799774
    - 0.03734833797649035
    - 0.0738517025811102
  link_1:
    mass_positive: true
    inertia_positive_definite: true
    triangle_inequalities: true
    principal_moments:
    - 0.0001330303621926987
    - 89.82218731730585
    - 89.82218731741267
  link_2:
    mass_positive: true
    inertia_positive_definite: true
    triangle_inequalities: true
    principal_moments:
    - 0.00019813017425646118
    - 0.5383779194150895
    - 0.5384272725308928
  link_3:
    mass_positive: true
    inertia_positive_definite: true
    triangle_inequalities: true
    principal_moments:
    - 0.0002264038922124012
    - 0.7076621855760473
    - 0.7078568186498307
  link_4:
    mass_positive: true
    inertia_positive_definite: true
    triangle_inequalities: true
    principal_moments:
    - 7.309244839881252e-05
    - 0.12072720380191908
    - 0.12074272193588728
  link_5:
    mass_positive: true
    inertia_positive_definite: true
    triangle_inequalities: true
    principal_moments:
    - 4.98926800622049e-05
    - 5.14706017821992e-05
    - 5.347850934132676e-05
  link_6:
    mass_positive: true
    inertia_positive_definite: true
    triangle_inequalities: true
    principal_moments:
    - 6.684803384344806e-05
    - 0.022404321812533243
    - 0.02242675054648411
round_trip:
  base_parameters_from_links:
  - 76.98533173515926
  - 0.06609742418212507
  - 0.03690737715631797
  - -0.2384674960314144
  - -0.02741027010586483
  - 0.09378768843741872
  - 0.22626978078887122
  - 11.055306373993341
  - -21.84411840277042
  - -0.2819314292470846
  - -10.58449082603237
  - 0.18707686365031415
  - 10.834773745897262
  - 0.22614913991045518
  - 0.017847406886564793
  - 0.3153006762638847
  - -18.004001945955864
  - 12.685219461645648
  - -0.02406487648499637
  - 13.005738452475041
  - 0.36379705142255314
  - 0.008588006139850475
  - -0.6475164491907781
  - -1.9224826897310743
  - 0.2335633963201259
  - -0.0032668304901487186
  - 0.32791348524206276
  - -0.048033893970615645
  - 0.02850290384570472
  - -0.0013882583199720134
  - -1.4183705547295933
  - 0.34879902050941314
  - -0.00014188999586061071
  - 0.3487415509495071
  - -0.05519022608976822
  - -0.0004958563056558437
  - 0.6297595972319127
  - 0.006407090882405772
  - -0.042380373553379834
  - 0.0009555118095468818
  - -0.025258451071769553
  - 0.008993313465608313
  - 0.05249605362160559
  - 0.06379058209317115
  - 0.0019317017618990277
  - -0.021629289996319946
  max_relative_mismatch: 5.633292202807244e-21
  max_mismatch: 4.336808689942018e-19
  links_consistent: true
  validation:
    rms_error:
      fx: 0.2599236909471242
      fy: 0.3714638252378875
      fz: 1.8153252784639904
      mx: 0.5412963355642586
      my: 2.1624657672504854
      mz: 0.45073601185824164
    relative_rms_error:
      fx: 0.03210113393976073
      fy: 0.020343458612670284
      fz: 0.055141971060230666
      mx: 0.03576458485217418
      my: 0.06611359840827263
      mz: 0.021001451544637888
warnings:
- 'base parameter 6 (Ixz_link_1) is not determined by the data: value 0.09379, std 0.24'
- 'base parameter 7 (Iyz_link_1) is not determined by the data: value 0.2263, std 0.578'
- 'base parameter 14 (Ixz_link_2) is not determined by the data: value 0.2261, std 0.639'
- 'base parameter 15 (Iyz_link_2) is not determined by the data: value 0.01785, std 0.0891'
- 'base parameter 22 (Iyz_link_3) is not determined by the data: value 0.008588, std 0.104'
- 'base parameter 25 (Ixx_link_4) is not determined by the data: value 0.2336, std 0.924'
- 'base parameter 27 (Iyy_link_4) is not determined by the data: value 0.3279, std 0.869'
- 'base parameter 30 (m_link_5*cy_link_5) is not determined by the data: value -0.001388, std 0.1'
- 'base parameter 33 (Ixy_link_5) is not determined by the data: value -0.0001419, std 0.084'
- 'base parameter 34 (Iyy_link_5) is not determined by the data: value 0.3487, std 0.864'
- 'base parameter 35 (Ixz_link_5) is not determined by the data: value -0.05519, std 0.199'
- 'base parameter 36 (Iyz_link_5) is not determined by the data: value -0.0004959, std 0.171'
- 'base parameter 38 (m_link_6*cy_link_6) is not determined by the data: value 0.006407, std 0.101'
- 'base parameter 40 (Ixy_link_6) is not determined by the data: value 0.0009555, std 0.0835'
- 'base parameter 41 (Ixz_link_6) is not determined by the data: value -0.02526, std 0.208'
- 'base parameter 42 (Iyz_link_6) is not determined by the data: value 0.008993, std 0.169'
- 'base parameter 43 (Izz_link_6) is not determined by the data: value 0.0525, std 0.864'
