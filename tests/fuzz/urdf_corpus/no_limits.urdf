<?xml version="1.0"?>
<robot name="two_link">
  <link name="base_link"/>
  <joint name="shoulder" type="revolute">
    <parent link="base_link"/>
    <child link="upper_arm"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="upper_arm"/>
</robot>
