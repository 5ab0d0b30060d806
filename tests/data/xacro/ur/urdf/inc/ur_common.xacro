<?xml version="1.0"?>
<robot xmlns:xacro="http://wiki.ros.org/xacro">
  <!-- Reads the three parameter files into properties of the caller's scope. -->
  <xacro:macro name="read_model_data" params="joint_limits_parameters_file kinematics_parameters_file physical_parameters_file">
    <xacro:property name="config_joint_limit_parameters" value="${xacro.load_yaml(joint_limits_parameters_file)}"/>
    <xacro:property name="config_kinematics_parameters" value="${xacro.load_yaml(kinematics_parameters_file)}"/>
    <xacro:property name="config_physical_parameters" value="${xacro.load_yaml(physical_parameters_file)}"/>

    <xacro:property name="sec_limits" value="${config_joint_limit_parameters['joint_limits']}" scope="parent"/>
    <xacro:property name="sec_kinematics" value="${config_kinematics_parameters['kinematics']}" scope="parent"/>
    <xacro:property name="sec_inertia" value="${config_physical_parameters['inertia_parameters']}" scope="parent"/>
    <xacro:property name="kinematics_hash" value="${config_kinematics_parameters['kinematics']['hash']}" scope="parent"/>
  </xacro:macro>

  <!-- A link's inertial block from its section of the physical parameters. -->
  <xacro:macro name="link_inertial" params="section">
    <inertial>
      <origin xyz="${section.center_of_mass.x} ${section.center_of_mass.y} ${section.center_of_mass.z}"
              rpy="${section.center_of_mass.roll} ${section.center_of_mass.pitch} ${section.center_of_mass.yaw}"/>
      <mass value="${section['mass']}"/>
      <xacro:if value="${'radius' in section}">
        <!-- A solid cylinder along z. -->
        <inertia ixx="${section.mass * (3 * section.radius**2 + section.length**2) / 12}" ixy="0" ixz="0"
                 iyy="${section.mass * (3 * section.radius**2 + section.length**2) / 12}" iyz="0"
                 izz="${0.5 * section.mass * section.radius**2}"/>
      </xacro:if>
      <xacro:unless value="${'radius' in section}">
        <inertia ixx="${section.inertia.ixx}" ixy="${section.inertia.ixy}" ixz="${section.inertia.ixz}"
                 iyy="${section.inertia.iyy}" iyz="${section.inertia.iyz}" izz="${section.inertia.izz}"/>
      </xacro:unless>
    </inertial>
  </xacro:macro>

  <!-- A joint placed by its calibrated pose, limited by the joint-limit file. -->
  <xacro:macro name="arm_joint" params="tf_prefix name parent child pose limits safety_limits:=false safety_pos_margin:=0.15">
    <joint name="${tf_prefix}${name}_joint" type="revolute">
      <parent link="${tf_prefix}${parent}"/>
      <child link="${tf_prefix}${child}"/>
      <origin xyz="${pose.x} ${pose.y} ${pose.z}" rpy="${pose.roll} ${pose.pitch} ${pose.yaw}"/>
      <axis xyz="0 0 1"/>
      <limit lower="${limits.min_position}" upper="${limits.max_position}"
             effort="${limits.max_effort}" velocity="${limits.max_velocity}"/>
      <xacro:if value="${safety_limits}">
        <safety_controller soft_lower_limit="${limits.min_position + safety_pos_margin}"
                           soft_upper_limit="${limits.max_position - safety_pos_margin}"
                           k_position="20" k_velocity="0.0"/>
      </xacro:if>
      <dynamics damping="0" friction="0"/>
    </joint>
  </xacro:macro>
</robot>
