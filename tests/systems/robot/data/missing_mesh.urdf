<?xml version="1.0"?>
<robot name="missing_mesh">
  <link name="base"/>
  <link name="forearm">
    <collision>
      <geometry><mesh filename="meshes/no_such_forearm.stl"/></geometry>
    </collision>
  </link>
  <joint name="j" type="fixed">
    <parent link="base"/><child link="forearm"/>
  </joint>
</robot>
