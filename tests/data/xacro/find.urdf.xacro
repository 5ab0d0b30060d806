<?xml version="1.0"?>
<!-- The $(find) twin of package_url.urdf.xacro. Written for dynctl's xacro tests. -->
<robot name="wrist_only" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:include filename="$(find dynctl_parts)/urdf/wrist.xacro"/>
  <link name="base"/>
  <xacro:wrist prefix="" parent="base">
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
  </xacro:wrist>
</robot>
