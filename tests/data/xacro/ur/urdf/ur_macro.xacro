<?xml version="1.0"?>
<robot xmlns:xacro="http://wiki.ros.org/xacro">
  <xacro:include filename="$(find dynctl_ur_description)/urdf/inc/ur_common.xacro"/>

  <xacro:macro name="ur_robot" params="
    name
    tf_prefix
    parent
    *origin
    joint_limits_parameters_file
    kinematics_parameters_file
    physical_parameters_file
    safety_limits:=false
    safety_pos_margin:=0.15">

    <xacro:read_model_data
      joint_limits_parameters_file="${joint_limits_parameters_file}"
      kinematics_parameters_file="${kinematics_parameters_file}"
      physical_parameters_file="${physical_parameters_file}"/>

    <joint name="${tf_prefix}base_joint" type="fixed">
      <parent link="${parent}"/>
      <child link="${tf_prefix}base_link"/>
      <xacro:insert_block name="origin"/>
    </joint>
    <link name="${tf_prefix}base_link"/>
    <!-- ROS's base frame points the other way (REP-103 vs. the controller's frame). -->
    <link name="${tf_prefix}base_link_inertia">
      <xacro:link_inertial section="${sec_inertia['base']}"/>
    </link>
    <joint name="${tf_prefix}base_link-base_link_inertia" type="fixed">
      <parent link="${tf_prefix}base_link"/>
      <child link="${tf_prefix}base_link_inertia"/>
      <origin xyz="0 0 0" rpy="0 0 ${pi}"/>
    </joint>

    <xacro:property name="chain" value="${['shoulder', 'upper_arm', 'forearm', 'wrist_1', 'wrist_2', 'wrist_3']}"/>
    <xacro:property name="joint_names" value="${['shoulder_pan', 'shoulder_lift', 'elbow', 'wrist_1', 'wrist_2', 'wrist_3']}"/>
    <xacro:macro name="chain_link" params="k">
      <link name="${tf_prefix}${chain[k]}_link">
        <xacro:link_inertial section="${sec_inertia[chain[k]]}"/>
      </link>
      <xacro:arm_joint tf_prefix="${tf_prefix}" name="${joint_names[k]}"
                       parent="${'base_link_inertia' if k == 0 else chain[k - 1] + '_link'}"
                       child="${chain[k]}_link" pose="${sec_kinematics[chain[k]]}"
                       limits="${sec_limits[joint_names[k]]}"
                       safety_limits="${safety_limits}" safety_pos_margin="${safety_pos_margin}"/>
      <xacro:if value="${k + 1 &lt; len(chain)}">
        <xacro:chain_link k="${k + 1}"/>
      </xacro:if>
    </xacro:macro>
    <xacro:chain_link k="0"/>

    <link name="${tf_prefix}flange"/>
    <joint name="${tf_prefix}wrist_3-flange" type="fixed">
      <parent link="${tf_prefix}wrist_3_link"/>
      <child link="${tf_prefix}flange"/>
      <origin xyz="0 0 0" rpy="0 ${-pi/2.0} ${-pi/2.0}"/>
    </joint>
    <link name="${tf_prefix}tool0"/>
    <joint name="${tf_prefix}flange-tool0" type="fixed">
      <origin xyz="0 0 0" rpy="${pi/2.0} 0 ${pi/2.0}"/>
      <parent link="${tf_prefix}flange"/>
      <child link="${tf_prefix}tool0"/>
    </joint>
  </xacro:macro>
</robot>
