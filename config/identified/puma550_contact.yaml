# basesense identification (inertial parameters), thesis chapter 4.3.
# robot: /work/wt/contact/src/arm_description/urdf/puma550.urdf
# data: arm_sim puma550 excitation (experiments.contact_ident)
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
created: '2026-12-22T03:39:41'
robot:
  name: puma550
  urdf: /work/wt/contact/src/arm_description/urdf/puma550.urdf
data:
  source: /tmp/tmpko63yqvq/puma550_excitation.csv
  samples: 3750
  time_span:
  - 0.008
  - 30.0
  duration: 29.992
  sample_period: 0.008000000000000007
  moving_joints:
  - joint_1
  - joint_2
  - joint_3
  - joint_4
  - joint_5
  fixed_joints: {}
  static_pass: null
  velocity: central differences of positions
  residual_autocorrelation_samples:
    fx: 142.88425797668802
    fy: 184.56695994132934
    fz: 278.48232842569683
    mx: 81.73632599510073
    my: 227.459664350902
    mz: 102.36752642217702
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
condition_number: 3186.0681288322403
condition_number_scaled: 348.8461529868613
residual_rms:
  filtered:
    fx: 0.022934309513740737
    fy: 0.025737109084821564
    fz: 0.048483894361334046
    mx: 0.003337258496518023
    my: 0.02087259568951439
    mz: 0.0035692681095624737
base_parameters:
- name: m_base_ft_sensor
  expression: (m_base_ft_sensor + m_link_1 + m_link_2 + m_link_3 + m_link_4 + m_link_5) - 0.10194*offset_fz
  coefficients:
    m_base_ft_sensor: 1.0
    m_link_1: 1.0
    m_link_2: 1.0
    m_link_3: 1.0
    m_link_4: 1.0
    m_link_5: 1.0
    offset_fz: -0.101936799185
  value: 55.44874634072426
  std: 0.0013841070756979979
  least_squares: 55.448734272059404
- name: m_base_ft_sensor*cx_base_ft_sensor
  expression: m_base_ft_sensor*cx_base_ft_sensor + 0.10194*offset_my
  coefficients:
    m_base_ft_sensor*cx_base_ft_sensor: 1.0
    offset_my: 0.101936799185
  value: -0.0023765463684799447
  std: 0.00179877917148132
  least_squares: -0.0018651720676037657
- name: m_base_ft_sensor*cy_base_ft_sensor
  expression: m_base_ft_sensor*cy_base_ft_sensor - 0.10194*offset_mx
  coefficients:
    m_base_ft_sensor*cy_base_ft_sensor: 1.0
    offset_mx: -0.101936799185
  value: 0.00031604868990939197
  std: 0.004673444641258615
  least_squares: -0.00019804289083018547
- name: m_link_1*cx_link_1
  expression: m_link_1*cx_link_1
  coefficients:
    m_link_1*cx_link_1: 1.0
  value: 0.01665371803273299
  std: 0.07676034714898738
  least_squares: -0.011213767761084547
- name: m_link_1*cy_link_1
  expression: (m_link_1*cy_link_1 + m_link_2*cy_link_2 + m_link_3*cy_link_3) + 0.2435*m_link_3 + 0.1455*(m_link_4 + m_link_5)
  coefficients:
    m_link_1*cy_link_1: 1.0
    m_link_2*cy_link_2: 1.0
    m_link_3: 0.2435
    m_link_3*cy_link_3: 1.0
    m_link_4: 0.1455
    m_link_5: 0.1455
  value: 5.257328009332548
  std: 0.050649885691119244
  least_squares: 5.263486631044907
- name: Ixz_link_1
  expression: Ixz_link_1
  coefficients:
    Ixz_link_1: 1.0
  value: -0.013413559737974659
  std: 0.05450981891389668
  least_squares: 0.008220101321356704
- name: Iyz_link_1
  expression: Iyz_link_1 - 0.672*(m_link_2*cy_link_2 + m_link_3*cy_link_3) - 0.16363*m_link_3 - 0.097776*(m_link_4 + m_link_5)
  coefficients:
    Iyz_link_1: 1.0
    m_link_2*cy_link_2: -0.672
    m_link_3: -0.163632
    m_link_3*cy_link_3: -0.672
    m_link_4: -0.097776
    m_link_5: -0.097776
  value: -3.4834984730470655
  std: 0.0378452483288315
  least_squares: -3.4911122821807012
