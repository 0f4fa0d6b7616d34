<?xml version="1.0"?>
<!--
  A KUKA LWR4-like 7-DoF arm, written by the mopl project from the facts of the MOPL paper and its original task files
  (KUKA TABLE). It is a kinematic and collision model only: no inertia, no visuals.

  Layout (all lengths in metres, at q = 0 the arm points straight up along z):
    base (link_0) at the origin; joint a1 (axis z) at z = 0.11;
    shoulder: joint a2 (axis y) at z = 0.31  (0.31 base -> shoulder);
    joint a3 (axis z) half way up the upper arm, at z = 0.51;
    elbow: joint a4 (axis y) at z = 0.71     (0.40 shoulder -> elbow);
    joint a5 (axis z) half way up the forearm, at z = 0.91;
    wrist: joint a6 (axis y) at z = 1.10     (0.39 elbow -> wrist);
    flange: joint a7 (axis z) at z = 1.178   (0.078 wrist -> flange, as on the LWR4).
  The grasp centre is 0.285 beyond the flange (z = 1.463 at q = 0); it is not in this file:
  the code gives it as the chain's `tool` offset from link_7's frame.

  Limits: +-170 deg on a1, a3, a5, a7; +-120 deg on a2, a4, a6.

  Collision: one upright cylinder per arm link, kept a little short of the link's ends so that
  neighbours do not touch at q = 0; the gripper is an adapter cylinder, a palm box and two finger
  boxes with a 0.08 m gap between them (the objects are cylinders of radius 0.03).
-->
<robot name="kuka_lwr4">
  <link name="link_0">
    <collision>
      <origin xyz="0 0 0.055"/>
      <geometry><cylinder radius="0.10" length="0.11"/></geometry>
    </collision>
  </link>

  <joint name="a1" type="revolute">
    <parent link="link_0"/>
    <child link="link_1"/>
    <origin xyz="0 0 0.11"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9670597" upper="2.9670597" effort="176" velocity="1.9"/>
  </joint>

  <link name="link_1">
    <collision>
      <origin xyz="0 0 0.10"/>
      <geometry><cylinder radius="0.07" length="0.18"/></geometry>
    </collision>
  </link>

  <joint name="a2" type="revolute">
    <parent link="link_1"/>
    <child link="link_2"/>
    <origin xyz="0 0 0.20"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0943951" upper="2.0943951" effort="176" velocity="1.9"/>
  </joint>

  <link name="link_2">
    <collision>
      <origin xyz="0 0 0.10"/>
      <geometry><cylinder radius="0.07" length="0.18"/></geometry>
    </collision>
  </link>

  <joint name="a3" type="revolute">
    <parent link="link_2"/>
    <child link="link_3"/>
    <origin xyz="0 0 0.20"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9670597" upper="2.9670597" effort="100" velocity="2.2"/>
  </joint>

  <link name="link_3">
    <collision>
      <origin xyz="0 0 0.10"/>
      <geometry><cylinder radius="0.07" length="0.18"/></geometry>
    </collision>
  </link>

  <!-- The elbow. -->
  <joint name="a4" type="revolute">
    <parent link="link_3"/>
    <child link="link_4"/>
    <origin xyz="0 0 0.20"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0943951" upper="2.0943951" effort="100" velocity="2.2"/>
  </joint>

  <link name="link_4">
    <collision>
      <origin xyz="0 0 0.10"/>
      <geometry><cylinder radius="0.065" length="0.18"/></geometry>
    </collision>
  </link>

  <joint name="a5" type="revolute">
    <parent link="link_4"/>
    <child link="link_5"/>
    <origin xyz="0 0 0.20"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9670597" upper="2.9670597" effort="100" velocity="2.2"/>
  </joint>

  <link name="link_5">
    <collision>
      <origin xyz="0 0 0.095"/>
      <geometry><cylinder radius="0.065" length="0.17"/></geometry>
    </collision>
  </link>

  <!-- The wrist. -->
  <joint name="a6" type="revolute">
    <parent link="link_5"/>
    <child link="link_6"/>
    <origin xyz="0 0 0.19"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0943951" upper="2.0943951" effort="30" velocity="3.1"/>
  </joint>

  <link name="link_6">
    <collision>
      <origin xyz="0 0 0.035"/>
      <geometry><cylinder radius="0.055" length="0.06"/></geometry>
    </collision>
  </link>

  <!-- The flange turns about its own axis; link_7's frame is the flange. -->
  <joint name="a7" type="revolute">
    <parent link="link_6"/>
    <child link="link_7"/>
    <origin xyz="0 0 0.078"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9670597" upper="2.9670597" effort="30" velocity="3.1"/>
  </joint>

  <link name="link_7">
    <collision>
      <origin xyz="0 0 0.01"/>
      <geometry><cylinder radius="0.04" length="0.02"/></geometry>
    </collision>
  </link>

  <joint name="gripper_mount" type="fixed">
    <parent link="link_7"/>
    <child link="gripper"/>
    <origin xyz="0 0 0"/>
  </joint>

  <!-- A simple parallel gripper; its fingers open along y. -->
  <link name="gripper">
    <collision>
      <!-- Adapter from the flange to the palm: z in [0.025, 0.17]. -->
      <origin xyz="0 0 0.0975"/>
      <geometry><cylinder radius="0.04" length="0.145"/></geometry>
    </collision>
    <collision>
      <!-- Palm: z in [0.17, 0.22]. -->
      <origin xyz="0 0 0.195"/>
      <geometry><box size="0.06 0.14 0.05"/></geometry>
    </collision>
    <collision>
      <!-- Fingers: z in [0.22, 0.32], inner faces at y = +-0.04; the grasp centre z = 0.285. -->
      <origin xyz="0 0.05 0.27"/>
      <geometry><box size="0.02 0.02 0.10"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 -0.05 0.27"/>
      <geometry><box size="0.02 0.02 0.10"/></geometry>
    </collision>
  </link>
</robot>
