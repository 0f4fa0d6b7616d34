<?xml version="1.0"?>
<!-- Bad input: a collision mesh in COLLADA format, which mopl cannot read. -->
<robot name="small_arm">
  <link name="base">
    <collision>
      <origin xyz="0 0 0.15"/>
      <geometry><cylinder radius="0.05" length="0.3"/></geometry>
    </collision>
  </link>
  <link name="link1">
    <collision>
      <origin xyz="0 0 0.15"/>
      <geometry><mesh filename="link1.dae"/></geometry>
    </collision>
  </link>
  <joint name="j1" type="revolute">
    <parent link="base"/>
    <child link="link1"/>
    <origin xyz="0 0 0.3"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5" upper="1.5" effort="10" velocity="1"/>
  </joint>
</robot>
