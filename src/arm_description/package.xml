<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>arm_description</name>
  <version>0.1.0</version>
  <description>URDFs of the arms on their base F/T sensor and the one Pinocchio model of an arm</description>
  <maintainer email="dev@basesense.invalid">basesense developers</maintainer>
  <license>Apache-2.0</license>
  <exec_depend>basesense_io</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <!-- from PyPI, no rosdep key: pin (requirements.txt pins them) -->
  <exec_depend>ament_index_python</exec_depend>
  <test_depend>python3-pytest</test_depend>
  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
