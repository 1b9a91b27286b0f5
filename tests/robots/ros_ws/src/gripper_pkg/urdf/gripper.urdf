<?xml version="1.0"?>
<!-- Test robot: a wrist and a parallel gripper whose collision meshes are package:// URLs into the package
     rmpkit_test_gripper (tests/robots/ros_ws/src/gripper_pkg). palm.stl: a box 0.1 x 0.04 x 0.04 m about its origin;
     finger.stl: a box 0.02 x 0.02 x 0.06 m standing on its origin. -->
<robot name="gripper">
  <link name="base"/>
  <link name="palm">
    <collision>
      <geometry><mesh filename="package://rmpkit_test_gripper/meshes/palm.stl"/></geometry>
    </collision>
  </link>
  <link name="left_finger">
    <collision>
      <geometry><mesh filename="package://rmpkit_test_gripper/meshes/finger.stl"/></geometry>
    </collision>
  </link>
  <link name="right_finger">
    <collision>
      <geometry><mesh filename="package://rmpkit_test_gripper/meshes/finger.stl"/></geometry>
    </collision>
  </link>
  <joint name="wrist" type="revolute">
    <parent link="base"/><child link="palm"/>
    <origin xyz="0 0 0.1"/><axis xyz="0 0 1"/>
    <limit lower="-2.9" upper="2.9" effort="10" velocity="2"/>
  </joint>
  <joint name="left_finger_joint" type="prismatic">
    <parent link="palm"/><child link="left_finger"/>
    <origin xyz="0 0.01 0.02"/><axis xyz="0 1 0"/>
    <limit lower="0" upper="0.04" effort="20" velocity="0.2"/>
  </joint>
  <joint name="right_finger_joint" type="prismatic">
    <parent link="palm"/><child link="right_finger"/>
    <origin xyz="0 -0.01 0.02"/><axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.04" effort="20" velocity="0.2"/>
  </joint>
</robot>
