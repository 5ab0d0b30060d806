<?xml version="1.0"?>
<robot xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:property name="wrist" value="${xacro.load_yaml('$(find dynctl_parts)/config/wrist.yaml')}"/>
  <xacro:macro name="wrist" params="prefix parent *origin">
    <xacro:property name="body" value="${wrist['body']}"/>
    <link name="${prefix}wrist">
      <inertial>
        <mass value="${body.mass}"/>
        <origin xyz="${body.com_text}"/>
        <inertia ixx="${body.inertia.xx}" iyy="${body['inertia']['yy']}" izz="${body.inertia['zz']}"
                 ixy="0" ixz="0" iyz="0"/>
      </inertial>
    </link>
    <joint name="${prefix}wrist" type="revolute">
      <parent link="${parent}"/>
      <child link="${prefix}wrist"/>
      <xacro:insert_block name="origin"/>
      <axis xyz="${wrist.axis[0]} ${wrist.axis[1]} ${wrist.axis[2]}"/>
      <limit lower="${radians(wrist.limits.lower_deg)}" upper="${radians(wrist.limits.upper_deg)}"
             effort="${wrist.limits.effort}" velocity="${wrist.limits.velocity}"/>
    </joint>
  </xacro:macro>
</robot>
