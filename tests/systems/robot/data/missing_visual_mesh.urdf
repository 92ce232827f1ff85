<?xml version="1.0"?>
<robot name="missing_visual_mesh">
  <link name="base"/>
  <link name="pedestal">
    <visual>
      <geometry><mesh filename="meshes/no_such_pedestal.dae"/></geometry>
    </visual>
    <visual>
      <geometry><box size="0.1 0.1 0.1"/></geometry>
    </visual>
    <collision>
      <geometry><box size="0.2 0.2 0.5"/></geometry>
    </collision>
  </link>
  <joint name="j" type="fixed">
    <parent link="base"/><child link="pedestal"/>
  </joint>
</robot>
