<?xml version="1.0"?>
<!--
  Planar AUV with a 2R manipulator: Londhe et al., Ocean Engineering 139 (2017), Appendix A.

  Generalized coordinates q = [x, y, psi, th1, th2] come from the joint chain
    world -(x: prismatic)-> x_slider -(y: prismatic)-> y_slider -(psi: revolute z)-> hull
          -(th1: revolute z)-> link1 -(th2: revolute z)-> link2
  The horizontal plane is the world x-y plane; z points up, so gravity does no work on any
  coordinate (G(q) = 0, as in the paper).

  Masses and yaw inertias are exactly Appendix A's (not recomputed from the shapes). The roll
  and pitch inertias play no part in planar motion; they are chosen only so that each
  rotational inertia is physically valid (triangle inequality).

  On purpose there is no <limit> and no <dynamics damping/friction> here: every force on the
  system comes from a Drake system in the diagram, so the added-mass block sees their sum.
-->
<robot name="auvms_planar">
  <material name="hull_yellow"><color rgba="0.95 0.75 0.1 1"/></material>
  <material name="thruster_grey"><color rgba="0.25 0.25 0.28 1"/></material>
  <material name="link_blue"><color rgba="0.2 0.45 0.85 1"/></material>
  <material name="link_teal"><color rgba="0.1 0.7 0.65 1"/></material>
  <material name="ee_red"><color rgba="0.9 0.15 0.15 1"/></material>

  <!-- Massless sliders carry the planar translation. -->
  <link name="x_slider"/>
  <link name="y_slider"/>

  <joint name="x" type="prismatic">
    <parent link="world"/><child link="x_slider"/>
    <origin xyz="0 0 0"/><axis xyz="1 0 0"/>
  </joint>
  <joint name="y" type="prismatic">
    <parent link="x_slider"/><child link="y_slider"/>
    <origin xyz="0 0 0"/><axis xyz="0 1 0"/>
  </joint>
  <joint name="psi" type="continuous">
    <parent link="y_slider"/><child link="hull"/>
    <origin xyz="0 0 0"/><axis xyz="0 0 1"/>
  </joint>

  <!-- Hull: 0.8 m x 0.25 m box (height 0.25 m chosen), m = 125 kg, Iz = 50 kg m^2,
       centre of mass at the vehicle origin. -->
  <link name="hull">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="125"/>
      <inertia ixx="50" ixy="0" ixz="0" iyy="50" iyz="0" izz="50"/>
    </inertial>
    <visual>
      <geometry><box size="0.8 0.25 0.25"/></geometry>
      <material name="hull_yellow"/>
    </visual>
    <visual>
      <!-- nose marker: shows the heading -->
      <origin xyz="0.4 0 0.0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.1" length="0.02"/></geometry>
      <material name="thruster_grey"/>
    </visual>
    <!-- Thrusters, as laid out in auvms_drake/thrusters.py (ThrusterLayout.paper):
         T1, T2 surge at (-0.4, +/-0.1) pushing +x; T3 bow and T4 stern sway tunnels at
         (+/-0.3, 0) pushing +y. -->
    <visual>
      <origin xyz="-0.44 0.1 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.04" length="0.08"/></geometry>
      <material name="thruster_grey"/>
    </visual>
    <visual>
      <origin xyz="-0.44 -0.1 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.04" length="0.08"/></geometry>
      <material name="thruster_grey"/>
    </visual>
    <visual>
      <origin xyz="0.3 0 0" rpy="1.5708 0 0"/>
      <geometry><cylinder radius="0.045" length="0.26"/></geometry>
      <material name="thruster_grey"/>
    </visual>
    <visual>
      <origin xyz="-0.3 0 0" rpy="1.5708 0 0"/>
      <geometry><cylinder radius="0.045" length="0.26"/></geometry>
      <material name="thruster_grey"/>
    </visual>
  </link>

  <!-- Joint 1 sits Lv = 0.4 m ahead of the vehicle origin on the hull's x axis. -->
  <joint name="th1" type="continuous">
    <parent link="hull"/><child link="link1"/>
    <origin xyz="0.4 0 0"/><axis xyz="0 0 1"/>
  </joint>

  <!-- Link 1: L1 = 0.3 m, m1 = 5 kg, Lc1 = 0.15 m, Iz1 = 0.05 kg m^2 about its centre. -->
  <link name="link1">
    <inertial>
      <origin xyz="0.15 0 0"/>
      <mass value="5"/>
      <inertia ixx="0.05" ixy="0" ixz="0" iyy="0.05" iyz="0" izz="0.05"/>
    </inertial>
    <visual>
      <origin xyz="0.15 0 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.03" length="0.3"/></geometry>
      <material name="link_blue"/>
    </visual>
    <visual>
      <geometry><sphere radius="0.045"/></geometry>
      <material name="thruster_grey"/>
    </visual>
  </link>

  <joint name="th2" type="continuous">
    <parent link="link1"/><child link="link2"/>
    <origin xyz="0.3 0 0"/><axis xyz="0 0 1"/>
  </joint>

  <!-- Link 2: L2 = 0.2 m, m2 = 2 kg, Lc2 = 0.1 m, Iz2 = 0.03 kg m^2 about its centre. -->
  <link name="link2">
    <inertial>
      <origin xyz="0.1 0 0"/>
      <mass value="2"/>
      <inertia ixx="0.03" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.03"/>
    </inertial>
    <visual>
      <origin xyz="0.1 0 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.025" length="0.2"/></geometry>
      <material name="link_teal"/>
    </visual>
    <visual>
      <geometry><sphere radius="0.035"/></geometry>
      <material name="thruster_grey"/>
    </visual>
    <visual>
      <!-- end-effector marker at L2 -->
      <origin xyz="0.2 0 0"/>
      <geometry><sphere radius="0.03"/></geometry>
      <material name="ee_red"/>
    </visual>
  </link>
  <frame name="end_effector" link="link2" xyz="0.2 0 0" rpy="0 0 0"/>
</robot>
