<?xml version="1.0"?>
<!-- Shapes whose distances are known analytically (tests/core/guard/oracle_test.cpp).
     wall: a 0.2 m box at the origin. slider: a 0.1 m cube mesh (cube.obj) sliding along x
     (joint "slide"), so the gap between them is slide - 0.15. arm: a sphere of radius
     0.05 at 0.5 m from the "swing" axis (z, through (0, 0, 1)). -->
<robot name="oracle">
  <link name="base_link"/>
  <link name="wall">
    <collision><geometry><box size="0.2 0.2 0.2"/></geometry></collision>
  </link>
  <link name="slider">
    <collision><geometry><mesh filename="cube.obj"/></geometry></collision>
  </link>
  <link name="arm">
    <collision><origin xyz="0.5 0 0"/><geometry><sphere radius="0.05"/></geometry></collision>
  </link>
  <link name="post">
    <collision><origin xyz="0 0 0.3"/><geometry><cylinder radius="0.03" length="0.2"/></geometry></collision>
  </link>
  <joint name="wall_joint" type="fixed"><parent link="base_link"/><child link="wall"/></joint>
  <joint name="slide" type="prismatic">
    <parent link="base_link"/><child link="slider"/><axis xyz="1 0 0"/>
    <limit lower="0" upper="1" velocity="0.5" effort="10"/>
  </joint>
  <joint name="swing" type="revolute">
    <parent link="base_link"/><child link="arm"/><origin xyz="0 0 1"/><axis xyz="0 0 1"/>
    <limit lower="-3.2" upper="3.2" velocity="2" effort="10"/>
  </joint>
  <joint name="lift" type="prismatic">
    <parent link="base_link"/><child link="post"/><origin xyz="0 -0.6 0"/><axis xyz="0 0 1"/>
    <limit lower="-0.5" upper="0.5" velocity="1" effort="10"/>
  </joint>
</robot>
