<?xml version="1.0"?>
<!-- Seed: two revolute joints in a chain, one shape of each kind. -->
<robot name="two_link">
  <link name="base">
    <collision><geometry><box size="0.2 0.2 0.1"/></geometry></collision>
  </link>
  <joint name="j1" type="revolute">
    <parent link="base"/>
    <child link="upper"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14" upper="3.14" effort="1" velocity="1"/>
  </joint>
  <link name="upper">
    <collision>
      <origin xyz="0 0 0.25"/>
      <geometry><cylinder radius="0.05" length="0.5"/></geometry>
    </collision>
  </link>
  <joint name="j2" type="continuous">
    <parent link="upper"/>
    <child link="lower"/>
    <origin xyz="0 0 0.5" rpy="0 1.5708 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="lower">
    <collision>
      <origin xyz="0 0 0.2"/>
      <geometry><capsule radius="0.04" length="0.3"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0.4"/>
      <geometry><sphere radius="0.05"/></geometry>
    </collision>
  </link>
</robot>
