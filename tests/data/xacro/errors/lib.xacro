<?xml version="1.0"?>
<robot xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:macro name="body" params="name">
    <link name="${name}">
      <inertial>
        <mass value="${name_mass}"/>
      </inertial>
    </link>
  </xacro:macro>
  <xacro:macro name="hinge" params="parent child">
    <joint name="${child}_joint" type="revolute">
      <parent link="${parent}"/>
      <child link="${child}"/>
      <axis xyz="0 0 0"/>
      <limit lower="-1" upper="1" effort="1" velocity="1"/>
    </joint>
  </xacro:macro>
</robot>