- name: Izz_link_1
  expression: (Izz_link_1 + Izz_link_2 + Izz_link_3) + 0.24574*m_link_3 + 0.487*m_link_3*cy_link_3 + 0.20762*(m_link_4 + m_link_5)
  coefficients:
    Izz_link_1: 1.0
    Izz_link_2: 1.0
    m_link_3: 0.24574349
    m_link_3*cy_link_3: 0.487
    Izz_link_3: 1.0
    m_link_4: 0.20762149
    m_link_5: 0.20762149
  value: 3.119621378428071
  std: 0.0732138355231697
  least_squares: 3.0676107494367564
- name: m_link_2*cx_link_2
  expression: m_link_2*cx_link_2 - 0.4318*(m_link_3 + m_link_4 + m_link_5)
  coefficients:
    m_link_2*cx_link_2: 1.0
    m_link_3: -0.4318
    m_link_4: -0.4318
    m_link_5: -0.4318
  value: -3.789593444544296
  std: 0.1125591096733406
  least_squares: -3.7574583350434656
- name: m_link_2*cz_link_2
  expression: m_link_2*cz_link_2
  coefficients:
    m_link_2*cz_link_2: 1.0
  value: 0.11076863243978625
  std: 0.019535928359016252
  least_squares: 0.10219510638613871
- name: Ixx_link_2
  expression: Ixx_link_2 - Izz_link_2 - 0.18645*(m_link_3 + m_link_4 + m_link_5)
  coefficients:
    Ixx_link_2: 1.0
    Izz_link_2: -1.0
    m_link_3: -0.18645124
    m_link_4: -0.18645124
    m_link_5: -0.18645124
  value: -1.615229909853603
  std: 0.09320271968010962
  least_squares: -1.5931422482105755
- name: Ixy_link_2
  expression: Ixy_link_2 + 0.10514*m_link_3 + 0.4318*m_link_3*cy_link_3 + 0.062827*(m_link_4 + m_link_5)
  coefficients:
    Ixy_link_2: 1.0
    m_link_3: 0.1051433
    m_link_3*cy_link_3: 0.4318
    m_link_4: 0.0628269
    m_link_5: 0.0628269
  value: 0.7041452106406247
  std: 0.03125140108554996
  least_squares: 0.7097112722320069
- name: Iyy_link_2
  expression: Iyy_link_2 + 0.18645*(m_link_3 + m_link_4 + m_link_5)
  coefficients:
    Iyy_link_2: 1.0
    m_link_3: 0.18645124
    m_link_4: 0.18645124
    m_link_5: 0.18645124
  value: 1.7213792929764757
  std: 0.09104258417611585
  least_squares: 1.749856204412954
- name: Ixz_link_2
  expression: Ixz_link_2
  coefficients:
    Ixz_link_2: 1.0
  value: 0.004457293008940589
  std: 0.04414860686515237
  least_squares: 0.01596161034606109
- name: Iyz_link_2
  expression: Iyz_link_2
  coefficients:
    Iyz_link_2: 1.0
  value: -0.013951292114513018
  std: 0.015911005645537143
  least_squares: -0.0197913143658692
- name: m_link_3*cx_link_3
  expression: m_link_3*cx_link_3
  coefficients:
    m_link_3*cx_link_3: 1.0
  value: -0.011541565608087228
  std: 0.014607380437889237
  least_squares: -0.01799860180256952
- name: m_link_3*cz_link_3
  expression: (m_link_3*cz_link_3 + m_link_4*cz_link_4) - 0.4331*(m_link_4 + m_link_5)
  coefficients:
    m_link_3*cz_link_3: 1.0
    m_link_4: -0.4331
    m_link_4*cz_link_4: 1.0
    m_link_5: -0.4331
  value: -0.8766660314356963
  std: 0.08719923759505628
  least_squares: -0.8828530939965412
- name: Ixx_link_3
  expression: (Ixx_link_3 + Iyy_link_4) - Izz_link_3 + 0.18758*(m_link_4 + m_link_5) - 0.8662*m_link_4*cz_link_4
  coefficients:
    Ixx_link_3: 1.0
    Izz_link_3: -1.0
    m_link_4: 0.18757561
    m_link_4*cz_link_4: -0.8662
    Iyy_link_4: 1.0
    m_link_5: 0.18757561
  value: 0.3210171977002473
  std: 0.11331299272480287
  least_squares: 0.39972327866059115
- name: Ixy_link_3
  expression: Ixy_link_3
  coefficients:
    Ixy_link_3: 1.0
  value: 0.0045708930657150934
  std: 0.043813270634794746
  least_squares: -0.015390674649717731
