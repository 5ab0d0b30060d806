<?xml version="1.0"?>
<!-- Error test: an expression that does not parse. -->
<robot name="broken" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:property name="l" value="0.3"/>
  <link name="base">
    <inertial>
      <origin xyz="0 0 ${l * / 2}"/>
    </inertial>
  </link>
</robot>
