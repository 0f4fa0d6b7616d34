<?xml version="1.0"?>
<!-- Seed: a revolute joint followed by a fixed tool flange (a tool link that does not move). -->
<robot name="fixed_joint">
  <link name="base"/>
  <joint name="turn" type="revolute">
    <parent link="base"/>
    <child link="arm"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
  <link name="arm">
    <collision><geometry><box size="0.5 0.05 0.05"/></geometry></collision>
  </link>
  <joint name="flange" type="fixed">
    <parent link="arm"/>
    <child link="tool"/>
    <origin xyz="0.25 0 0" rpy="0 0 0.5"/>
  </joint>
  <link name="tool">
    <collision><geometry><sphere radius="0.03"/></geometry></collision>
  </link>
</robot>
