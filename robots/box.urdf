<?xml version="1.0"?>
<!--
  A box for dynctl's contact tests: one rigid body on a free-flying base (load it with
  ParseOptions::floating_base), with its four bottom corners as frames.

  CHOSEN (no source): a uniform solid box 0.2 m x 0.2 m x 0.1 m (x, y, z) of 2 kg, its centre
  of mass at the origin of box_link, inertia m (b^2 + c^2) / 12 etc.; the corners
  corner_fl, corner_fr, corner_hl, corner_hr at (+-0.1, +-0.1, -0.05) (f/h: +x/-x, l/r: +y/-y),
  massless links on fixed joints (merged into box_link, addressable as frames).
-->
<robot name="box">
  <link name="box_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="2"/>
      <inertia ixx="0.008333333333333335" ixy="0" ixz="0" iyy="0.008333333333333335" iyz="0" izz="0.013333333333333336"/>
    </inertial>
  </link>
  <joint name="corner_fl_joint" type="fixed">
    <parent link="box_link"/>
    <child link="corner_fl"/>
    <origin xyz="0.1 0.1 -0.05" rpy="0 0 0"/>
  </joint>
  <link name="corner_fl"/>
  <joint name="corner_fr_joint" type="fixed">
    <parent link="box_link"/>
    <child link="corner_fr"/>
    <origin xyz="0.1 -0.1 -0.05" rpy="0 0 0"/>
  </joint>
  <link name="corner_fr"/>
  <joint name="corner_hl_joint" type="fixed">
    <parent link="box_link"/>
    <child link="corner_hl"/>
    <origin xyz="-0.1 0.1 -0.05" rpy="0 0 0"/>
  </joint>
  <link name="corner_hl"/>
  <joint name="corner_hr_joint" type="fixed">
    <parent link="box_link"/>
    <child link="corner_hr"/>
    <origin xyz="-0.1 -0.1 -0.05" rpy="0 0 0"/>
  </joint>
  <link name="corner_hr"/>
</robot>
