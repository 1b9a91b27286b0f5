<?xml version="1.0"?>
<!-- A 4-DoF arm with a parallel gripper whose right finger is a <mimic> joint of the left one (as the Franka Panda's
     finger_joint2 follows finger_joint1): five coordinates, the four arm joints and the left finger; the
     right finger has none of its own. Its limit [0, 0.035] narrows the left finger's [0, 0.04]. Made up for rmpkit's
     tests (README.md). -->
<robot name="mimic_gripper">
  <link name="base">
    <collision><origin xyz="0 0 0.05"/><geometry><cylinder radius="0.08" length="0.1"/></geometry></collision>
  </link>
  <link name="link1">
    <collision><origin xyz="0 0 0.1"/><geometry><cylinder radius="0.05" length="0.2"/></geometry></collision>
  </link>
  <link name="link2">
    <collision><origin xyz="0.15 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.03" length="0.3"/></geometry></collision>
  </link>
  <link name="link3">
    <collision><origin xyz="0.125 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.025" length="0.25"/></geometry></collision>
  </link>
  <link name="hand">
    <collision><origin xyz="0.03 0 0" rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.02" length="0.12"/></geometry></collision>
  </link>
  <link name="left_finger">
    <collision><origin xyz="0.03 0.006 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.006" length="0.06"/></geometry></collision>
  </link>
  <link name="right_finger">
    <collision><origin xyz="0.03 0.006 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.006" length="0.06"/></geometry></collision>
  </link>
  <link name="tcp"/>
  <joint name="joint1" type="revolute">
    <parent link="base"/><child link="link1"/>
    <origin xyz="0 0 0.1"/><axis xyz="0 0 1"/>
    <limit lower="-2.8" upper="2.8" effort="50" velocity="2.0"/>
  </joint>
  <joint name="joint2" type="revolute">
    <parent link="link1"/><child link="link2"/>
    <origin xyz="0 0 0.2"/><axis xyz="0 -1 0"/>
    <limit lower="-1.7" upper="1.7" effort="50" velocity="2.0"/>
  </joint>
  <joint name="joint3" type="revolute">
    <parent link="link2"/><child link="link3"/>
    <origin xyz="0.3 0 0"/><axis xyz="0 -1 0"/>
    <limit lower="-2.5" upper="2.5" effort="30" velocity="2.5"/>
  </joint>
  <joint name="joint4" type="revolute">
    <parent link="link3"/><child link="hand"/>
    <origin xyz="0.25 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-2.9" upper="2.9" effort="10" velocity="3.0"/>
  </joint>
  <joint name="left_finger_joint" type="prismatic">
    <parent link="hand"/><child link="left_finger"/>
    <origin xyz="0.06 0.0 0"/><axis xyz="0 1 0"/>
    <limit lower="0" upper="0.04" effort="20" velocity="0.2"/>
  </joint>
  <joint name="right_finger_joint" type="prismatic">
    <parent link="hand"/><child link="right_finger"/>
    <origin xyz="0.06 0.0 0" rpy="3.141592653589793 0 0"/><axis xyz="0 1 0"/>
    <limit lower="0" upper="0.035" effort="20" velocity="0.2"/>
    <mimic joint="left_finger_joint" multiplier="1" offset="0"/>
  </joint>
  <joint name="tcp_joint" type="fixed">
    <parent link="hand"/><child link="tcp"/>
    <origin xyz="0.1 0 0"/>
  </joint>
</robot>
