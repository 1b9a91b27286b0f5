<?xml version="1.0"?>
<robot name="slider">
  <link name="base_link"/>
  <joint name="rail" type="prismatic">
    <parent link="base_link"/>
    <child link="carriage"/>
    <axis xyz="1 0 0"/>
    <limit lower="0.5" upper="-0.5" velocity="0.2" effort="100"/>
  </joint>
  <link name="carriage"/>
</robot>
