<?xml version="1.0"?>
<!-- Error test: an argument used but never declared. -->
<robot name="broken" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <link name="$(arg base_name)"/>
</robot>
