<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>fault_injection</name>
  <version>0.1.0</version>
  <description>Seeded, scriptable sensor and command faults (spike, offset, drift, stuck, dropout, NaN, out of range, noise, stale and duplicate stamps, stray commands, killed nodes) between a WrenchStamped source and its readers, to test a set-up's safety</description>
  <maintainer email="dev@basesense.invalid">basesense developers</maintainer>
  <license>Apache-2.0</license>
  <exec_depend>basesense_io</exec_depend>
  <exec_depend>basesense_ros</exec_depend>
  <exec_depend>rclpy</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <test_depend>python3-pytest</test_depend>
  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