- name: Iyy_link_3
  expression: (Iyy_link_3 + Iyy_link_4) + 0.18758*(m_link_4 + m_link_5) - 0.8662*m_link_4*cz_link_4
  coefficients:
    Iyy_link_3: 1.0
    m_link_4: 0.18757561
    m_link_4*cz_link_4: -0.8662
    Iyy_link_4: 1.0
    m_link_5: 0.18757561
  value: 0.32527240528378265
  std: 0.08484777535487062
  least_squares: 0.3178022958044518
- name: Ixz_link_3
  expression: Ixz_link_3
  coefficients:
    Ixz_link_3: 1.0
  value: 0.019650877542380683
  std: 0.04100086490218164
  least_squares: 0.028559311601939173
- name: Iyz_link_3
  expression: Iyz_link_3 - 0.042444*(m_link_4 + m_link_5) + 0.098*m_link_4*cz_link_4
  coefficients:
    Iyz_link_3: 1.0
    m_link_4: -0.0424438
    m_link_4*cz_link_4: 0.098
    m_link_5: -0.0424438
  value: -0.08798800742398677
  std: 0.07817291768410566
  least_squares: -0.08264819590918476
- name: m_link_4*cx_link_4
  expression: m_link_4*cx_link_4
  coefficients:
    m_link_4*cx_link_4: 1.0
  value: 0.004196554944956969
  std: 0.012959205572015188
  least_squares: 0.007775690780291274
- name: m_link_4*cy_link_4
  expression: (m_link_4*cy_link_4 + m_link_5*cy_link_5)
  coefficients:
    m_link_4*cy_link_4: 1.0
    m_link_5*cy_link_5: 1.0
  value: 0.009313457809571107
  std: 0.05052186028599541
  least_squares: 0.002529477522033391
- name: Ixx_link_4
  expression: (Ixx_link_4 + Izz_link_5) - Iyy_link_4
  coefficients:
    Ixx_link_4: 1.0
    Iyy_link_4: -1.0
    Izz_link_5: 1.0
  value: -0.0016693997132310161
  std: 0.06710629342197912
  least_squares: -0.028758815710066075
- name: Ixy_link_4
  expression: Ixy_link_4
  coefficients:
    Ixy_link_4: 1.0
  value: 0.0035742146624922764
  std: 0.04215243225567457
  least_squares: 0.021571163767015088
- name: Ixz_link_4
  expression: Ixz_link_4
  coefficients:
    Ixz_link_4: 1.0
  value: -0.007798458452463167
  std: 0.02301053606724641
  least_squares: -0.00870603697585194
- name: Iyz_link_4
  expression: Iyz_link_4
  coefficients:
    Iyz_link_4: 1.0
  value: 0.0022440603091612725
  std: 0.08169918949040214
  least_squares: -0.002333110834225667
- name: Izz_link_4
  expression: (Izz_link_4 + Izz_link_5)
  coefficients:
    Izz_link_4: 1.0
    Izz_link_5: 1.0
  value: 0.011616324480563794
  std: 0.040011451882435066
  least_squares: 0.01767177745628602
- name: m_link_5*cx_link_5
  expression: m_link_5*cx_link_5
  coefficients:
    m_link_5*cx_link_5: 1.0
  value: 0.006706545102143673
  std: 0.0053400281499746665
  least_squares: 0.0055737068531954955
- name: m_link_5*cz_link_5
  expression: m_link_5*cz_link_5
  coefficients:
    m_link_5*cz_link_5: 1.0
  value: 0.012410131768031673
  std: 0.010103446410282711
  least_squares: 0.015292881014451084
- name: Ixx_link_5
  expression: Ixx_link_5 - Izz_link_5
  coefficients:
    Ixx_link_5: 1.0
    Izz_link_5: -1.0
  value: 0.03116416400027862
  std: 0.020934355968762117
  least_squares: 0.03297013230661929
- name: Ixy_link_5
  expression: Ixy_link_5
  coefficients:
    Ixy_link_5: 1.0
  value: -0.0005856914012803519
  std: 0.004020220847523438
  least_squares: -0.0001273176509383651
- name: Iyy_link_5
  expression: Iyy_link_5
  coefficients:
    Iyy_link_5: 1.0
  value: 0.03316178085588555
  std: 0.02795298447438829
  least_squares: 0.03564761311278077
- name: Ixz_link_5
  expression: Ixz_link_5
  coefficients:
    Ixz_link_5: 1.0
  value: -0.003062281700916208
  std: 0.010326129454162706
  least_squares: -0.005858240292398612
- name: Iyz_link_5
  expression: Iyz_link_5
  coefficients:
    Iyz_link_5: 1.0
  value: 0.004251682090130712
  std: 0.005508855478119758
  least_squares: 0.0022059993702473507
