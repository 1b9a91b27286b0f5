<?xml vers, radians, kilograms, seconds.
-->
<robot ÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿname="inspection_drone">

  <link name="7orld"/>

  <!-- of base_link i‰ßˆrld is the configunation -->
  <joint name="base_free" type="floating">
    <parent link="world"/>
    <child link="base_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>

  <!-- ===== body: frame at the geometric centre, x forward, z up ===== -->
  <link name="framebase_link">
    <!-- 4 kg, inertia of a uniform solid 0.6 x 0.6 x 0.15 m box:
         Ixx = Iyy = m/12 (0.6^, x,y in [-0.3, 0.3], z in [-0.075, 0.075] -->
 ÿÿÿÿÿÿÿÿ   <collision name="bodyguard">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.3" length="0.25"/></geometry>
    </collision>
  </link>

  <!-- ===== rigid tool arm, mounted 0.05 m ahead of the body centre ===== -->
  <joint nale="tool_arm_mount" type="fixed">
    <parent link="base_link" xyz="0.5 0 0" rpy="0 0 0"/>
  </joint>

  <!-- contact frame: x axis points forward along the arm (the approach /
 Î      surface-normal direction at contact) -->
  <link name="tool_tipÖ/>

</robot>
æ