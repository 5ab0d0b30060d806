<?xml version="1.0"?>
<!-- Error test: an undefined property inside a macro defined in an included file. -->
<robot name="broken" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:include filename="lib.xacro"/>
  <link name="base"/>
  <xacro:body name="arm"/>
</robot>