- name: offset_fx
  expression: offset_fx
  coefficients:
    offset_fx: 1.0
  value: 0.011537957466056402
  std: 0.00459931691864013
  least_squares: 0.01153730659114114
- name: offset_fy
  expression: offset_fy
  coefficients:
    offset_fy: 1.0
  value: -0.007909328747463475
  std: 0.005865470522803149
  least_squares: -0.007905989994116515
- name: offset_mz
  expression: offset_mz
  coefficients:
    offset_mz: 1.0
  value: -0.0003945066883876038
  std: 0.0006105298908346283
  least_squares: -0.00040733291999214046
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
fit:
  method: 'weighted least squares constrained to physical links: every link''s pseudo-inertia positive definite (LMI, Wensing, Kim and Slotine
    2017); no prior in the fit'
  solver: cvxpy clarabel (semidefinite program)
  constraints_active: true
  delta_chi2: 1.3499742696329562
  delta_chi2_per_parameter: 0.03461472486238349
  least_squares_values:
  - 55.448734272059404
  - -0.0018651720676037657
  - -0.00019804289083018547
  - -0.011213767761084547
  - 5.263486631044907
  - 0.008220101321356704
  - -3.4911122821807012
  - 3.0676107494367564
  - -3.7574583350434656
  - 0.10219510638613871
  - -1.5931422482105755
  - 0.7097112722320069
  - 1.749856204412954
  - 0.01596161034606109
  - -0.0197913143658692
  - -0.01799860180256952
  - -0.8828530939965412
  - 0.39972327866059115
  - -0.015390674649717731
  - 0.3178022958044518
  - 0.028559311601939173
  - -0.08264819590918476
  - 0.007775690780291274
  - 0.002529477522033391
  - -0.028758815710066075
  - 0.021571163767015088
  - -0.00870603697585194
  - -0.002333110834225667
  - 0.01767177745628602
  - 0.0055737068531954955
  - 0.015292881014451084
  - 0.03297013230661929
  - -0.0001273176509383651
  - 0.03564761311278077
  - -0.005858240292398612
  - 0.0022059993702473507
  - 0.01153730659114114
  - -0.007905989994116515
  - -0.00040733291999214046
  min_pseudo_inertia_eigenvalue: 4.999999835736137e-06
  residual_rms:
    least_squares:
      fx: 0.02293430951372216
      fy: 0.025737109084830803
      fz: 0.048483892824869576
      mx: 0.003337258394122793
      my: 0.020872595716790787
      mz: 0.003569268109600944
    consistent:
      fx: 0.0232298194832131
      fy: 0.02574479065371738
      fz: 0.04828233014147447
      mx: 0.0033339255561365528
      my: 0.020822184078008753
      mz: 0.0036309005729150802
  loss_increase: 0.007708020613202776
validation:
  source: /tmp/tmpko63yqvq/puma550_excitation.csv
  samples: 3750
  rms_error:
    fx: 0.0232298194832131
    fy: 0.02574479065371738
    fz: 0.04828233014147447
    mx: 0.0033339255561365528
    my: 0.020822184078008753
    mz: 0.0036309005729150802
  rms_measured_motion:
    fx: 1.6271295183069896
    fy: 1.3005915862471713
    fz: 0.66388871618138
    mx: 1.0932554217697683
    my: 1.531633703570855
    mz: 1.2180464240906637
  relative_rms_error:
    fx: 0.014276564478643023
    fy: 0.019794677226848294
    fz: 0.07272654130829259
    mx: 0.0030495394669432093
    my: 0.013594754430817145
    mz: 0.0029809213352649843
  'on': identification data (no --validate)
