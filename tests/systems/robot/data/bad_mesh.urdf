<?xml version="1.0"?>
<robot name="bad_mesh">
  <link name="base"/>
  <link name="hand">
    <visual>
      <geometry><mesh filename="meshes/broken.stl"/></geometry>
    </visual>
  </link>
  <joint name="j" type="fixed">
    <parent link="base"/><child link="hand"/>
  </joint>
</robot>
