<?xml version="1.0"?>
<!--
  Schilling Titan II hydraulic manipulator (6 revolute joints) on a six-axis base force/torque sensor.
  basesense reproduction of K. Iagnemma, MIT thesis 1997 (/work/shared/seed/000_0307c275466002bd.txt).

  UNITS: SI (m, kg, kg m^2, rad, N m, rad/s).

  PUBLISHED FIGURES USED (thesis [T] sec 2.5)
   - mass about 77 kg ("The Titan II is a very lightweight arm (77 kg)"); here the 77 kg is
     everything above the sensor, the base/azimuth housing (base_ft_sensor) included;
   - joint-3 (elbow) maximum torque capacity 1200 N m;
   - reach about 1.9 m (Schilling's figure for the arm; the thesis' Fig 2.15 dimensions are not in
     the text we have). Resolver resolution 0.087 deg and the 7 ms control period belong to the
     controller/encoder models (arm_sim), not to this file.
  Everything else (every length, mass, centre of mass, inertia, limit other than the joint-3 effort)
  is a plausible value chosen by us, marked "chosen".

  FRAME CONVENTION (same as puma550.urdf for joints 1-3, so that thesis eq 2.22 holds with this a2)
   - world_plate: floor plate, fixed to the world (URDF root).
   - base_ft_sensor: sensor centre, z up, coincident with world_plate; carries the base housing.
   - joint_1 azimuth: origin (0, 0, 0.10) in base_ft_sensor, axis +z through the sensor centre.
   - joint_2 shoulder pitch: origin (0, 0, 0.25) in link_1 (on the joint-1 axis), axis (0,-1,0):
     in the sensor frame z1 = (sin t1, -cos t1, 0).
   - Upper arm: along -x of link_2 at theta2 = 0 (horizontal), positive theta2 lowers it;
     joint_3 elbow pitch at (-a2, 0, 0) in link_2, a2 = 0.55 m, axis (0,-1,0) (parallel to joint 2).
     No lateral (shoulder/elbow) offset: the pitch joints of this model share one vertical plane.
   - Forearm: along -z of link_3 at theta3 = 0 (hanging down when the upper arm is horizontal),
     theta3 = -90 deg gives a straight arm (as for the PUMA).
   - joint_4 wrist pitch at (0, 0, -0.80) in link_3, axis (0,-1,0) (parallel to joints 2 and 3).
   - joint_5 wrist yaw at (0, 0, -0.16) in link_4, axis (1,0,0) (perpendicular to the pitch axis and
     to the wrist's long axis).
   - joint_6 wrist roll at (0, 0, -0.14) in link_5, axis (0,0,-1) (along the jaw, pointing out).
   - tool0 (jaw tip) at (0, 0, -0.25) in link_6, z out of the jaw (rpy = pi about x); payload at tool0.
   - Reach shoulder -> tool0 with the arm straight: 0.55 + 0.80 + 0.16 + 0.14 + 0.25 = 1.90 m.
   - All <inertial> origins have rpy = 0: inertia tensors are given in the link frame axes.

  MASS BUDGET (all chosen, total 77.0 kg above the sensor): base housing 12, link_1 14,
  upper arm 20, forearm 16, wrist pitch 6, wrist yaw 4.5, roll + jaw 4.5 (+ 2e-6 tool0/payload).
  Check: with a 210 N payload at tool0 ([T] sec 2.5.2) and the arm straight and horizontal, the
  static elbow torque is about 490 N m, well inside the published 1200 N m.
  Note: [T] says that payload "fully extended" is 17 % of the joint-3 capacity, i.e. 204 N m, a lever
  arm of about 0.97 m from the elbow; with a 1.9 m reach and a 0.55 m upper arm (the brief) our
  elbow-to-tool distance is 1.35 m, so the payload alone gives 283 N m (24 %).
-->
<robot name="titan2">

  <!-- ================================================================ world plate and sensor -->
  <link name="world_plate">
    <!-- floor plate under the sensor; fixed to the world. 1 kg: nominal (brief). -->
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
    <!-- Sensor centre, z up. Carries the stationary base housing (mounting flange and azimuth
         actuator body). Mass 12 kg, COM on the axis at 0.05 m: chosen. Inertia of a solid
         cylinder r = 0.12 m, h = 0.10 m: izz = m r^2/2 = 0.0864, ixx = iyy = m (3 r^2 + h^2)/12 =
         0.0532 (chosen). -->
    <inertial>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <mass value="12.0"/>
      <inertia ixx="0.0532" ixy="0" ixz="0" iyy="0.0532" iyz="0" izz="0.0864"/>
    </inertial>
  </link>

  <!-- ================================================================ joint 1: azimuth -->
  <joint name="joint_1" type="revolute">
    <parent link="base_ft_sensor"/>
    <child link="link_1"/>
    <origin xyz="0 0 0.10" rpy="0 0 0"/>  <!-- sensor centre to azimuth bearing 0.10 m: chosen -->
    <axis xyz="0 0 1"/>                   <!-- vertical through the sensor centre (convention) -->
    <!-- +-120 deg, 800 N m, 1.0 rad/s: chosen -->
    <limit lower="-2.094395" upper="2.094395" effort="800.0" velocity="1.0"/>
    <dynamics damping="0.0" friction="0.0"/>  <!-- friction is modelled by arm_sim, not URDF -->
  </joint>

  <link name="link_1">
    <!-- Azimuth turret carrying the shoulder actuator. 14 kg, COM (-0.03, 0, 0.15) (slightly off the
         azimuth axis, towards the arm), ixx = iyy = 0.12, izz = 0.08 about the COM: chosen. -->
    <inertial>
      <origin xyz="-0.03 0 0.15" rpy="0 0 0"/>
      <mass value="14.0"/>
      <inertia ixx="0.12" ixy="0" ixz="0" iyy="0.12" iyz="0" izz="0.08"/>
    </inertial>
    <collision>  <!-- chosen: a simple shell around the link for contact isolation (contact_sensing); kept clear of the neighbouring links' shells -->
      <origin xyz="0 0 0.065" rpy="0 0 0"/>
      <geometry><cylinder radius="0.10" length="0.13"/></geometry>
    </collision>
  </link>

  <!-- ================================================================ joint 2: shoulder pitch -->
  <joint name="joint_2" type="revolute">
    <parent link="link_1"/>
    <child link="link_2"/>
    <origin xyz="0 0 0.25" rpy="0 0 0"/>  <!-- shoulder 0.35 m above the sensor: chosen -->
    <axis xyz="0 -1 0"/>                  <!-- z1 = (sin t1, -cos t1, 0), as for the PUMA -->
    <!-- -110 deg (arm raised) .. +60 deg (lowered), 2000 N m, 1.0 rad/s: chosen (2000 N m holds the
         210 N payload at full horizontal reach, about 820 N m, with margin) -->
    <limit lower="-1.919862" upper="1.047198" effort="2000.0" velocity="1.0"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>

  <link name="link_2">
    <!-- Upper arm (with the elbow cylinder). 20 kg: chosen (heavy). COM (-0.24, 0, -0.02): 0.24 m
         along the arm, 0.02 m below the arm line: chosen. Inertia of a rod of length 0.55 m and
         radius 0.07 m: about the arm 0.05, transverse 0.53 (chosen). -->
    <inertial>
      <origin xyz="-0.24 0 -0.02" rpy="0 0 0"/>
      <mass value="20.0"/>
      <inertia ixx="0.05" ixy="0" ixz="0" iyy="0.53" iyz="0" izz="0.53"/>
    </inertial>
    <collision>  <!-- chosen: a simple shell around the link for contact isolation (contact_sensing); kept clear of the neighbouring links' shells -->
      <origin xyz="-0.25 0.07 0" rpy="0 0 0"/>
      <geometry><box size="0.56 0.12 0.14"/></geometry>
    </collision>
  </link>

  <!-- ================================================================ joint 3: elbow pitch -->
  <joint name="joint_3" type="revolute">
    <parent link="link_2"/>
    <child link="link_3"/>
    <origin xyz="-0.55 0 0" rpy="0 0 0"/>  <!-- a2 = 0.55 m upper arm: chosen -->
    <axis xyz="0 -1 0"/>                   <!-- parallel to joint 2 -->
    <!-- -210 deg .. +30 deg (straight arm at -90 deg): chosen. effort 1200 N m: published joint-3
         maximum torque capacity ([T] sec 2.5.2). 1.0 rad/s: chosen. -->
    <limit lower="-3.665191" upper="0.523599" effort="1200.0" velocity="1.0"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>

  <link name="link_3">
    <!-- Forearm (with the wrist pitch actuator). 16 kg: chosen (heavy). COM (0.02, 0, -0.36): 0.36 m
         down the forearm, 0.02 m off its line: chosen. Rod of length 0.80 m, radius 0.06 m: about
         the forearm axis 0.03, transverse 0.87 (chosen). -->
    <inertial>
      <origin xyz="0.02 0 -0.36" rpy="0 0 0"/>
      <mass value="16.0"/>
      <inertia ixx="0.87" ixy="0" ixz="0" iyy="0.87" iyz="0" izz="0.03"/>
    </inertial>
    <collision>  <!-- chosen: a simple shell around the link for contact isolation (contact_sensing); kept clear of the neighbouring links' shells -->
      <origin xyz="0 -0.07 -0.40" rpy="0 0 0"/>
      <geometry><box size="0.12 0.12 0.66"/></geometry>
    </collision>
  </link>

  <!-- ================================================================ joint 4: wrist pitch -->
  <joint name="joint_4" type="revolute">
    <parent link="link_3"/>
    <child link="link_4"/>
    <origin xyz="0 0 -0.80" rpy="0 0 0"/>  <!-- forearm length 0.80 m: chosen -->
    <axis xyz="0 -1 0"/>
    <!-- +-105 deg, 450 N m, 1.5 rad/s: chosen -->
    <limit lower="-1.832596" upper="1.832596" effort="450.0" velocity="1.5"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>

  <link name="link_4">
    <!-- Wrist pitch housing. 6 kg, COM (0, 0, -0.08), ixx = iyy = 0.018, izz = 0.011 (cylinder
         r = 0.06 m, length 0.16 m): chosen. -->
    <inertial>
      <origin xyz="0 0 -0.08" rpy="0 0 0"/>
      <mass value="6.0"/>
      <inertia ixx="0.018" ixy="0" ixz="0" iyy="0.018" iyz="0" izz="0.011"/>
    </inertial>
    <collision>  <!-- chosen: a simple shell around the link for contact isolation (contact_sensing); kept clear of the neighbouring links' shells -->
      <origin xyz="0 0.06 -0.08" rpy="0 0 0"/>
      <geometry><box size="0.10 0.10 0.12"/></geometry>
    </collision>
  </link>

  <!-- ================================================================ joint 5: wrist yaw -->
  <joint name="joint_5" type="revolute">
    <parent link="link_4"/>
    <child link="link_5"/>
    <origin xyz="0 0 -0.16" rpy="0 0 0"/>  <!-- pitch-to-yaw 0.16 m: chosen -->
    <axis xyz="1 0 0"/>
    <!-- +-105 deg, 350 N m, 1.5 rad/s: chosen -->
    <limit lower="-1.832596" upper="1.832596" effort="350.0" velocity="1.5"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>

  <link name="link_5">
    <!-- Wrist yaw housing. 4.5 kg, COM (0, 0, -0.07), ixx = iyy = 0.010, izz = 0.006: chosen. -->
    <inertial>
      <origin xyz="0 0 -0.07" rpy="0 0 0"/>
      <mass value="4.5"/>
      <inertia ixx="0.010" ixy="0" ixz="0" iyy="0.010" iyz="0" izz="0.006"/>
    </inertial>
    <collision>  <!-- chosen: a simple shell around the link for contact isolation (contact_sensing); kept clear of the neighbouring links' shells -->
      <origin xyz="0 0 -0.07" rpy="0 0 0"/>
      <geometry><box size="0.09 0.09 0.10"/></geometry>
    </collision>
  </link>

  <!-- ================================================================ joint 6: wrist roll -->
  <joint name="joint_6" type="revolute">
    <parent link="link_5"/>
    <child link="link_6"/>
    <origin xyz="0 0 -0.14" rpy="0 0 0"/>  <!-- yaw-to-roll 0.14 m: chosen -->
    <axis xyz="0 0 -1"/>
    <!-- +-180 deg, 150 N m, 1.5 rad/s: chosen -->
    <limit lower="-3.141593" upper="3.141593" effort="150.0" velocity="1.5"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>

  <link name="link_6">
    <!-- Roll actuator and parallel jaw. 4.5 kg, COM (0, 0, -0.10), ixx = iyy = 0.026 (rod 0.25 m),
         izz = 0.006: chosen. -->
    <inertial>
      <origin xyz="0 0 -0.10" rpy="0 0 0"/>
      <mass value="4.5"/>
      <inertia ixx="0.026" ixy="0" ixz="0" iyy="0.026" iyz="0" izz="0.006"/>
    </inertial>
    <collision>  <!-- chosen: a simple shell around the link for contact isolation (contact_sensing); kept clear of the neighbouring links' shells -->
      <origin xyz="0 0 -0.13" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.20"/></geometry>
    </collision>
  </link>

  <!-- ================================================================ tool and payload -->
  <joint name="tool_joint" type="fixed">
    <parent link="link_6"/>
    <child link="tool0"/>
    <!-- jaw tip 0.25 m beyond the roll joint (chosen); rpy pi about x: tool0 z points out -->
    <origin xyz="0 0 -0.25" rpy="3.141592653589793 0 0"/>
  </joint>

  <link name="tool0">
    <!-- end-effector frame only (the jaw mass is in link_6) -->
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1e-6"/>
      <inertia ixx="1e-9" ixy="0" ixz="0" iyy="1e-9" iyz="0" izz="1e-9"/>
    </inertial>
    <collision>  <!-- chosen: a simple shell around the link for contact isolation (contact_sensing); kept clear of the neighbouring links' shells -->
      <origin xyz="0 0 0.025" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.05"/></geometry>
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
       Hydraulic actuators drive the joints (nearly) directly: mechanicalReduction 1, and rotorInertia
       is the equivalent inertia of the actuator's moving parts (vane or piston, rod, linkage, oil)
       referred to the joint. Values chosen by us: 0.05, 0.05, 0.03, 0.01, 0.01, 0.005 kg m^2. -->
  <transmission name="joint_1_trans">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="joint_1"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="joint_1_motor">
      <mechanicalReduction>1</mechanicalReduction>
      <rotorInertia>0.05</rotorInertia>  <!-- chosen -->
    </actuator>
  </transmission>
  <transmission name="joint_2_trans">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="joint_2"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="joint_2_motor">
      <mechanicalReduction>1</mechanicalReduction>
      <rotorInertia>0.05</rotorInertia>  <!-- chosen -->
    </actuator>
  </transmission>
  <transmission name="joint_3_trans">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="joint_3"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="joint_3_motor">
      <mechanicalReduction>1</mechanicalReduction>
      <rotorInertia>0.03</rotorInertia>  <!-- chosen -->
    </actuator>
  </transmission>
  <transmission name="joint_4_trans">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="joint_4"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="joint_4_motor">
      <mechanicalReduction>1</mechanicalReduction>
      <rotorInertia>0.01</rotorInertia>  <!-- chosen -->
    </actuator>
  </transmission>
  <transmission name="joint_5_trans">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="joint_5"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="joint_5_motor">
      <mechanicalReduction>1</mechanicalReduction>
      <rotorInertia>0.01</rotorInertia>  <!-- chosen -->
    </actuator>
  </transmission>
  <transmission name="joint_6_trans">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="joint_6"><hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>
    <actuator name="joint_6_motor">
      <mechanicalReduction>1</mechanicalReduction>
      <rotorInertia>0.005</rotorInertia>  <!-- chosen -->
    </actuator>
  </transmission>

</robot>
