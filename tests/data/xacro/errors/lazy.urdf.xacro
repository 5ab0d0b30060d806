<?xml version="1.0"?>
<!-- Error test: a property whose value uses an undefined one, evaluated where it is used. -->
<robot name="broken" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:property name="length" value="${2 * segment}"/>
  <link name="base"/>
  <link name="arm_${length}"/>
</robot>
