<?xml version="1.0"?>
<!-- Arguments with defaults, $(arg), $(eval), conditionals on arguments and xacro.arg().
     Written for dynctl's xacro tests. -->
<robot name="pendulum" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:arg name="length" default="0.5"/>
  <xacro:arg name="double" default="false"/>
  <xacro:arg name="mass" default="${1.5 * 2}"/>
  <xacro:property name="l" value="$(arg length)"/>
  <xacro:property name="m" value="$(arg mass)"/>
  <xacro:property name="half" value="$(eval length / 2)"/>

  <xacro:macro name="bob" params="name mass">
    <link name="${name}">
      <inertial>
        <origin xyz="0 0 ${-half}"/>
        <mass value="${mass}"/>
        <inertia ixx="${mass * l**2 / 12}" iyy="${mass * l**2 / 12}" izz="${mass * 1e-4}"
                 ixy="0" ixz="0" iyz="0"/>
      </inertial>
    </link>
  </xacro:macro>

  <link name="world"/>
  <xacro:bob name="first" mass="${m}"/>
  <joint name="swing" type="continuous">
    <parent link="world"/>
    <child link="first"/>
    <axis xyz="0 1 0"/>
  </joint>
  <xacro:if value="$(arg double)">
    <xacro:bob name="second" mass="${float(xacro.arg('mass')) / 2}"/>
    <joint name="swing2" type="continuous">
      <parent link="first"/>
      <child link="second"/>
      <origin xyz="0 0 ${-l}"/>
      <axis xyz="0 1 0"/>
    </joint>
  </xacro:if>
</robot>
