<?xml version="1.0"?>
<!--
  A planar four-bar linkage (crank-rocker), written for dynctl's loop-closure tests: a tree of
  three revolute joints whose loop is closed by a constraint between the frames `coupler_tip`
  and `rocker_tip` (the URDF cannot describe the loop itself).

  CHOSEN (no source; Grashof crank-rocker, s + l = 0.4 + 1.0 < p + q = 0.8 + 1.0): ground
  link 1.0 m (from `crank` at the origin to `rocker` at x = 1.0), crank 0.4 m, coupler 1.0 m,
  rocker 0.8 m; every link a uniform thin rod along its x axis of mass 0.5, 1.0 and 0.8 kg,
  centre of mass at mid-link, transverse moments m l^2 / 12, axial moment m r^2 / 2 for a
  1 cm radius (so the triangle inequality holds). All joints turn about y: the linkage moves
  in the x-z plane, gravity -z. At q = 0 the links lie along x (the loop is open there).
-->
<robot name="four_bar">
  <link name="base_link"/>
  <joint name="crank" type="revolute">
    <parent link="base_link"/>
    <child link="crank_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.14159" upper="3.14159" effort="100" velocity="10"/>
  </joint>
  <link name="crank_link">
    <inertial>
      <origin xyz="0.2 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="2.5e-5" ixy="0" ixz="0" iyy="0.006666666666666667" iyz="0" izz="0.006666666666666667"/>
    </inertial>
  </link>
  <joint name="coupler" type="revolute">
    <parent link="crank_link"/>
    <child link="coupler_link"/>
    <origin xyz="0.4 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.14159" upper="3.14159" effort="100" velocity="10"/>
  </joint>
  <link name="coupler_link">
    <inertial>
      <origin xyz="0.5 0 0" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="5e-5" ixy="0" ixz="0" iyy="0.08333333333333333" iyz="0" izz="0.08333333333333333"/>
    </inertial>
  </link>
  <joint name="coupler_tip_joint" type="fixed">
    <parent link="coupler_link"/>
    <child link="coupler_tip"/>
    <origin xyz="1.0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="coupler_tip"/>
  <joint name="rocker" type="revolute">
    <parent link="base_link"/>
    <child link="rocker_link"/>
    <origin xyz="1.0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.14159" upper="3.14159" effort="100" velocity="10"/>
  </joint>
  <link name="rocker_link">
    <inertial>
      <origin xyz="0.4 0 0" rpy="0 0 0"/>
      <mass value="0.8"/>
      <inertia ixx="4e-5" ixy="0" ixz="0" iyy="0.04266666666666667" iyz="0" izz="0.04266666666666667"/>
    </inertial>
  </link>
  <joint name="rocker_tip_joint" type="fixed">
    <parent link="rocker_link"/>
    <child link="rocker_tip"/>
    <origin xyz="0.8 0 0" rpy="0 0 0"/>
  </joint>
  <link name="rocker_tip"/>
</robot>
