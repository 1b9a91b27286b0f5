<?xml version="1.0"?>
<robot name="r">
  <link name="a"/>
  <link name="b"><collision><origin xyz="0 nan 0"/><geometry><sphere radius="0.1"/></geometry></collision></link>
  <joint name="j" type="revolute">
    <parent link="a"/><child link="b"/>
    <origin xyz="0 0 nan" rpy="0 0 0"/>
    <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
</robot>
