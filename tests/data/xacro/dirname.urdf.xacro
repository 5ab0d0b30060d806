<?xml version="1.0"?>
<!-- An include through $(dirname), the directory of this file (PyPI's xacro 2.1.1 cannot
     substitute it), equal to find.urdf.xacro. Written for dynctl's xacro tests. -->
<robot name="wrist_only" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:include filename="$(dirname)/packages/dynctl_parts/urdf/wrist.xacro"/>
  <link name="base"/>
  <xacro:wrist prefix="" parent="base">
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
  </xacro:wrist>
</robot>
