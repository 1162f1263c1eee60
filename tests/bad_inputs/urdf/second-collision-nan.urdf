<?xml version="1.0"?>
<robot name="case">
  <link name="base">
    <collision><geometry><mesh filename="meshes/box.stl"/></geometry></collision>
  </link>
  <link name="link1">
    <collision><geometry><mesh filename="meshes/box.stl"/></geometry></collision>
  </link>
  <link name="link2">
    <collision><geometry><mesh filename="meshes/box.stl"/></geometry></collision>
    <collision><origin xyz="0 0 5"/><geometry><box size="1 1 nan"/></geometry></collision>
  </link>
  <joint name="joint1" type="revolute">
    <parent link="base"/>
    <child link="link1"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" velocity="1" effort="1"/>
  </joint>
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" velocity="1" effort="1"/>
  </joint>
</robot>
