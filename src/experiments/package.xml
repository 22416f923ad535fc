<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>experiments</name>
  <version>0.1.0</version>
  <description>The experiment rig, ROS-free: config root, offline twin, tuning, experiment catalog, run plans, analysis, simulated identification data</description>
  <maintainer email="dev@basesense.invalid">basesense developers</maintainer>
  <license>Apache-2.0</license>
  <exec_depend>basesense_io</exec_depend>
  <exec_depend>arm_description</exec_depend>
  <exec_depend>arm_sim</exec_depend>
  <exec_depend>ft_estimator</exec_depend>
  <exec_depend>joint_controllers</exec_depend>
  <exec_depend>force_control</exec_depend>
  <exec_depend>identification</exec_depend>
  <exec_depend>fault_injection</exec_depend>
  <exec_depend>contact_sensing</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <!-- from PyPI, no rosdep key: rosbags (requirements.txt pins them) -->
  <exec_depend>basesense_ros</exec_depend>
  <test_depend>python3-pytest</test_depend>
  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
