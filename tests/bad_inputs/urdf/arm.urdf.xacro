<?xml version="1.0"?>
<robot name="arm" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:property name="length" value="0.3"/>
  <link name="base"><collision><geometry><box size="${length} 0.1 0.1"/></geometry></collision></link>
</robot>
