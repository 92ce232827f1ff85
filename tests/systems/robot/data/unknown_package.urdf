<?xml version="1.0"?>
<robot name="unknown_package">
  <link name="base">
    <collision>
      <geometry><mesh filename="package://nowhere/meshes/box.stl"/></geometry>
    </collision>
  </link>
</robot>
