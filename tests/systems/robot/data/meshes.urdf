<?xml version="1.0"?>
<!-- One link per way of naming a mesh, with scale and origin. -->
<robot name="meshes">
  <material name="red"><color rgba="1 0 0 1"/></material>
  <link name="base">
    <collision>
      <geometry><box size="0.4 0.3 0.2"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0.5"/>
      <geometry><cylinder radius="0.05" length="0.3"/></geometry>
    </collision>
    <visual>
      <geometry><sphere radius="0.1"/></geometry>
      <material name="red"/>
    </visual>
  </link>
  <link name="package_link">
    <collision name="scaled">
      <origin xyz="1 2 3" rpy="0 0 1.5707963267948966"/>
      <geometry><mesh filename="package://testpkg/meshes/box.stl" scale="2 3 4"/></geometry>
    </collision>
    <visual>
      <geometry><mesh filename="package://testpkg/meshes/box.stl"/></geometry>
    </visual>
  </link>
  <link name="relative_link">
    <collision>
      <geometry><mesh filename="meshes/box.obj"/></geometry>
    </collision>
    <visual>
      <geometry><mesh filename="meshes/box.stl"/></geometry>
    </visual>
  </link>
  <link name="file_uri_link">
    <collision>
      <geometry><mesh filename="file://meshes/tall_zup.dae"/></geometry>
    </collision>
    <visual>
      <geometry><mesh filename="meshes/tall_yup.dae"/></geometry>
    </visual>
  </link>
  <joint name="to_package" type="fixed">
    <parent link="base"/><child link="package_link"/>
  </joint>
  <joint name="to_relative" type="fixed">
    <parent link="base"/><child link="relative_link"/>
  </joint>
  <joint name="to_file_uri" type="fixed">
    <parent link="base"/><child link="file_uri_link"/>
  </joint>
</robot>
