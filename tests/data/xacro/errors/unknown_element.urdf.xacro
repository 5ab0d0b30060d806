<?xml version="1.0"?>
<!-- Error test: an element in the xacro namespace that is neither a directive nor a macro. -->
<robot name="broken" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <link name="base"/>
  <xacro:loop count="3"/>
</robot>
