<?xml version="1.0"?>
<!-- Error test: a URDF error (a zero axis) in what a macro of an included file expands to. -->
<robot name="broken" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:include filename="lib.xacro"/>
  <link name="base"/>
  <link name="arm"/>
  <xacro:hinge parent="base" child="arm"/>
</robot>
