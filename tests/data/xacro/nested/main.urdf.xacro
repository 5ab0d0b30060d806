<?xml version="1.0"?>
<!-- Nested includes: a relative one, which includes from a package ($(find)), which loads a
     YAML file. Written for dynctl's xacro tests. -->
<robot name="nested" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:include filename="parts/arm.xacro"/>
  <xacro:property name="base_height" value="0.2"/>
  <link name="base"/>
  <xacro:arm prefix="left_" parent="base" y="0.25"/>
  <xacro:arm prefix="right_" parent="base" y="${-0.25}" flip="true"/>
</robot>
