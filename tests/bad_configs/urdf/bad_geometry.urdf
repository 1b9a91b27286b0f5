<?xml version="1.0"?>
<robot name="bad_geometry">
  <link name="base"/>
  <link name="l1">
    <collision><geometry><sphere radius="nan"/></geometry></collision>
    <collision><geometry><sphere radius="-0.1"/></geometry></collision>
    <visual><geometry><box size="0.1 0.2"/></geometry></visual>
    <inertial><mass value="-1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
  </link>
  <link name="l2">
    <collision><geometry><cylinder radius="0.05"/></geometry></collision>
    <collision><geometry><mesh filename="missing.stl" scale="1 1"/></geometry></collision>
    <inertial><mass value="nan"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
  </link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" velocity="-1" effort="abc"/></joint>
  <joint name="j2" type="continuous"><parent link="l1"/><child link="l2"/><axis xyz="0 0 1"/>
    <limit velocity="inf" effort="1"/></joint>
</robot>
