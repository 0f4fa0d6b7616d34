<?xml version="1.0"?>
<!-- Bad input: a robot whose only joint is fixed: nothing moves. -->
<robot name="statue">
  <link name="base">
    <collision>
      <geometry><cylinder radius="0.05" length="0.3"/></geometry>
    </collision>
  </link>
  <link name="head"/>
  <joint name="neck" type="fixed">
    <parent link="base"/>
    <child link="head"/>
    <origin xyz="0 0 0.3"/>
  </joint>
</robot>
