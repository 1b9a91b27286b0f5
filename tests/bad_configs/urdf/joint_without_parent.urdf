<?xml version="1.0"?>
<robot name="two_link">
  <link name="base_link"/>
  <joint name="shoulder" type="revolute">
    <parezt link="base_link"/>
    <child link="upper_arm"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5" upper="1.5" velocity="1.0" effort="10"/>
  </joint>
  <link name="upperarm"/>
</robot>
