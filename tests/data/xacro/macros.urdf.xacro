<?xml version="1.0"?>
<!-- Properties, math, macros with default and block parameters, block properties,
     conditionals, xacro:element and xacro:attribute. Written for dynctl's xacro tests. -->
<robot name="macro_arm" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <!-- Lazy evaluation: `reach` uses `upper` before it is defined. -->
  <xacro:property name="reach" value="${upper + fore}"/>
  <xacro:property name="upper" value="0.42"/>
  <xacro:property name="fore" value="${upper * 0.9}"/>
  <xacro:property name="radius" value="0.05"/>
  <xacro:property name="density" value="${2.7e3}"/>
  <xacro:property name="tilt" value="${radians(15)}"/>
  <xacro:property name="count" value="2"/>
  <xacro:property name="prefix" value="arm_"/>
  <xacro:property name="use_tool" value="true"/>

  <xacro:property name="shoulder_origin">
    <origin xyz="0 0 ${0.1 + 0.05}" rpy="0 ${tilt / 3} 0"/>
  </xacro:property>

  <!-- A cylinder's inertia about its centre, axis z. -->
  <xacro:macro name="cylinder_inertia" params="m r h">
    <inertia ixx="${m * (3 * r**2 + h**2) / 12}" iyy="${m * (3 * r * r + h * h) / 12}"
             izz="${m * r**2 / 2}" ixy="0" ixz="0" iyz="0"/>
  </xacro:macro>

  <xacro:macro name="segment" params="name length r:=${radius} mass:=^|1.0 *origin">
    <link name="${prefix}${name}">
      <inertial>
        <origin xyz="0 0 ${length / 2}" rpy="0 0 0"/>
        <mass value="${mass}"/>
        <xacro:cylinder_inertia m="${mass}" r="${r}" h="${length}"/>
      </inertial>
    </link>
    <xacro:insert_block name="origin"/>
  </xacro:macro>

  <xacro:macro name="revolute" params="name parent child axis:='0 1 0' lower:=${-pi} upper:=${pi} *origin **content">
    <joint name="${name}" type="revolute">
      <parent link="${prefix}${parent}"/>
      <child link="${prefix}${child}"/>
      <axis xyz="${axis}"/>
      <limit lower="${lower}" upper="${upper}" effort="${10 * count ** 2}" velocity="${2 * pi / 3}"/>
      <xacro:insert_block name="origin"/>
      <xacro:insert_block name="content"/>
    </joint>
  </xacro:macro>

  <link name="${prefix}base"/>
  <xacro:segment name="upper" length="${upper}" mass="${density * pi * radius**2 * upper / 1000}">
    <xacro:if value="${count > 1}">
      <origin xyz="0 0 0" rpy="0 0 0"/>
    </xacro:if>
  </xacro:segment>
  <xacro:property name="mass" value="0.8"/>
  <xacro:segment name="fore" length="${fore}" r="${radius * 0.8}">
    <dummy/>
  </xacro:segment>
  <xacro:segment name="link_${count + 1}" length="0.1" mass="0.25">
    <dummy/>
  </xacro:segment>

  <xacro:revolute name="shoulder" parent="base" child="upper" axis="0 0 1">
    <xacro:insert_block name="shoulder_origin"/>
    <extra>
      <dynamics damping="0.1" friction="${0.05 if count >= 2 else 0.0}"/>
    </extra>
  </xacro:revolute>
  <xacro:revolute name="elbow" parent="upper" child="fore" lower="${-2.5}" upper="2.5">
    <origin xyz="0 0 ${upper}" rpy="${tilt} 0 ${-tilt / 2}"/>
    <none/>
  </xacro:revolute>
  <xacro:revolute name="wrist" parent="fore" child="link_3" axis="${'1 0 0' if use_tool else '0 0 1'}">
    <origin xyz="0 ${fore * sin(tilt)} ${fore * cos(tilt)}" rpy="0 0 0"/>
    <none/>
  </xacro:revolute>

  <xacro:unless value="${not use_tool}">
    <link name="${prefix}tool">
      <inertial>
        <mass value="${0.1 + 0.05 * count}"/>
        <inertia ixx="1e-4" iyy="1e-4" izz="${5e-5 + 1e-5}" ixy="0" ixz="0" iyz="0"/>
      </inertial>
    </link>
    <xacro:element xacro:name="joint" name="tool_fixed">
      <xacro:attribute name="type" value="fixed"/>
      <parent link="${prefix}link_3"/>
      <child link="${prefix}tool"/>
      <origin xyz="${reach / 10} 0 0.1" rpy="0 0 ${pi / 4}"/>
    </xacro:element>
  </xacro:unless>
  <xacro:if value="false">
    <link name="never"/>
  </xacro:if>
</robot>
