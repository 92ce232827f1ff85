<?xml version="1.0"?>
<robot name="degenerate">
  <link name="base_link"><collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision></link>
  <link name="plate"><collision><geometry><mesh filename="flat.obj"/></geometry></collision></link>
  <joint name="j" type="revolute">
    <parent link="base_link"/><child link="plate"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" velocity="1" effort="1"/>
  </joint>
</robot>
