<?xml version="1.0"?>
<robot xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:include filename="$(find dynctl_parts)/urdf/wrist.xacro"/>
  <xacro:macro name="arm" params="prefix parent y flip:=false">
    <xacro:property name="sign" value="${-1 if flip else 1}"/>
    <link name="${prefix}upper">
      <inertial>
        <mass value="1.2"/>
        <origin xyz="0 0 0.15"/>
        <inertia ixx="0.01" iyy="0.01" izz="0.002" ixy="0" ixz="0" iyz="0"/>
      </inertial>
    </link>
    <joint name="${prefix}shoulder" type="revolute">
      <parent link="${parent}"/>
      <child link="${prefix}upper"/>
      <origin xyz="0 ${y} ${base_height}" rpy="${sign * pi / 2} 0 0"/>
      <axis xyz="0 0 1"/>
      <limit lower="-2" upper="2" effort="30" velocity="3"/>
    </joint>
    <xacro:wrist prefix="${prefix}" parent="${prefix}upper">
      <origin xyz="0 0 0.3" rpy="0 0 ${sign * 0.1}"/>
    </xacro:wrist>
  </xacro:macro>
</robot>
