<?xml version="1.0"?>
<!-- Fuzz seed: every geometry kind, mimic with offset, prismatic and fixed joints, visual-only
     links, named elements, package paths and the meshes that cannot be used. -->
<robot name="seed">
  <link name="base">
    <collision name="plate"><origin xyz="0 0 0.01" rpy="0 0 0"/><geometry><box size="0.2 0.2 0.02"/></geometry></collision>
    <collision name="post"><origin xyz="0 0 0.1" rpy="0 0.3 0"/><geometry><cylinder radius="0.03" length="0.2"/></geometry></collision>
  </link>
  <link name="arm">
    <collision><origin xyz="0 0 0.05" rpy="0.1 0.2 0.3"/><geometry><mesh filename="package://humanoid/meshes/hand.obj" scale="1 2 1"/></geometry></collision>
    <collision><geometry><mesh filename="meshes/two-parts.obj"/></geometry></collision>
  </link>
  <link name="tool">
    <visual><geometry><sphere radius="0.04"/></geometry></visual>
  </link>
  <link name="slider">
    <collision><geometry><mesh filename="file:///nowhere/collinear.obj"/></geometry></collision>
    <visual><geometry><mesh filename="lines-and-points-only.obj"/></geometry></visual>
  </link>
  <link name="broken">
    
    <collision><geometry><box size="0.01 0.01 0.01"/></geometry></collision>
  </link>
  <joint name="shoulder" type="revolute">
    <parent link="base"/><child link="arm"/>
    <origin xyz="0 0 0.3" rpy="0 0 1.5707963267948966"/><axis xyz="0 1 0"/>
    <limit lower="-1" upper="2" velocity="1.5" effort="1"/>
  </joint>
  <joint name="wrist" type="continuous">
    <parent link="arm"/><child link="tool"/>
    <origin xyz="0.1 0 0.2" rpy="0 -1.5707963267948966 0"/><axis xyz="0 0 1"/>
    <limit velocity="2" effort="1"/>
    <mimic joint="shoulder" multiplier="-2" offset="0.25"/>
  </joint>
  <joint name="rail" type="prismatic">
    <parent link="base"/><child link="slider"/>
    <origin xyz="0.2 0 0" rpy="0 0 0"/><axis xyz="1 0 0"/>
    <limit lower="0.1" upper="0.4" velocity="0.5" effort="1"/>
    <mimic joint="wrist" multiplier="0.5" offset="0.15"/>
  </joint>
  <joint name="weld" type="fixed">
    <parent link="slider"/><child link="broken"/>
    <origin xyz="0 0.1 0" rpy="0.5 0 0"/>
  </joint>
</robot>
