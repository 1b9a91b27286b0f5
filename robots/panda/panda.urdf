<?xml version="1.0"?>
<!--
  rmpkit model of the Franka Emika Panda (7 DoF).

  Kinematics: Franka's published modified (Craig) DH parameters, written as
  URDF joint origins  Trans_x(a_{i-1}) Rot_x(alpha_{i-1}) Trans_z(d_i)
    -> xyz = (a, -d*sin(alpha), d*cos(alpha)),  rpy = (alpha, 0, 0),  axis = z.
  Joint limits: Franka's published position / velocity / torque limits.
  Collision: coarse, conservative spheres and cylinders (rmpkit design values).
  Inertials: PLACEHOLDERS for kinematics-only use, NOT Franka's identified
  dynamics.  See README.md for the source of every number.
  Units: metres, radians, kilograms, seconds.
-->
<robot name="panda">

  <!-- Cylinder orientations used below (URDF cylinders lie along their local z):
         along x : rpy="0 1.5707963267948966 0"
         along y : rpy="1.5707963267948966 0 0"
         along z : rpy="0 0 0"                                              -->

  <!-- ================================================================== -->
  <!-- panda_link0: base. Joint 1 sits at z = 0.333 in this frame.          -->
  <!-- ================================================================== -->
  <link name="panda_link0">
    <inertial>
      <origin xyz="-0.03 0 0.08" rpy="0 0 0"/>
      <mass value="4.0"/>
      <inertia ixx="0.03" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.03"/>
    </inertial>
    <!-- base column, z in [0, 0.19] -->
    <collision name="link0_column">
      <origin xyz="0 0 0.095" rpy="0 0 0"/>
      <geometry><cylinder radius="0.09" length="0.19"/></geometry>
    </collision>
    <!-- rear of the base (connector block) -->
    <collision name="link0_rear">
      <origin xyz="-0.08 0 0.06" rpy="0 0 0"/>
      <geometry><sphere radius="0.09"/></geometry>
    </collision>
  </link>

  <!-- J1: a=0, d=0.333, alpha=0 -->
  <joint name="panda_joint1" type="revolute">
    <parent link="panda_link0"/>
    <child link="panda_link1"/>
    <origin xyz="0 0 0.333" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" velocity="2.1750" effort="87"/>
  </joint>

  <!-- ================================================================== -->
  <!-- panda_link1: J2 origin coincides with this frame's origin; the body  -->
  <!-- hangs below it, down towards the base (z < 0).                       -->
  <!-- ================================================================== -->
  <link name="panda_link1">
    <inertial>
      <origin xyz="0 0 -0.1" rpy="0 0 0"/>
      <mass value="3.0"/>
      <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.02"/>
    </inertial>
    <!-- lower shoulder column, z in [-0.19, 0] (overlaps link0 column top) -->
    <collision name="link1_column">
      <origin xyz="0 0 -0.095" rpy="0 0 0"/>
      <geometry><cylinder radius="0.07" length="0.19"/></geometry>
    </collision>
    <!-- joint-2 housing -->
    <collision name="link1_j2_housing">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.08"/></geometry>
    </collision>
  </link>

  <!-- J2: a=0, d=0, alpha=-pi/2 -->
  <joint name="panda_joint2" type="revolute">
    <parent link="panda_link1"/>
    <child link="panda_link2"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.7628" upper="1.7628" velocity="2.1750" effort="87"/>
  </joint>

  <!-- ================================================================== -->
  <!-- panda_link2: upper arm, lower part. J3 origin at y = -0.316.         -->
  <!-- ================================================================== -->
  <link name="panda_link2">
    <inertial>
      <origin xyz="0 -0.15 0" rpy="0 0 0"/>
      <mass value="3.0"/>
      <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.02"/>
    </inertial>
    <!-- shoulder (joint-2 output side) -->
    <collision name="link2_shoulder">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.08"/></geometry>
    </collision>
    <!-- upper arm, y in [-0.316, 0] -->
    <collision name="link2_upper_arm">
      <origin xyz="0 -0.158 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.07" length="0.316"/></geometry>
    </collision>
  </link>

  <!-- J3: a=0, d=0.316, alpha=pi/2 -->
  <joint name="panda_joint3" type="revolute">
    <parent link="panda_link2"/>
    <child link="panda_link3"/>
    <origin xyz="0 -0.316 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" velocity="2.1750" effort="87"/>
  </joint>

  <!-- ================================================================== -->
  <!-- panda_link3: top of the upper arm to the elbow. J4 origin at          -->
  <!-- x = 0.0825.                                                          -->
  <!-- ================================================================== -->
  <link name="panda_link3">
    <inertial>
      <origin xyz="0.04 0 0" rpy="0 0 0"/>
      <mass value="2.5"/>
      <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.02"/>
    </inertial>
    <collision name="link3_top">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.07"/></geometry>
    </collision>
    <!-- offset to the elbow, x in [0, 0.0825] -->
    <collision name="link3_offset">
      <origin xyz="0.04125 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.065" length="0.0825"/></geometry>
    </collision>
    <!-- joint-4 (elbow) housing -->
    <collision name="link3_elbow">
      <origin xyz="0.0825 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.08"/></geometry>
    </collision>
  </link>

  <!-- J4: a=0.0825, d=0, alpha=pi/2 -->
  <joint name="panda_joint4" type="revolute">
    <parent link="panda_link3"/>
    <child link="panda_link4"/>
    <origin xyz="0.0825 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.0718" upper="-0.0698" velocity="2.1750" effort="87"/>
  </joint>

  <!-- ================================================================== -->
  <!-- panda_link4: elbow. J5 origin at (-0.0825, 0.384, 0); the forearm     -->
  <!-- (x = -0.0825, y in [0, 0.384]) is covered by panda_link5's bodies.   -->
  <!-- ================================================================== -->
  <link name="panda_link4">
    <inertial>
      <origin xyz="-0.04 0.02 0" rpy="0 0 0"/>
      <mass value="2.5"/>
      <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.02"/>
    </inertial>
    <!-- joint-4 (elbow) housing, output side -->
    <collision name="link4_elbow">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.08"/></geometry>
    </collision>
    <!-- offset back to the forearm axis, x in [-0.0825, 0] -->
    <collision name="link4_offset">
      <origin xyz="-0.04125 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.065" length="0.0825"/></geometry>
    </collision>
    <!-- foot of the forearm (joint-5 actuator side) -->
    <collision name="link4_forearm_foot">
      <origin xyz="-0.0825 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.075"/></geometry>
    </collision>
  </link>

  <!-- J5: a=-0.0825, d=0.384, alpha=-pi/2 -->
  <joint name="panda_joint5" type="revolute">
    <parent link="panda_link4"/>
    <child link="panda_link5"/>
    <origin xyz="-0.0825 0.384 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" velocity="2.6100" effort="12"/>
  </joint>

  <!-- ================================================================== -->
  <!-- panda_link5: forearm. Its z axis runs along the forearm; the wrist   -->
  <!-- (J6 origin) is at this frame's origin and the elbow end at            -->
  <!-- z = -0.384.                                                          -->
  <!-- ================================================================== -->
  <link name="panda_link5">
    <inertial>
      <origin xyz="0 0 -0.2" rpy="0 0 0"/>
      <mass value="3.0"/>
      <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.02"/>
    </inertial>
    <!-- forearm tube, z in [-0.384, 0] -->
    <collision name="link5_forearm">
      <origin xyz="0 0 -0.192" rpy="0 0 0"/>
      <geometry><cylinder radius="0.065" length="0.384"/></geometry>
    </collision>
    <!-- allowance for the bulkier lower forearm (centred on the axis so it
         is conservative whichever side the bulge is on) -->
    <collision name="link5_lower_forearm">
      <origin xyz="0 0 -0.27" rpy="0 0 0"/>
      <geometry><sphere radius="0.09"/></geometry>
    </collision>
    <!-- wrist, joint-6 housing -->
    <collision name="link5_wrist">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.075"/></geometry>
    </collision>
  </link>

  <!-- J6: a=0, d=0, alpha=pi/2 -->
  <joint name="panda_joint6" type="revolute">
    <parent link="panda_link5"/>
    <child link="panda_link6"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.0175" upper="3.7525" velocity="2.6100" effort="12"/>
  </joint>

  <!-- ================================================================== -->
  <!-- panda_link6: wrist offset. J7 origin at x = 0.088.                   -->
  <!-- ================================================================== -->
  <link name="panda_link6">
    <inertial>
      <origin xyz="0.044 0 0" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
    <!-- joint-6 housing, output side -->
    <collision name="link6_j6_housing">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.08"/></geometry>
    </collision>
    <!-- offset, x in [0, 0.088] -->
    <collision name="link6_offset">
      <origin xyz="0.044 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.065" length="0.088"/></geometry>
    </collision>
    <!-- joint-7 housing -->
    <collision name="link6_j7_housing">
      <origin xyz="0.088 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.07"/></geometry>
    </collision>
  </link>

  <!-- J7: a=0.088, d=0, alpha=pi/2 -->
  <joint name="panda_joint7" type="revolute">
    <parent link="panda_link6"/>
    <child link="panda_link7"/>
    <origin xyz="0.088 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" velocity="2.6100" effort="12"/>
  </joint>

  <!-- ================================================================== -->
  <!-- panda_link7: last link. Flange at z = 0.107.                          -->
  <!-- ================================================================== -->
  <link name="panda_link7">
    <inertial>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
    <!-- joint-7 output, z in [-0.02, 0.107] -->
    <collision name="link7_body">
      <origin xyz="0 0 0.0435" rpy="0 0 0"/>
      <geometry><cylinder radius="0.065" length="0.127"/></geometry>
    </collision>
    <!-- flange ring -->
    <collision name="link7_flange">
      <origin xyz="0 0 0.075" rpy="0 0 0"/>
      <geometry><sphere radius="0.07"/></geometry>
    </collision>
  </link>

  <!-- flange: a=0, d=0.107, alpha=0 (fixed) -->
  <joint name="panda_joint8" type="fixed">
    <parent link="panda_link7"/>
    <child link="panda_link8"/>
    <origin xyz="0 0 0.107" rpy="0 0 0"/>
  </joint>

  <!-- panda_link8: flange frame (no geometry; no end effector is modelled) -->
  <link name="panda_link8"/>

  <!-- Franka Hand tool-centre point: 0.1034 m along flange z, rotated -pi/4
       about z (the hand is mounted at -45 degrees on the flange). -->
  <joint name="panda_hand_tcp_joint" type="fixed">
    <parent link="panda_link8"/>
    <child link="panda_hand_tcp"/>
    <origin xyz="0 0 0.1034" rpy="0 0 -0.7853981633974483"/>
  </joint>

  <link name="panda_hand_tcp"/>

</robot>
