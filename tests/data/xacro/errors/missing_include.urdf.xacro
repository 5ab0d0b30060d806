<?xml version="1.0"?>
<!-- Error test: an include of a file that does not exist. -->
<robot name="broken" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <link name="base"/>
  <xacro:include filename="parts/does_not_exist.xacro"/>
</robot>
