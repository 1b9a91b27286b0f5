<?xml version="1.0"?>
<!-- A ROS package as ROS_PACKAGE_PATH, AMENT_PREFIX_PATH or --package-path find it: its folder is gripper_pkg, its
     name (what package:// URLs use) is rmpkit_test_gripper. -->
<package format="3">
  <name>rmpkit_test_gripper</name>
  <version>1.0.0</version>
  <description>Test gripper of rmpkit: STL meshes named by package:// URLs.</description>
  <maintainer email="rmpkit@example.org">rmpkit</maintainer>
  <license>BSD-3-Clause</license>
</package>
