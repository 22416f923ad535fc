<?xml version="1.0"?>
<!--
  Unimation PUMA 550 (5 revolute joints) standing on a six-axis base force/torque sensor.
  basesense reproduction of K. Iagnemma, MIT thesis 1997 (/work/shared/seed/000_0307c275466002bd.txt).

  UNITS: SI (m, kg, kg m^2, rad, N m, rad/s).

  SOURCES
   [T]    Iagnemma 1997 thesis: Appendix A (kinematic parameters, from Corrigan 1994),
          eq 2.10 (tau_{i+1} = -z_i . W_base^{O_i}), eq 2.16 (PUMA A(q)), section 4 joint ranges.
   [AKB]  B. Armstrong, O. Khatib, J. Burdick, "The explicit dynamic model and inertial parameters
          of the PUMA 560 arm", IEEE ICRA 1986 (link masses, centres of mass, inertias, gear ratios
          and reflected motor inertias). Values as transcribed in P. Corke's Robotics Toolbox
          (mdl_puma560akb.m, modified-DH frames) and in
   [CAH]  P. Corke, B. Armstrong-Helouvry, "A search for consensus among model parameters reported
          for the PUMA 560 robot", IEEE ICRA 1994 (standard-DH transcription: mdl_puma560.m).
          The PUMA 560 data are used for the PUMA 550 (the thesis does the same, Table 4.1).
   "chosen" = plausible value chosen by us, not published.

  FRAME CONVENTION (exact; ft_estimator and the tests depend on it)
   - world_plate: floor plate under the sensor, fixed to the world (URDF root).
   - base_ft_sensor: frame at the sensor centre, z up, coincident with world_plate (the sensor
     centre is the world origin). It carries the stationary pedestal.
   - joint_1: origin (0, 0, d0) in base_ft_sensor, axis +z: vertical through the sensor centre.
   - joint_2: origin (0, 0, d1) in link_1, axis (0,-1,0). The shoulder point O1 is on the joint-1
     axis at height d0+d1 = 0.861 m. At angle theta1 the joint-2 axis in the sensor frame is
     z1 = (sin t1, -cos t1, 0): with tau = -z . W (eq 2.10) this is row 2 of eq 2.16,
     tau2 = -sin(t1) Mx + cos(t1) My.
   - Upper arm: at theta2 = 0 it points along -x of link_2 (horizontal, along -x of the sensor at
     theta1 = 0); positive theta2 (a rotation about -y) lowers it. joint_3 origin in link_2 is
     (-a2, -d2, 0): a2 along the arm, and the shoulder offset d2 along the joint-2 axis (0,-1,0),
     i.e. -d2 = +0.2435 m along +y.
   - Forearm: at theta3 = 0 it points along -z of link_3 (hanging down when the upper arm is
     horizontal); theta3 = -90 deg makes it a straight continuation of the upper arm (forearm
     direction in link_2 is (sin t3, 0, -cos t3)). joint_3 axis (0,-1,0), parallel to joint 2.
   - Wrist centre (joint_4 origin) in link_3 is (0, -d3, -a3): a3 along the forearm and the elbow
     offset d3 along the joint-3 axis direction (0,-1,0). The net lateral offset of the wrist centre
     from the shoulder is therefore (d2 + d3) along the axis direction (0,-1,0), i.e. a y-offset of
     -(d2 + d3) = +0.1455 m in link_2/link_3 coordinates.
   - joint_4: wrist roll, axis (0,0,-1) (along the forearm, pointing from elbow to wrist) at the
     wrist centre; joint_5: wrist pitch at the same point, axis (0,-1,0).
   - tool0: 0.0562 m beyond the wrist centre along the wrist roll axis (at theta5 = 0), z axis
     pointing out of the flange (rpy = pi about x). payload: at tool0 (identity).
   - All <inertial> origins have rpy = 0: inertia tensors are given in the link frame axes.

  MAPPING OF THE [AKB] LINK DATA INTO OUR FRAMES (AKB use modified DH frames)
   - link 2: AKB x2 = along the upper arm, z2 = joint-2 axis with the frame origin on the upper-arm
     centre plane (d2 = 0.2435 along z2 from the joint-1 axis), y2 = z2 x x2. Rigid map used (a proper
     rotation): x2 -> -x (along our arm), z2 -> +y (towards the upper-arm plane), y2 -> +z, origin ->
     (0, +0.2435, 0). COM (0.068, 0.006, -0.016) -> (-0.068, 0.2435-0.016, 0.006) = (-0.068, 0.2275,
     0.006), the same point as the standard-DH COM of [CAH] (-0.3638+0.4318, z 0.2275). Principal
     inertias (0.130, 0.524, 0.539) about (x2, y2, z2) -> ixx 0.130, iyy 0.539, izz 0.524.
   - link 3: AKB frame 3 origin at the elbow on the forearm centre plane, forearm along -y3,
     z3 = joint-3 axis. Rigid map: y3 -> +z (forearm -y3 -> our -z), z3 -> +y, x3 -> -x, origin ->
     (0, -d3, 0). COM (0, -0.070, 0.014) -> (0, -0.098+0.014, -0.070) = (0, -0.084, -0.070): 0.070 m
     down the forearm from the elbow. Inertias see link_3 below.
   - links 4, 5: AKB frame 4 has z4 along the forearm pointing to the wrist (our -z), frame 5 z5 =
     wrist pitch axis (our y). COM of link 4 (0,0,-0.019) -> (0, 0, +0.019) (towards the elbow).

  CHECK AGAINST THE THESIS' MEASURED MASS PARAMETERS (eq 4.14, PUMA 550 values): this model gives a
  first moment of the distal links along the upper arm m2*0.068 + (m3+m4+m5+m_tool)*a2 = 3.80 kg m
  (thesis: 3.4887), along the joint-2 axis |sum m*y| = 5.3 kg m (thesis: -5.4622), m1*rx1 = 0.024
  (thesis 0.0231).
