<?xml version="1.0"?>
<!-- Test robot: the <limit> conventions rmpkit accepts with a warning (tests/test_robot_model.cpp).
     wheel: effort and velocity only (urdfdom reads lower = upper = 0); lift: only upper given (lower reads 0);
     turret: lower="-inf" upper="inf" (no bound; ROS 1's urdfdom reads it, Debian's refuses it). -->
<robot name="limits_left_out">
  <link name="base"/>
  <link name="wheel"/>
  <link name="lift"/>
  <link name="turret"/>
  <link name="tip"/>
  <joint name="wheel" type="revolute">
    <parent link="base"/><child link="wheel"/>
    <origin xyz="0 0.2 0"/><axis xyz="0 1 0"/>
    <limit effort="10" velocity="2"/>
  </joint>
  <joint name="lift" type="prismatic">
    <parent link="base"/><child link="lift"/>
    <axis xyz="0 0 1"/>
    <limit upper="0.4" effort="100" velocity="0.5"/>
  </joint>
  <joint name="turret" type="revolute">
    <parent link="lift"/><child link="turret"/>
    <origin xyz="0 0 0.1"/><axis xyz="0 0 1"/>
    <limit lower="-inf" upper="inf" effort="5" velocity="1"/>
  </joint>
  <joint name="tool" type="fixed">
    <parent link="turret"/><child link="tip"/>
    <origin xyz="0.3 0 0"/>
  </joint>
</robot>
