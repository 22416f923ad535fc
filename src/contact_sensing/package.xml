<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>contact_sensing</name>
  <version>0.1.0</version>
  <description>Whole-arm contact sensing from the base F/T sensor: residual wrench, detection, isolation on the URDF collision geometry, identification; the contact_estimator node</description>
  <maintainer email="dev@basesense.invalid">basesense developers</maintainer>
  <license>Apache-2.0</license>
  <exec_depend>arm_description</exec_depend>
  <exec_depend>basesense_ros</exec_depend>
  <exec_depend>ft_estimator</exec_depend>
  <exec_depend>rclpy</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <test_depend>python3-pytest</test_depend>
  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
