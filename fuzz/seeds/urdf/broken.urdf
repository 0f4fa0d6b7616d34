<?xml version="1.0"?>
<!-- Seed: refused input. The joint names a missing child, has an unknown type and swapped limits. -->
<robot name="broken">
  <link name="a"/>
  <joint name="bad" type="hinge">
    <parent link="a"/>
    <child link="nowhere"/>
    <limit lower="1" upper="-1" effort="1" velocity="1"/>
  </joint>
  <joint name="worse" type="revolute">
    <parent link="a"/>
    <child link="a"/>
    <axis xyz="0 0 0"/>
    <limit lower="1" upper="-1" effort="1" velocity="1"/>
