<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>basesense</name>
  <version>0.1.0</version>
  <description>The basesense command: run, launch, param, topic, record, bag, estimate, identify, calibrate, experiment, report</description>
  <maintainer email="dev@basesense.invalid">basesense developers</maintainer>
  <license>Apache-2.0</license>
  <exec_depend>basesense_io</exec_depend>
  <exec_depend>arm_description</exec_depend>
  <exec_depend>basesense_ros</exec_depend>
  <exec_depend>ft_estimator</exec_depend>
  <exec_depend>identification</exec_depend>
  <exec_depend>experiments</exec_depend>
  <exec_depend>fault_injection</exec_depend>
  <exec_depend>rclpy</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <!-- from PyPI, no rosdep key: rosbags, mcap (requirements.txt pins them) -->
  <exec_depend>ament_index_python</exec_depend>
  <test_depend>python3-pytest</test_depend>
  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
