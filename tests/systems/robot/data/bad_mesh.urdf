<?xml version="1.0"?>
<robot name="bad_mesh">
  <link name="base"/>
  <link name="hand">
    <collision>
      <geometry><mesh filename="meshes/broken.stl"/></geometry>
    </collision>
  </link>
  <joint name="j" type="fixed">
    <parent link="base"/><child link="hand"/>
  </joint>
</robot>
