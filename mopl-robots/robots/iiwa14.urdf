<?xml version="1.0"?>
<!--
  The KUKA LBR iiwa 14 R820, written by the mopl project: the published kinematics and joint
  limits of the arm, and collision geometry of the project's own (cylinders and spheres that
  cover each link's housing; no meshes, so the model loads from anywhere). A kinematic and
  collision model only: no inertia, no visuals.

  Lengths as KUKA publishes them: base to A2 0.36 m, A2 to A4 0.42 m, A4 to A6 0.40 m, A6 to
  the flange 0.126 m. Each joint turns about its own z axis; its origin in the parent link's
  frame (m, rad):
    joint_1 (0, 0, 0.1575)                       joint_2 (0, 0, 0.2025) rpy (pi/2, 0, pi)
    joint_3 (0, 0.2045, 0) rpy (pi/2, 0, pi)     joint_4 (0, 0, 0.2155) rpy (pi/2, 0, 0)
    joint_5 (0, 0.1845, 0) rpy (-pi/2, pi, 0)    joint_6 (0, 0, 0.2155) rpy (pi/2, 0, 0)
    joint_7 (0, 0.081, 0) rpy (-pi/2, pi, 0)     flange (iiwa_link_ee) 0.045 along link_7's z
  Limits: A1, A3, A5 ±170°, A2, A4, A6 ±120°, A7 ±175°.

  Collision: the housings are about 0.17 m across at the shoulder and 0.135 m from the elbow
  out; each link is covered by a cylinder along it and a sphere at the joint it carries.
-->
<robot name="iiwa14">
  <link name="iiwa_link_0">
    <collision>
      <origin xyz="-0.01 0 0.08"/>
      <geometry><cylinder radius="0.12" length="0.16"/></geometry>
    </collision>
  </link>

  <joint name="iiwa_joint_1" type="revolute">
    <parent link="iiwa_link_0"/>
    <child link="iiwa_link_1"/>
    <origin xyz="0 0 0.1575"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9670597" upper="2.9670597" effort="320" velocity="1.4835"/>
  </joint>

  <link name="iiwa_link_1">
    <collision>
      <origin xyz="0 0 0.09"/>
      <geometry><cylinder radius="0.085" length="0.16"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 -0.03 0.2025"/>
      <geometry><sphere radius="0.09"/></geometry>
    </collision>
  </link>

  <joint name="iiwa_joint_2" type="revolute">
    <parent link="iiwa_link_1"/>
    <child link="iiwa_link_2"/>
    <origin xyz="0 0 0.2025" rpy="1.5707963267949 0 3.14159265358979"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.0943951" upper="2.0943951" effort="320" velocity="1.4835"/>
  </joint>

  <link name="iiwa_link_2">
    <collision>
      <origin xyz="0 0.1 0.03" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.08" length="0.12"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0.2045 0.03"/>
      <geometry><sphere radius="0.08"/></geometry>
    </collision>
  </link>

  <joint name="iiwa_joint_3" type="revolute">
    <parent link="iiwa_link_2"/>
    <child link="iiwa_link_3"/>
    <origin xyz="0 0.2045 0" rpy="1.5707963267949 0 3.14159265358979"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9670597" upper="2.9670597" effort="176" velocity="1.7453"/>
  </joint>

  <link name="iiwa_link_3">
    <collision>
      <origin xyz="0 0 0.1"/>
      <geometry><cylinder radius="0.07" length="0.16"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0.03 0.2155"/>
      <geometry><sphere radius="0.075"/></geometry>
    </collision>
  </link>

  <joint name="iiwa_joint_4" type="revolute">
    <parent link="iiwa_link_3"/>
    <child link="iiwa_link_4"/>
    <origin xyz="0 0 0.2155" rpy="1.5707963267949 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.0943951" upper="2.0943951" effort="176" velocity="1.3090"/>
  </joint>

  <link name="iiwa_link_4">
    <collision>
      <origin xyz="0 0.1 0.03" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.068" length="0.11"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0.1845 0.02"/>
      <geometry><sphere radius="0.07"/></geometry>
    </collision>
  </link>

  <joint name="iiwa_joint_5" type="revolute">
    <parent link="iiwa_link_4"/>
    <child link="iiwa_link_5"/>
    <origin xyz="0 0.1845 0" rpy="-1.5707963267949 3.14159265358979 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9670597" upper="2.9670597" effort="110" velocity="2.2689"/>
  </joint>

  <link name="iiwa_link_5">
    <collision>
      <origin xyz="0 0 0.09"/>
      <geometry><cylinder radius="0.068" length="0.14"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0.02 0.2155"/>
      <geometry><sphere radius="0.07"/></geometry>
    </collision>
  </link>

  <joint name="iiwa_joint_6" type="revolute">
    <parent link="iiwa_link_5"/>
    <child link="iiwa_link_6"/>
    <origin xyz="0 0 0.2155" rpy="1.5707963267949 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.0943951" upper="2.0943951" effort="40" velocity="2.3562"/>
  </joint>

  <link name="iiwa_link_6">
    <collision>
      <origin xyz="0 0.0 0.0"/>
      <geometry><sphere radius="0.075"/></geometry>
    </collision>
  </link>

  <joint name="iiwa_joint_7" type="revolute">
    <parent link="iiwa_link_6"/>
    <child link="iiwa_link_7"/>
    <origin xyz="0 0.081 0" rpy="-1.5707963267949 3.14159265358979 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.0543262" upper="3.0543262" effort="40" velocity="2.3562"/>
  </joint>

  <link name="iiwa_link_7">
    <collision>
      <origin xyz="0 0 0.02"/>
      <geometry><cylinder radius="0.052" length="0.05"/></geometry>
    </collision>
  </link>

  <joint name="iiwa_joint_ee" type="fixed">
    <parent link="iiwa_link_7"/>
    <child link="iiwa_link_ee"/>
    <origin xyz="0 0 0.045"/>
  </joint>

  <link name="iiwa_link_ee"/>
</robot>
