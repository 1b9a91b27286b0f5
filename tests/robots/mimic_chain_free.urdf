<?xml version="1.0"?>
<!-- Test robot: mimic_chain.urdf written again by hand without its <mimic> elements: elbow and slide are
     independent joints here (tests/test_mimic.cpp compares the two). -->
<robot name="mimic_chain_free">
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
  </joint>
  <joint name="slide" type="prismatic">
    <parent link="forearm"/><child link="slider"/>
    <origin xyz="0.2 0 0" rpy="0 0.3 0"/><axis xyz="1 0 0"/>
    <limit lower="0" upper="0.3" effort="10" velocity="0.5"/>
  </joint>
  <joint name="tool" type="fixed">
    <parent link="slider"/><child link="tip"/>
    <origin xyz="0.05 0.02 0"/>
  </joint>
</robot>