-->
<robot name="puma550">

  <!-- ================================================================ world plate and sensor -->
  <link name="world_plate">
    <!-- floor plate under the sensor; fixed to the world. 1 kg: nominal (brief), never moves. -->
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.018"/>  <!-- chosen: plate of finite thickness -->
    </inertial>
  </link>

  <joint name="base_ft_sensor_joint" type="fixed">
    <parent link="world_plate"/>
    <child link="base_ft_sensor"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>  <!-- the sensor centre is the world origin (convention) -->
  </joint>

  <link name="base_ft_sensor">
    <!-- Sensor centre frame, z up. Carries the stationary PUMA pedestal (column up to the waist
         bearing). Mass 20 kg: chosen (the PUMA 560 arm weighs about 55-60 kg in total; links 2-6 of
         [AKB] are 23.5 kg, link 1 below is chosen 12 kg, the rest is pedestal and base casting).
         COM on the vertical axis at 0.35 m: chosen (column about 0.7 m tall).
         Inertia: thin-walled steel tube r = 0.10 m, h = 0.7 m: izz = m r^2 = 0.20,
         ixx = iyy = m (r^2/2 + h^2/12) = 0.917 (chosen; a fixed body, it only matters through
         its weight). -->
    <inertial>
      <origin xyz="0 0 0.35" rpy="0 0 0"/>
      <mass value="20.0"/>
      <inertia ixx="0.917" ixy="0" ixz="0" iyy="0.917" iyz="0" izz="0.20"/>
    </inertial>
  </link>

  <!-- ================================================================ joint 1: waist -->
  <joint name="joint_1" type="revolute">
    <parent link="base_ft_sensor"/>
    <child link="link_1"/>
    <origin xyz="0 0 0.189" rpy="0 0 0"/>  <!-- d0 = 0.189 m [T] App. A (Corrigan 1994) -->
    <axis xyz="0 0 1"/>                    <!-- vertical through the sensor centre (convention) -->
    <!-- lower/upper: -290 deg .. +90 deg (chosen) so that the thesis range theta1 = -90..-270 deg
         ([T] sec 4) and theta1 = 0 ([T] sec 3.3) are reachable.
         effort 97.6 N m: PUMA 560 joint-1 torque limit as commonly quoted in the literature
         (97.6, 186.4, 89.4, 24.2, 20.1 N m for joints 1-5); value from the project brief.
         velocity 2.5 rad/s: chosen. -->
    <limit lower="-5.061455" upper="1.570796" effort="97.6" velocity="2.5"/>
    <dynamics damping="0.0" friction="0.0"/>  <!-- friction is modelled by arm_sim, not URDF -->
  </joint>

  <link name="link_1">
    <!-- Rotating shoulder housing. [AKB] give no mass for link 1, only Izz1 = 0.35 kg m^2 about the
         joint-1 axis. Mass 12 kg: chosen. COM (0.002, 0.03, 0.55): chosen, near the joint-1 axis
         and near the top of the link (0.74 m above the sensor, just below the shoulder);
         m1*x = 0.024 kg m matches the thesis' measured m1*rx1 = 0.0231 (Table 4.1), the 0.03 m
         lateral offset is towards the shoulder-offset side (chosen).
         izz about the COM = 0.35 - m1 (x^2 + y^2) = 0.35 - 12 (0.002^2 + 0.03^2) = 0.339152, so that
         the inertia about the joint-1 axis is exactly the [AKB] 0.35 kg m^2.
         ixx = iyy = 0.20: chosen (satisfies the triangle inequality with izz). -->
    <inertial>
      <origin xyz="0.002 0.03 0.55" rpy="0 0 0"/>
      <mass value="12.0"/>
      <inertia ixx="0.20" ixy="0" ixz="0" iyy="0.20" iyz="0" izz="0.339152"/>
    </inertial>
    <collision>  <!-- chosen: a simple shell around the link for contact isolation (contact_sensing); kept clear of the neighbouring links' shells -->
      <origin xyz="0 0 0.295" rpy="0 0 0"/>
      <geometry><cylinder radius="0.09" length="0.59"/></geometry>
    </collision>
  </link>

  <!-- ================================================================ joint 2: shoulder -->
  <joint name="joint_2" type="revolute">
    <parent link="link_1"/>
    <child link="link_2"/>
    <origin xyz="0 0 0.672" rpy="0 0 0"/>  <!-- d1 = 0.672 m [T] App. A; O1 on the joint-1 axis -->
    <axis xyz="0 -1 0"/>                   <!-- z1 = (sin t1, -cos t1, 0) in the sensor frame, eq 2.16 -->
    <!-- lower/upper: -135 deg .. +105 deg (chosen), includes the thesis range -35..85 deg ([T] sec 4)
         and 0 deg ([T] sec 3.3). effort 186.4 N m: PUMA 560 literature value (see joint_1).
         velocity 2.5 rad/s: chosen. -->
    <limit lower="-2.356194" upper="1.832596" effort="186.4" velocity="2.5"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>

  <link name="link_2">
    <!-- Upper arm. Mass 17.40 kg [AKB]. COM and inertia mapped from [AKB] frame 2 (see header):
         COM (-0.068, 0.2275, 0.006): 0.068 m along the arm from the shoulder axis, 0.006 m off the
         arm line (off the joint axes), on the upper-arm side of the shoulder offset.
         Principal inertias about the COM [AKB]: 0.130 (about the arm line, our x), 0.539 (about the
         joint-2 axis direction, our y), 0.524 (our z). -->
    <inertial>
      <origin xyz="-0.068 0.2275 0.006" rpy="0 0 0"/>
      <mass value="17.40"/>
      <inertia ixx="0.130" ixy="0" ixz="0" iyy="0.539" iyz="0" izz="0.524"/>
    </inertial>
    <collision>  <!-- chosen: a simple shell around the link for contact isolation (contact_sensing); kept clear of the neighbouring links' shells -->
      <origin xyz="-0.215 0.265 0" rpy="0 0 0"/>
      <geometry><box size="0.57 0.12 0.14"/></geometry>
    </collision>
  </link>

  <!-- ================================================================ joint 3: elbow -->
  <joint name="joint_3" type="revolute">
    <parent link="link_2"/>
    <child link="link_3"/>
    <!-- (-a2, -d2, 0): a2 = 0.4318 m along the arm (-x), d2 = -0.2435 m along the joint-2 axis
         (0,-1,0), i.e. +0.2435 along +y. a2, d2 from [T] App. A (Corrigan 1994). -->
    <origin xyz="-0.4318 0.2435 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>  <!-- parallel to joint 2 -->
    <!-- lower/upper: -225 deg .. +95 deg (chosen). -225..+45 deg is the PUMA 560 range (Corke's
         toolbox, from Wang and Chen 1991) in this same zero convention (straight arm at -90 deg);
         the upper end is widened to +95 deg so that all thesis values are reachable: 0..-90 deg
         ([T] sec 4), -142.1 deg ([T] sec 4.3.2) and +90 deg ([T] sec 3.3 initial state).
         effort 89.4 N m: PUMA 560 literature value (see joint_1). velocity 2.5 rad/s: chosen. -->
    <limit lower="-3.926991" upper="1.658063" effort="89.4" velocity="2.5"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>

  <link name="link_3">
    <!-- Forearm. Mass 4.80 kg [AKB]. COM (0, -0.084, -0.070) mapped from [AKB] frame 3 (header):
         0.070 m down the forearm from the elbow, 0.014 m from the forearm plane towards the upper
         arm. Principal inertias about the COM: about the forearm axis (our z) 0.0125 [AKB]; about
         the joint-3 axis direction (our y) 0.086 [AKB]. [AKB]'s third value, 0.066 (our x), violates
         the triangle inequality with the other two (0.066 + 0.0125 < 0.086), so it is raised to
         0.080 (adjusted by us; the two transverse moments of a slender forearm are similar). -->
    <inertial>
      <origin xyz="0 -0.084 -0.070" rpy="0 0 0"/>
      <mass value="4.80"/>
      <inertia ixx="0.080" ixy="0" ixz="0" iyy="0.086" iyz="0" izz="0.0125"/>
    </inertial>
    <collision>  <!-- chosen: a simple shell around the link for contact isolation (contact_sensing); kept clear of the neighbouring links' shells -->
      <origin xyz="0 -0.0985 -0.15" rpy="0 0 0"/>
      <geometry><box size="0.10 0.11 0.42"/></geometry>
    </collision>
  </link>

  <!-- ================================================================ joint 4: wrist roll -->
  <joint name="joint_4" type="revolute">
    <parent link="link_3"/>
    <child link="link_4"/>
    <!-- wrist centre (0, -d3, -a3): a3 = 0.4331 m along the forearm (-z), d3 = 0.098 m along the
         joint-3 axis (0,-1,0). [T] App. A (Corrigan 1994). Net lateral offset from the shoulder:
         0.2435 - 0.098 = 0.1455 m along +y (= -(d2 + d3)). -->
    <origin xyz="0 -0.098 -0.4331" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>  <!-- along the forearm, elbow -> wrist -->
    <!-- lower/upper: -110 deg .. +170 deg: PUMA 560 joint-4 range (Corke's toolbox, Wang and Chen
         1991), includes q4 = 0 ([T] sec 4.3.2). effort 24.2 N m: PUMA 560 literature value (see
         joint_1). velocity 4.0 rad/s: chosen. -->
    <limit lower="-1.919862" upper="2.967060" effort="24.2" velocity="4.0"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>

  <link name="link_4">
    <!-- Wrist roll body. Mass 0.82 kg [AKB link 4]. COM 0.019 m from the wrist centre towards the
         elbow along the roll axis ([AKB] (0,0,-0.019) in their frame 4 -> our +z). Inertias about the
         COM [AKB]: 1.8e-3, 1.8e-3 transverse, 1.3e-3 about the roll axis (our z). -->
    <inertial>
      <origin xyz="0 0 0.019" rpy="0 0 0"/>
      <mass value="0.82"/>
      <inertia ixx="1.8e-3" ixy="0" ixz="0" iyy="1.8e-3" iyz="0" izz="1.3e-3"/>
    </inertial>
    <collision>  <!-- chosen: a simple shell around the link for contact isolation (contact_sensing); kept clear of the neighbouring links' shells -->
      <origin xyz="0 0 0.045" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.04"/></geometry>
    </collision>
  </link>

  <!-- ================================================================ joint 5: wrist pitch -->
  <joint name="joint_5" type="revolute">
    <parent link="link_4"/>
    <child link="link_5"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>  <!-- at the wrist centre (axes intersect, spherical-type wrist) -->
    <axis xyz="0 -1 0"/>
    <!-- lower/upper: -100 deg .. +100 deg: PUMA 560 joint-5 range (Corke's toolbox, Wang and Chen
         1991), includes q5 = 0. effort 20.1 N m: PUMA 560 literature value (see joint_1).
         velocity 4.0 rad/s: chosen. -->
    <limit lower="-1.745329" upper="1.745329" effort="20.1" velocity="4.0"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>

  <link name="link_5">
    <!-- Wrist pitch body. Mass 0.34 kg [AKB link 5], COM at the wrist centre [AKB].
         Inertias about the COM [AKB]: 0.3e-3 transverse, 0.4e-3 about the pitch axis (our y). -->
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.34"/>
      <inertia ixx="0.3e-3" ixy="0" ixz="0" iyy="0.4e-3" iyz="0" izz="0.3e-3"/>
    </inertial>
    <collision>  <!-- chosen: a simple shell around the link for contact isolation (contact_sensing); kept clear of the neighbouring links' shells -->
      <origin xyz="0 0 -0.03" rpy="0 0 0"/>
      <geometry><cylinder radius="0.03" length="0.04"/></geometry>
    </collision>
  </link>

  <!-- ================================================================ tool and payload -->
  <joint name="tool_joint" type="fixed">
    <parent link="link_5"/>
    <child link="tool0"/>
    <!-- 0.0562 m beyond the wrist centre along the roll axis (chosen; about the PUMA 560
         wrist-centre-to-flange distance). rpy pi about x: tool0 z points out of the flange. -->
    <origin xyz="0 0 -0.0562" rpy="3.141592653589793 0 0"/>
  </joint>

  <link name="tool0">
    <!-- Flange. Mass 0.09 kg, COM 0.032 m beyond the wrist centre, inertias 0.15e-3, 0.15e-3,
         0.04e-3 (about the flange axis): [AKB link 6] (the PUMA 560's last link), standing in for the
         PUMA 550 flange (our choice). In tool0 coordinates (z out of the flange) the COM is at
         z = 0.032 - 0.0562 = -0.0242. -->
    <inertial>
      <origin xyz="0 0 -0.0242" rpy="0 0 0"/>
      <mass value="0.09"/>
      <inertia ixx="0.15e-3" ixy="0" ixz="0" iyy="0.15e-3" iyz="0" izz="0.04e-3"/>
    </inertial>
    <collision>  <!-- chosen: a simple shell around the link for contact isolation (contact_sensing); kept clear of the neighbouring links' shells -->
      <origin xyz="0 0 0.03" rpy="0 0 0"/>
      <geometry><cylinder radius="0.03" length="0.06"/></geometry>
    </collision>
  </link>

  <joint name="payload_joint" type="fixed">
    <parent link="tool0"/>
    <child link="payload"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>

  <link name="payload">
    <!-- placeholder: the simulator sets the payload's real mass at run time -->
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1e-6"/>
      <inertia ixx="1e-9" ixy="0" ixz="0" iyy="1e-9" iyz="0" izz="1e-9"/>
    </inertial>
  </link>

  <!-- ================================================================ transmissions
       Reflected rotor inertia = rotorInertia * mechanicalReduction^2.
       mechanicalReduction: [AKB] gear ratios |G| = 62.6111, 107.815, 53.7063, 76.0364, 71.923 (as in
       Corke's mdl_puma560akb.m; the sign of G there only encodes motor direction).
       Reflected (link-side) motor + drive inertias [AKB] (as tabulated in [CAH]):
       Im1..Im5 = 1.14, 4.71, 0.83, 0.200, 0.179 kg m^2.
       rotorInertia = Im / G^2, rounded to 6 significant digits (reproduces Im to 1e-5 relative).
       Note: Corke's mdl_puma560akb.m lists Jm = 291e-6, 409e-6, 299e-6, 35e-6, 35e-6, which give
       1.141, 4.754, 0.862, 0.202, 0.181 kg m^2; we match the published Im values instead. -->
  <transmission name="joint_1_trans">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="joint_1"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="joint_1_motor">
      <mechanicalReduction>62.6111</mechanicalReduction>
      <rotorInertia>0.000290805</rotorInertia>  <!-- 1.14 / 62.6111^2; reflected 1.14 kg m^2 -->
    </actuator>
  </transmission>
  <transmission name="joint_2_trans">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="joint_2"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="joint_2_motor">
      <mechanicalReduction>107.815</mechanicalReduction>
      <rotorInertia>0.000405194</rotorInertia>  <!-- 4.71 / 107.815^2; reflected 4.71 kg m^2 -->
    </actuator>
  </transmission>
  <transmission name="joint_3_trans">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="joint_3"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="joint_3_motor">
      <mechanicalReduction>53.7063</mechanicalReduction>
      <rotorInertia>0.000287758</rotorInertia>  <!-- 0.83 / 53.7063^2; reflected 0.83 kg m^2 -->
    </actuator>
  </transmission>
  <transmission name="joint_4_trans">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="joint_4"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="joint_4_motor">
      <mechanicalReduction>76.0364</mechanicalReduction>
      <rotorInertia>3.45929e-05</rotorInertia>  <!-- 0.200 / 76.0364^2; reflected 0.200 kg m^2 -->
    </actuator>
  </transmission>
  <transmission name="joint_5_trans">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="joint_5"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="joint_5_motor">
      <mechanicalReduction>71.923</mechanicalReduction>
      <rotorInertia>3.46033e-05</rotorInertia>  <!-- 0.179 / 71.923^2; reflected 0.179 kg m^2 -->
    </actuator>
  </transmission>

</robot>
