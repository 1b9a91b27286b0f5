<?xml version="1.0"?>
<!-- Test robot: mimic joints in a serial chain (tests/test_mimic.cpp). elbow follows shoulder with q = -2 q_shoulder
     + 0.1 (both on the path to the tip: the tip's shoulder column adds both), slide (prismatic) follows base_yaw
     with q = 0.1 q_base_yaw + 0.02 m. mimic_chain_free.urdf is this robot written again with the <mimic> elements
     left out: four independent joints. -->
<robot name="mimic_chain">
  <link name="base"/>
  <link name="turntable"/>
  <link name="upper_arm"/>
  <link name="forearm"/>
  <link name="slider"/>
  <link name="tip"/>
  <joint name="base_yaw" type="revolute">
    <parent link="base"/><child link="turntable"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.5" upper="2.5" effort="10" velocity="2"/>
  </joint>
  <joint name="shoulder" type="revolute">
    <parent link="turntable"/><child link="upper_arm"/>
    <origin xyz="0 0 0.3" rpy="0.1 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="1.5" effort="10" velocity="2"/>
  </joint>
  <joint name="elbow" type="revolute">
    <parent link="upper_arm"/><child link="forearm"/>
    <origin xyz="0.25 0 0"/><axis xyz="0 1 0.2"/>
    <limit lower="-2" upper="1.5" effort="10" velocity="3"/>
    <mimic joint="shoulder" multiplier="-2" offset="0.1"/>
  </joint>
  <joint name="slide" type="prismatic">
    <parent link="forearm"/><child link="slider"/>
    <origin xyz="0.2 0 0" rpy="0 0.3 0"/><axis xyz="1 0 0"/>
    <limit lower="0" upper="0.3" effort="10" velocity="0.5"/>
    <mimic joint="base_yaw" multiplier="0.1" offset="0.02"/>
  </joint>
  <joint name="tool" type="fixed">
    <parent link="slider"/><child link="tip"/>
    <origin xyz="0.05 0.02 0"/>
  </joint>
</robot>
