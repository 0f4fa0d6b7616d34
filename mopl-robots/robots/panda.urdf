<?xml version="1.0"?>
<!--
  The Franka Emika Panda, written by the mopl project: the published kinematics and joint limits
  of the arm (joint frames, axes and ranges as Franka documents them), the Franka Hand's
  mounting and finger travel, and collision geometry of the project's own (cylinders and
  spheres that cover each link's housing; no meshes, so the model loads from anywhere). It is
  a kinematic and collision model only: no inertia, no visuals.

  Frames (m, rad), each joint's origin in its parent link's frame, every joint turning about
  its own z axis:
    joint1 (0, 0, 0.333)            joint2 (0, 0, 0)      rpy (-pi/2, 0, 0)
    joint3 (0, -0.316, 0) rpy (pi/2, 0, 0)                joint4 (0.0825, 0, 0) rpy (pi/2, 0, 0)
    joint5 (-0.0825, 0.384, 0) rpy (-pi/2, 0, 0)          joint6 (0, 0, 0) rpy (pi/2, 0, 0)
    joint7 (0.088, 0, 0) rpy (pi/2, 0, 0)                 flange (link8) 0.107 along link7's z
  The hand is fixed to the flange turned by -pi/4 about z; its fingers slide 0-0.04 m each
  along the hand's y axis, the right one mimicking the left. The tool centre point lies
  0.1034 m beyond the hand frame: scenarios give it as the chain's `tool` offset from
  `panda_hand`.

  Collision: the links' housings are about 0.12 m across; each is covered by a cylinder along
  the link and spheres at its joints, kept clear of the neighbouring links' covers at the
  joints where the arm folds least.
-->
<robot name="panda">
  <link name="panda_link0">
    <collision>
      <origin xyz="-0.04 0 0.07"/>
      <geometry><cylinder radius="0.09" length="0.14"/></geometry>
    </collision>
  </link>

  <joint name="panda_joint1" type="revolute">
    <parent link="panda_link0"/>
    <child link="panda_link1"/>
    <origin xyz="0 0 0.333"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="87" velocity="2.175"/>
  </joint>

  <link name="panda_link1">
    <collision>
      <origin xyz="0 0 -0.1"/>
      <geometry><cylinder radius="0.06" length="0.12"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
    </collision>
  </link>

  <joint name="panda_joint2" type="revolute">
    <parent link="panda_link1"/>
    <child link="panda_link2"/>
    <origin xyz="0 0 0" rpy="-1.5707963 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.7628" upper="1.7628" effort="87" velocity="2.175"/>
  </joint>

  <link name="panda_link2">
    <collision>
      <origin xyz="0 -0.16 0" rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.06" length="0.14"/></geometry>
    </collision>
  </link>

  <joint name="panda_joint3" type="revolute">
    <parent link="panda_link2"/>
    <child link="panda_link3"/>
    <origin xyz="0 -0.316 0" rpy="1.5707963 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="87" velocity="2.175"/>
  </joint>

  <link name="panda_link3">
    <collision>
      <origin xyz="0 0 -0.07"/>
      <geometry><cylinder radius="0.06" length="0.1"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.0825 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
    </collision>
  </link>

  <joint name="panda_joint4" type="revolute">
    <parent link="panda_link3"/>
    <child link="panda_link4"/>
    <origin xyz="0.0825 0 0" rpy="1.5707963 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.0718" upper="-0.0698" effort="87" velocity="2.175"/>
  </joint>

  <link name="panda_link4">
    <collision>
      <origin xyz="-0.0825 0.09 0" rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.055" length="0.06"/></geometry>
    </collision>
  </link>

  <joint name="panda_joint5" type="revolute">
    <parent link="panda_link4"/>
    <child link="panda_link5"/>
    <origin xyz="-0.0825 0.384 0" rpy="-1.5707963 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="12" velocity="2.61"/>
  </joint>

  <link name="panda_link5">
    <collision>
      <origin xyz="0 0 -0.18"/>
      <geometry><cylinder radius="0.055" length="0.16"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0.07 -0.03"/>
      <geometry><sphere radius="0.05"/></geometry>
    </collision>
  </link>

  <joint name="panda_joint6" type="revolute">
    <parent link="panda_link5"/>
    <child link="panda_link6"/>
    <origin xyz="0 0 0" rpy="1.5707963 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.0175" upper="3.7525" effort="12" velocity="2.61"/>
  </joint>

  <link name="panda_link6">
    <collision>
      <origin xyz="0.044 0 0" rpy="0 1.5707963 0"/>
      <geometry><cylinder radius="0.045" length="0.06"/></geometry>
    </collision>
  </link>

  <joint name="panda_joint7" type="revolute">
    <parent link="panda_link6"/>
    <child link="panda_link7"/>
    <origin xyz="0.088 0 0" rpy="1.5707963 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="12" velocity="2.61"/>
  </joint>

  <link name="panda_link7">
    <collision>
      <origin xyz="0 0 0.06"/>
      <geometry><cylinder radius="0.045" length="0.06"/></geometry>
    </collision>
  </link>

  <joint name="panda_joint8" type="fixed">
    <parent link="panda_link7"/>
    <child link="panda_link8"/>
    <origin xyz="0 0 0.107"/>
  </joint>

  <link name="panda_link8"/>

  <joint name="panda_hand_joint" type="fixed">
    <parent link="panda_link8"/>
    <child link="panda_hand"/>
    <origin xyz="0 0 0" rpy="0 0 -0.7853982"/>
  </joint>

  <link name="panda_hand">
    <collision>
      <origin xyz="0 0 0.03"/>
      <geometry><box size="0.06 0.2 0.05"/></geometry>
    </collision>
  </link>

  <joint name="panda_finger_joint1" type="prismatic">
    <parent link="panda_hand"/>
    <child link="panda_leftfinger"/>
    <origin xyz="0 0 0.0584"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.04" effort="20" velocity="0.2"/>
  </joint>

  <link name="panda_leftfinger">
    <collision>
      <origin xyz="0 0.01 0.027"/>
      <geometry><box size="0.02 0.02 0.05"/></geometry>
    </collision>
  </link>

  <joint name="panda_finger_joint2" type="prismatic">
    <parent link="panda_hand"/>
    <child link="panda_rightfinger"/>
    <origin xyz="0 0 0.0584"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.04" effort="20" velocity="0.2"/>
    <mimic joint="panda_finger_joint1"/>
  </joint>

  <link name="panda_rightfinger">
    <collision>
      <origin xyz="0 -0.01 0.027"/>
      <geometry><box size="0.02 0.02 0.05"/></geometry>
    </collision>
  </link>
</robot>