sensor:
  offset:
  - 0.011537957466056402
  - -0.007909328747463475
  - 22.59861253851312
  - -0.0030422320192909683
  - -0.022876239289560507
  - -0.0003945066883876038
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
    mass: 19.636372477266512
    com:
    - -2.272097760162603e-06
    - 3.021584303885217e-07
    - 0.3564812304262789
    inertia:
    - 0.8716335531050428
    - -1.3428993757486524e-11
    - -1.5903705145659613e-05
    - 0.8716335530056156
    - 2.114978795554357e-06
    - 0.20002143726237023
  link_1:
    mass: 11.927736247432332
    com:
    - 0.0013962178310505495
    - -0.009271941087008372
    - 0.5472888158436319
    inertia:
    - 0.34517131976034143
    - 0.0008161949420816797
    - -0.004299166116446481
    - 0.3332246845182305
    - 0.06321816660991011
    - 0.012218658625906808
  link_2:
    mass: 17.310838301611284
    com:
    - 0.002523311187464098
    - 0.2062832213603789
    - 0.006398802328912978
    inertia:
    - 0.3622113802873361
    - -0.06278267106805806
    - 0.004736796738396
    - 0.06535254033538285
    - 0.00889841821084986
    - 0.32283211066630024
  link_3:
    mass: 6.3128729401902595
    com:
    - -0.0018282588161420187
    - -0.01795406938264326
    - -0.08804490446063648
    inertia:
    - 0.21946808338016083
    - 0.004778111135427021
    - 0.02066705358367089
    - 0.2075565436813444
    - -0.046565568920144754
    - 0.01612454534420579
  link_4:
    mass: 2.4086196288689368
    com:
    - 0.0017423070436935818
    - 0.0015492831667115018
    - 0.327930453813711
    inertia:
    - 0.008161834647878397
    - 0.003580716314426678
    - -0.006422280284909255
    - 0.01285982460767654
    - 0.003467776689752411
    - 0.008573110859516644
  link_5:
    mass: 0.06593597354184669
    com:
    - 0.10171299128369314
    - 0.08465521419822551
    - 0.2318944749989572
    inertia:
    - 0.02993387980341046
    - -1.7947389128319014e-05
    - -0.0015070709453977728
    - 0.02869176382244544
    - 0.005546076227695563
    - 0.0018354463095358855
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
    - 0.20002143687911197
    - 0.8716335530038343
    - 0.8716335534900832
  link_1:
    mass_positive: true
    inertia_positive_definite: true
    triangle_inequalities: true
    principal_moments:
    - 0.0001618100909630719
    - 0.34522602821892145
    - 0.3452268245945944
  link_2:
    mass_positive: true
    inertia_positive_definite: true
    triangle_inequalities: true
    principal_moments:
    - 0.05227558430107917
    - 0.32301833413532677
    - 0.37510211285261325
  link_3:
    mass_positive: true
    inertia_positive_definite: true
    triangle_inequalities: true
    principal_moments:
    - 0.003316842002257851
    - 0.21828248032553677
    - 0.22154985007791644
  link_4:
    mass_positive: true
    inertia_positive_definite: true
    triangle_inequalities: true
    principal_moments:
    - 8.483809898471306e-06
    - 0.014793014977869737
    - 0.014793271327303372
  link_5:
    mass_positive: true
    inertia_positive_definite: true
    triangle_inequalities: true
    principal_moments:
    - 0.0006608977410512396
    - 0.029571349726590538
    - 0.030228842467750018
round_trip:
  base_parameters_from_links:
  - 55.44874634072426
  - -0.0023765463684799447
  - 0.00031604868990939197
  - 0.01665371803273299
  - 5.257328009332548
  - -0.013413559737974659
  - -3.4834984730470655
  - 3.119621378428071
  - -3.789593444544296
  - 0.11076863243978627
  - -1.615229909853603
  - 0.7041452106406247
  - 1.7213792929764757
  - 0.004457293008940589
  - -0.013951292114513018
  - -0.011541565608087228
  - -0.8766660314356963
  - 0.3210171977002473
  - 0.0045708930657150934
  - 0.32527240528378265
  - 0.019650877542380683
  - -0.08798800742398677
  - 0.004196554944956969
  - 0.009313457809571107
  - -0.0016693997132310161
  - 0.0035742146624922764
  - -0.007798458452463167
  - 0.002244060309161273
  - 0.011616324480563794
  - 0.006706545102143674
  - 0.012410131768031673
  - 0.03116416400027862
  - -0.0005856914012803519
  - 0.03316178085588555
  - -0.003062281700916208
  - 0.004251682090130712
  - 0.011537957466056402
  - -0.007909328747463475
  - -0.0003945066883876038
  max_relative_mismatch: 2.5028136294619764e-19
  max_mismatch: 1.3877787807814457e-17
  links_consistent: true
  validation:
    rms_error:
      fx: 0.023229819483213107
      fy: 0.02574479065371738
      fz: 0.04828233014147447
      mx: 0.0033339255561365545
      my: 0.020822184078008753
      mz: 0.0036309005729150802
    relative_rms_error:
      fx: 0.014276564478643027
      fy: 0.019794677226848294
      fz: 0.07272654130829259
      mx: 0.003049539466943211
      my: 0.013594754430817145
      mz: 0.0029809213352649843
warnings:
- 'base parameter 4 (m_link_1*cx_link_1) is not determined by the data: value 0.01665, std 0.0768'
- 'base parameter 25 (Ixx_link_4) is not determined by the data: value -0.001669, std 0.0671'
- 'base parameter 28 (Iyz_link_4) is not determined by the data: value 0.002244, std 0.0817'
