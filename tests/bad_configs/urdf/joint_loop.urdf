<?xml version="1.0"?>
<robot name="r">
  <link name="w"/>
  <link name="a"/>
  <link name="b"/>
  <joint name="j0" type="fixed"><parent link="w"/><child link="c"/></joint>
  <link name="c"/>
  <joint name="j1" type="fixed"><parent link="a"/><child link="b"/></joint>
  <joint name="j2" type="fixed"><parent link="b"/><child link="a"/></joint>
</robot>
