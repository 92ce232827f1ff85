<?xml version="1.0"?>
<robot name="bad_mimic">
  <link name="base"/>
  <link name="a"/>
  <joint name="j" type="continuous">
    <parent link="base"/><child link="a"/>
    <mimic joint="no_such_joint"/>
  </joint>
</robot>
