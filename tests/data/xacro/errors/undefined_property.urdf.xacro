<?xml version="1.0"?>
<!-- Error test: a property that is never defined. -->
<robot name="broken" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:property name="width" value="0.1"/>
  <link name="base"/>
  <link name="${prefix}arm"/>
</robot>
