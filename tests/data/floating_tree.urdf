<?xml version="1.0"?>
<!--
  A test description (no physical source): a free-flying base body with a branched tree of
  three joints, for the floating-base opt-in groups' generated = generic tests (small, so cheap
  to compile). The base carries mass and a full inertia; one branch is a revolute joint about z
  then a revolute joint about y, the other a prismatic joint along a tilted axis. Every body has
  an offset centre of mass and products of inertia, so no parameter vanishes by symmetry.
-->
<robot name="floating_tree">
  <link name="base_link">
    <inertial>
      <origin xyz="0.02 -0.01 0.03" rpy="0.1 0.2 0.3"/>
      <mass value="3.0"/>
      <inertia ixx="0.05" ixy="0.001" ixz="-0.002" iyy="0.04" iyz="0.0015" izz="0.03"/>
    </inertial>
  </link>
  <joint name="shoulder" type="revolute">
    <parent link="base_link"/>
    <child link="upper"/>
    <origin xyz="0.1 0.05 0.0" rpy="0 0 0.2"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="50" velocity="10"/>
  </joint>
  <link name="upper">
    <inertial>
      <origin xyz="0.15 0.01 -0.02" rpy="0 0.1 0"/>
      <mass value="0.8"/>
      <inertia ixx="0.002" ixy="0.0001" ixz="0.0" iyy="0.006" iyz="-0.0002" izz="0.007"/>
    </inertial>
  </link>
  <joint name="elbow" type="revolute">
    <parent link="upper"/>
    <child link="fore"/>
    <origin xyz="0.3 0 0" rpy="0.3 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="30" velocity="10"/>
  </joint>
  <link name="fore">
    <inertial>
      <origin xyz="0.12 -0.01 0.01" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.001" ixy="0.0" ixz="0.0001" iyy="0.004" iyz="0.0" izz="0.0045"/>
    </inertial>
  </link>
  <joint name="slider" type="prismatic">
    <parent link="base_link"/>
    <child link="carriage"/>
    <origin xyz="-0.1 0 0.05" rpy="0 0 0"/>
    <axis xyz="0.6 0 0.8"/>
    <limit lower="-0.2" upper="0.2" effort="100" velocity="1"/>
  </joint>
  <link name="carriage">
    <inertial>
      <origin xyz="0.01 0.02 0.0" rpy="0 0 0"/>
      <mass value="0.4"/>
      <inertia ixx="0.0008" ixy="0.0" ixz="0.0" iyy="0.0009" iyz="0.0001" izz="0.0007"/>
    </inertial>
  </link>
  <joint name="tool_joint" type="fixed">
    <parent link="fore"/>
    <child link="tool"/>
    <origin xyz="0.25 0 0" rpy="0 0 0"/>
  </joint>
  <link name="tool"/>
</robot>
