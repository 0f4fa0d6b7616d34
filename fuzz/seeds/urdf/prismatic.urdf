<?xml version="1.0"?>
<!-- Seed: a prismatic joint (a lift) under a revolute one, with a non-unit axis. -->
<robot name="prismatic">
  <link name="rail">
    <collision><geometry><box size="0.1 0.1 1.0"/></geometry></collision>
  </link>
  <joint name="lift" type="prismatic">
    <parent link="rail"/>
    <child link="carriage"/>
    <axis xyz="0 0 2"/>
    <limit lower="0" upper="0.8" effort="10" velocity="0.5"/>
  </joint>
  <link name="carriage">
    <collision><geometry><cylinder radius="0.08" length="0.1"/></geometry></collision>
  </link>
  <joint name="wrist" type="revolute">
    <parent link="carriage"/>
    <child link="hand"/>
    <origin xyz="0.1 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.5" upper="0.5" effort="1" velocity="1"/>
  </joint>
  <link name="hand"/>
</robot>
