<?xml version="1.0"?>
<!--
  rmpkit model of a fully actuated (omnidirectional) aerial inspection robot
  with a rigid tool arm.  Design values for simulation (see README.md).

  Generalised coordinates: base pose  q = (x y z qw qx qy qz)
  Generalised velocity   : body twist v = (vx vy vz wx wy wz), base_link frame
  Units: metres, radians, kilograms, seconds.
-->
<robot name="inspection_drone">

  <link name="world"/>

  <!-- 6-DoF free joint; the pose of base_link in world is the configuration -->
  <joint name="base_free" type="floating">
    <parent link="world"/>
    <child link="base_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>

  <!-- ===== body: frame at the geometric centre, x forward, z up ===== -->
  <link name="base_link">
    <!-- 4 kg, inertia of a uniform solid 0.6 x 0.6 x 0.15 m box:
         Ixx = Iyy = m/12 (0.6^2 + 0.15^2) = 0.1275,  Izz = m/12 (0.6^2 + 0.6^2) = 0.24 -->
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="4.0"/>
      <inertia ixx="0.1275" ixy="0" ixz="0" iyy="0.1275" iyz="0" izz="0.24"/>
    </inertial>
    <!-- central frame, arms and rotors: box, x,y in [-0.3, 0.3], z in [-0.075, 0.075] -->
    <collision name="body_box">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.6 0.6 0.15"/></geometry>
    </collision>
    <!-- rotor-guard envelope: taller than the frame (tilted rotors and guards
         stick out above and below), inscribed in the box footprint -->
    <collision name="rotor_guard">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.3" length="0.25"/></geometry>
    </collision>
  </link>

  <!-- ===== rigid tool arm, mounted 0.05 m ahead of the body centre ===== -->
  <joint name="tool_arm_mount" type="fixed">
    <parent link="base_link"/>
    <child link="tool_arm"/>
    <origin xyz="0.05 0 0" rpy="0 0 0"/>
  </joint>

  <link name="tool_arm">
    <!-- 0.2 kg thin rod of length 0.5, radius 0.02, along +x:
         Ixx = m r^2 / 2 = 4.0e-5,  Iyy = Izz = m (3 r^2 + L^2) / 12 = 4.187e-3 -->
    <inertial>
      <origin xyz="0.25 0 0" rpy="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="4.0e-5" ixy="0" ixz="0" iyy="4.187e-3" iyz="0" izz="4.187e-3"/>
    </inertial>
    <!-- rod, x in [0, 0.5] in this frame = [0.05, 0.55] from the body centre -->
    <collision name="tool_arm_rod">
      <origin xyz="0.25 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.02" length="0.5"/></geometry>
    </collision>
  </link>

  <!-- ===== tool tip: end of the rod, 0.55 m ahead of the body centre ===== -->
  <joint name="tool_tip_joint" type="fixed">
    <parent link="tool_arm"/>
    <child link="tool_tip"/>
    <origin xyz="0.5 0 0" rpy="0 0 0"/>
  </joint>

  <!-- contact frame: x axis points forward along the arm (the approach /
       surface-normal direction at contact) -->
  <link name="tool_tip"/>

</robot>
