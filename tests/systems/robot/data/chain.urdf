<?xml version="1.0"?>
<!-- A small tree whose link poses can be checked by hand (see test_robot_model.cpp). -->
<robot name="chain">
  <link name="base"/>
  <link name="a"/>
  <link name="b"/>
  <link name="c"/>
  <link name="tip"/>
  <link name="wheel"/>
  <link name="flag"/>
  <link name="flag_tip"/>

  <joint name="yaw" type="revolute">
    <parent link="base"/>
    <child link="a"/>
    <origin xyz="0 0 1"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.2" upper="3.2" velocity="2.0" effort="10"/>
  </joint>
  <joint name="pitch" type="revolute">
    <parent link="a"/>
    <child link="b"/>
    <origin xyz="1 0 0"/>
    <axis xyz="0 2 0"/>  <!-- not unit length: selfsim normalises it -->
    <limit lower="-1.6" upper="1.6" velocity="1.5" effort="5"/>
  </joint>
  <joint name="slide" type="prismatic">
    <parent link="b"/>
    <child link="c"/>
    <origin xyz="1 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0.5" velocity="0.1" effort="100"/>
  </joint>
  <joint name="tip_joint" type="fixed">
    <parent link="c"/>
    <child link="tip"/>
    <origin xyz="0.5 0 0" rpy="0 0 1.5707963267948966"/>
  </joint>
  <joint name="spin" type="continuous">
    <parent link="base"/>
    <child link="wheel"/>
    <origin xyz="0 1 0"/>
    <axis xyz="0 0 1"/>
    <limit velocity="6.0" effort="1"/>
  </joint>
  <joint name="follower" type="revolute">
    <parent link="base"/>
    <child link="flag"/>
    <origin xyz="0 -1 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" velocity="4.0" effort="1"/>
    <mimic joint="yaw" multiplier="0.5" offset="0.1"/>
  </joint>
  <joint name="flag_tip_joint" type="fixed">
    <parent link="flag"/>
    <child link="flag_tip"/>
    <origin xyz="1 0 0"/>
  </joint>
</robot>
