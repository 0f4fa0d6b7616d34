<?xml version="1.0"?>
<!--
  A humanoid torso and right arm in the manner of Meka Robotics' M1 (MEKA CLEAN-UP of the MOPL
  paper), written by the mopl project from the facts of the MOPL paper and its original task files: 3 torso joints and 7 arm
  joints, all revolute, with the limits given there (degrees below), an upper arm and a forearm
  of 0.28 m each, and a hand whose palm and back are distinct flat surfaces. A kinematic and
  collision model only: no inertia, no visuals. Every collision shape is one convex piece (a
  box or a cylinder), so each link is a bounding convex decomposition of itself.

  Frames (metres; at q = 0 the torso is upright and the arm hangs straight down):
    base (pelvis) at the origin, z up, facing +x;
    torso_yaw (axis z, [-60, 45]) at z = 0.30;
    torso_pitch_1 (axis y, [-6, 15]; positive leans forward) at z = 0.32;
    torso_pitch_2 (axis y, [-6, 15]) at z = 0.60;
    right shoulder 0.22 to the right (-y) and 0.26 above torso_pitch_2:
      j0 flexion (axis -y, [-10, 110]; positive raises the arm forward),
      j1 abduction (axis -x, [-24, 40]; positive lifts it out to the side),
      j2 humeral rotation (axis z, [-85, 0]);
    elbow 0.28 below the shoulder: j3 (axis -y, [0, 45]; positive bends the forearm forward);
    j4 forearm roll (axis z, [-10, 170]);
    wrist 0.28 below the elbow: j5 pitch (axis -y, [-45, 45]), j6 yaw (axis x, [-60, 60]);
    the hand hangs below the wrist along -z: a palm plate (palm face towards +x, back face
    towards -x) and two fingers that stand off the palm face on either side, 0.09 m apart.
  The tool frame `grasp` is the centre of a grasped bottle: 0.0475 m in front of the wrist axis
  along +x (the palm face at 0.0125 plus a bottle radius of 0.035) and 0.07 m below the wrist.
  Its z axis is the palm's normal (pointing out of the palm), its x axis points along the
  fingers (down the hand), its y axis across the palm.
-->
<robot name="meka_torso_arm">
  <link name="base">
    <collision>
      <origin xyz="0 0 0.15"/>
      <geometry><cylinder radius="0.12" length="0.28"/></geometry>
    </collision>
  </link>

  <joint name="torso_yaw" type="revolute">
    <parent link="base"/><child link="torso_0"/>
    <origin xyz="0 0 0.30"/><axis xyz="0 0 1"/>
    <limit lower="-1.0471976" upper="0.7853982" effort="1" velocity="1"/>
  </joint>
  <link name="torso_0"/>

  <joint name="torso_pitch_1" type="revolute">
    <parent link="torso_0"/><child link="torso_1"/>
    <origin xyz="0 0 0.02"/><axis xyz="0 1 0"/>
    <limit lower="-0.1047198" upper="0.2617994" effort="1" velocity="1"/>
  </joint>
  <link name="torso_1">
    <collision>
      <origin xyz="0 0 0.14"/>
      <geometry><cylinder radius="0.10" length="0.24"/></geometry>
    </collision>
  </link>

  <joint name="torso_pitch_2" type="revolute">
    <parent link="torso_1"/><child link="chest"/>
    <origin xyz="0 0 0.28"/><axis xyz="0 1 0"/>
    <limit lower="-0.1047198" upper="0.2617994" effort="1" velocity="1"/>
  </joint>
  <link name="chest">
    <collision>
      <!-- Chest: y within +-0.12, so the upper arm (0.22 out, radius 0.045) clears it even
           turned 20 degrees inwards (a humanoid reaching across itself). -->
      <origin xyz="0 0 0.16"/>
      <geometry><box size="0.20 0.24 0.28"/></geometry>
    </collision>
    <collision>
      <!-- Head. -->
      <origin xyz="0 0 0.40"/>
      <geometry><cylinder radius="0.08" length="0.16"/></geometry>
    </collision>
  </link>

  <joint name="j0" type="revolute">
    <parent link="chest"/><child link="shoulder_0"/>
    <origin xyz="0 -0.22 0.26"/><axis xyz="0 -1 0"/>
    <limit lower="-0.1745329" upper="1.9198622" effort="1" velocity="1"/>
  </joint>
  <link name="shoulder_0"/>

  <joint name="j1" type="revolute">
    <parent link="shoulder_0"/><child link="shoulder_1"/>
    <origin xyz="0 0 0"/><axis xyz="-1 0 0"/>
    <limit lower="-0.4188790" upper="0.6981317" effort="1" velocity="1"/>
  </joint>
  <link name="shoulder_1"/>

  <joint name="j2" type="revolute">
    <parent link="shoulder_1"/><child link="upper_arm"/>
    <origin xyz="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-1.4835299" upper="0" effort="1" velocity="1"/>
  </joint>
  <link name="upper_arm">
    <collision>
      <!-- Kept short of the shoulder and elbow so that neighbours do not touch. -->
      <origin xyz="0 0 -0.15"/>
      <geometry><cylinder radius="0.045" length="0.20"/></geometry>
    </collision>
  </link>

  <joint name="j3" type="revolute">
    <parent link="upper_arm"/><child link="forearm_0"/>
    <origin xyz="0 0 -0.28"/><axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.7853982" effort="1" velocity="1"/>
  </joint>
  <link name="forearm_0"/>

  <joint name="j4" type="revolute">
    <parent link="forearm_0"/><child link="forearm"/>
    <origin xyz="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-0.1745329" upper="2.9670597" effort="1" velocity="1"/>
  </joint>
  <link name="forearm">
    <collision>
      <origin xyz="0 0 -0.15"/>
      <geometry><cylinder radius="0.04" length="0.20"/></geometry>
    </collision>
  </link>

  <joint name="j5" type="revolute">
    <parent link="forearm"/><child link="wrist"/>
    <origin xyz="0 0 -0.28"/><axis xyz="0 -1 0"/>
    <limit lower="-0.7853982" upper="0.7853982" effort="1" velocity="1"/>
  </joint>
  <link name="wrist"/>

  <joint name="j6" type="revolute">
    <parent link="wrist"/><child link="hand"/>
    <origin xyz="0 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-1.0471976" upper="1.0471976" effort="1" velocity="1"/>
  </joint>
  <link name="hand">
    <collision>
      <!-- Palm plate: x in [-0.0125, 0.0125] (back face, palm face), y in [-0.05, 0.05],
           z in [-0.02, -0.12]. -->
      <origin xyz="0 0 -0.07"/>
      <geometry><box size="0.025 0.10 0.10"/></geometry>
    </collision>
    <collision>
      <!-- Fingers, standing off the palm face on either side of a grasped bottle: x in
           [0.0125, 0.0725], inner faces at y = +-0.045. -->
      <origin xyz="0.0425 0.0525 -0.07"/>
      <geometry><box size="0.06 0.015 0.08"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.0425 -0.0525 -0.07"/>
      <geometry><box size="0.06 0.015 0.08"/></geometry>
    </collision>
  </link>

  <joint name="grasp_centre" type="fixed">
    <parent link="hand"/><child link="grasp"/>
    <!-- z along the palm normal (+x of the hand), x down the hand (-z of the hand). -->
    <origin xyz="0.0475 0 -0.07" rpy="0 1.5707963 0"/>
  </joint>
  <link name="grasp"/>
</robot>
