<?xml version="1.0"?>
<robot name="malformed">
  <link name="base">
  <link name="arm"/>
  <joint name="j" type="fixed">
    <parent link="base"/><child link="arm"/>
  </joint>
</robot>
