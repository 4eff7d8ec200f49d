<?xml version="1.0"?>
<!--
  DLR/HIT Hand II — TaskMan Studio's own model, authored from published kinematics.

  Sources of the numbers (see also ../../shared/DESIGN.md, "DLR/HIT Hand II kinematics"):
   [L08] H. Liu et al., "Multisensory five-finger dexterous hand: the DLR/HIT Hand II",
         IROS 2008 (the TaskMan paper's [15], [16]): five identical modular fingers, 3 DoF each
         (2-DoF base = abduction + MCP flexion, PIP flexion with the DIP coupled 1:1), 15 DoF,
         abduction +-15 deg, MCP 0..85 deg, PIP 0..65 deg, DIP 0..65 deg coupled 1:1 to PIP,
         fingertip force ~10 N, joint torques ~1.15 / 0.6 / 0.35 N*m (base / PIP / DIP).
   [RD]  Public robot descriptions of the hand (figures as quoted in DESIGN.md; no file copied):
         phalanges 55 mm (proximal), 25 mm (middle), ~35 mm (distal, to the tip), so the tip is
         ~115 mm from the MCP joint; finger base positions in the palm frame (z along the fingers,
         x towards the palmar side, mm): index (-2.5, 36.8, 107.8), middle (-3.7, 10.0, 117.8),
         ring (0.0, -16.8, 112.6), little (1.0, -43.4, 93.6), thumb ~(62.2, 44.4, 78.7).
   [OURS] Our own choices where no figure is published: the thumb's mounting rotation (rotated
         pi + 0.395 rad about z so it flexes towards the index and middle fingers, tilted
         0.547 rad towards the middle finger, flexion zero 1.380 rad outwards; chosen by the
         workspace search of adapters/dlr_hit_hand/examples/workspace_search.rs),
         link masses/inertias (box approximations, ~1.5 kg hand), phalanx cross-section 18 mm,
         palm box, velocity limits, colours. Visuals and collisions are primitives only; the
         phalanx collisions are capsules (a urdf-rs/SDF extension; the visuals stay boxes).

  Frames: palm frame as in [RD]; each finger frame has z along the finger, abduction about x,
  flexion about y (positive flexion closes the finger towards the palmar side, +x).
-->
<robot name="dlr_hit_hand">
  <material name="palm_grey"><color rgba="0.55 0.57 0.6 1"/></material>
  <material name="link_blue"><color rgba="0.2 0.35 0.7 1"/></material>
  <material name="joint_dark"><color rgba="0.15 0.15 0.17 1"/></material>
  <material name="pad_orange"><color rgba="0.95 0.55 0.15 1"/></material>
  <!-- Palm: box spanning the finger bases [RD]; 0.5 kg [OURS]. -->
  <link name="palm">
    <inertial>
      <origin xyz="0 -0.004 0.05" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.0008333" ixy="0" ixz="0" iyy="0.0004542" iyz="0" izz="0.0004542"/>
    </inertial>
    <visual>
      <origin xyz="0 -0.004 0.05" rpy="0 0 0"/>
      <geometry><box size="0.03 0.1 0.1"/></geometry>
      <material name="palm_grey"/>
    </visual>
    <!-- thumb mount: bridges the palm to the thumb base at x = 62.2 mm [RD]; size [OURS] -->
    <visual>
      <origin xyz="0.035 0.044 0.06" rpy="0 0 0"/>
      <geometry><box size="0.05 0.03 0.03"/></geometry>
      <material name="palm_grey"/>
    </visual>
    <collision>
      <origin xyz="0 -0.004 0.05" rpy="0 0 0"/>
      <geometry><box size="0.03 0.1 0.1"/></geometry>
    </collision>
    <!-- thumb mount: bridges the palm to the thumb base at x = 62.2 mm [RD]; size [OURS] -->
    <collision>
      <origin xyz="0.035 0.044 0.06" rpy="0 0 0"/>
      <geometry><box size="0.05 0.03 0.03"/></geometry>
    </collision>
  </link>

  <!-- ===== thumb: thumb base ~(62.2, 44.4, 78.7) mm [RD]; rotation [OURS] ===== -->
  <!-- abduction link: zero-length link between the two base hinges (2-DoF base as two hinges) -->
  <link name="thumb_base">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="2e-6" ixy="0" ixz="0" iyy="2e-6" iyz="0" izz="2e-6"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.006" rpy="0 0 0"/>
      <geometry><box size="0.02 0.02 0.012"/></geometry>
      <material name="joint_dark"/>
    </visual>
  </link>
  <!-- abduction +-15 deg [L08]; torque ~1.15 N*m (base joint) [L08]; velocity limit [OURS] -->
  <joint name="thumb_abd" type="revolute">
    <parent link="palm"/>
    <child link="thumb_base"/>
    <origin xyz="0.0622 0.0444 0.0787" rpy="-0.547 0 3.537"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.2618" upper="0.2618" effort="1.15" velocity="3.0"/>
    <dynamics damping="0.01" friction="0"/>
  </joint>
  <!-- proximal phalanx 55 mm [RD]; mass [OURS] -->
  <link name="thumb_proximal">
    <inertial>
      <origin xyz="0 0 0.0275" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="1.395e-05" ixy="0" ixz="0" iyy="1.395e-05" iyz="0" izz="2.7e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.0275" rpy="0 0 0"/>
      <geometry><box size="0.018 0.018 0.055"/></geometry>
      <material name="link_blue"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.0095" length="0.02"/></geometry>
      <material name="joint_dark"/>
    </visual>
    <!-- collision: capsule of radius 9 mm spanning the phalanx [OURS] -->
    <collision>
      <origin xyz="0 0 0.0275" rpy="0 0 0"/>
      <geometry><capsule radius="0.009" length="0.0370"/></geometry>
    </collision>
  </link>
  <!-- MCP flexion 0..85 deg [L08]; torque ~1.15 N*m [L08]; velocity limit [OURS] -->
  <joint name="thumb_mcp" type="revolute">
    <parent link="thumb_base"/>
    <child link="thumb_proximal"/>
    <!-- [OURS] the thumb module is mounted pre-rotated 1.380 rad outwards (away from the
         fingers): with the mounting rotation above, this is the thumb mount that gives a 5 cm
         box held by thumb, index and middle the largest task-space workspace (kinematic
         search: the `workspace_search` example of adapters/dlr_hit_hand) -->
    <origin xyz="0 0 0" rpy="0 -1.380 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.0" upper="1.4835" effort="1.15" velocity="3.0"/>
    <dynamics damping="0.01" friction="0"/>
  </joint>
  <!-- middle phalanx 25 mm [RD]; mass [OURS] -->
  <link name="thumb_middle">
    <inertial>
      <origin xyz="0 0 0.0125" rpy="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="1.582e-06" ixy="0" ixz="0" iyy="1.582e-06" iyz="0" izz="1.08e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.0125" rpy="0 0 0"/>
      <geometry><box size="0.018 0.018 0.025"/></geometry>
      <material name="link_blue"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.0095" length="0.02"/></geometry>
      <material name="joint_dark"/>
    </visual>
    <!-- collision: capsule of radius 9 mm spanning the phalanx [OURS] -->
    <collision>
      <origin xyz="0 0 0.0125" rpy="0 0 0"/>
      <geometry><capsule radius="0.009" length="0.0070"/></geometry>
    </collision>
  </link>
  <!-- PIP 0..65 deg [L08]; torque ~0.6 N*m [L08]; velocity limit [OURS] -->
  <joint name="thumb_pip" type="revolute">
    <parent link="thumb_proximal"/>
    <child link="thumb_middle"/>
    <origin xyz="0 0 0.055" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.0" upper="1.1345" effort="0.6" velocity="3.0"/>
    <dynamics damping="0.01" friction="0"/>
  </joint>
  <!-- distal phalanx ~35 mm to the tip [RD]; mass [OURS] -->
  <link name="thumb_distal">
    <inertial>
      <origin xyz="0 0 0.0175" rpy="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="2.582e-06" ixy="0" ixz="0" iyy="2.582e-06" iyz="0" izz="1.08e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.0175" rpy="0 0 0"/>
      <geometry><box size="0.018 0.018 0.035"/></geometry>
      <material name="pad_orange"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.0095" length="0.02"/></geometry>
      <material name="joint_dark"/>
    </visual>
    <!-- collision: capsule of radius 9 mm spanning the phalanx [OURS] -->
    <collision>
      <origin xyz="0 0 0.0175" rpy="0 0 0"/>
      <geometry><capsule radius="0.009" length="0.0170"/></geometry>
    </collision>
    <!-- fingertip pad: a 1 mm capsule across the tip, centred on the end cap [OURS]: a
         1 mm contact patch instead of a point, so a two-finger pinch resists twisting about
         the pinch axis (Rapier's point contacts have no torsional friction) while the tip
         still rolls in flexion. Longer pads (3-6 mm) couple Z-rotations of 3-finger grasps
         into Y-rotation; without one a pinched box spins 100+ deg while being translated -->
    <collision>
      <origin xyz="0 0 0.026" rpy="1.5707963 0 0"/>
      <geometry><capsule radius="0.009" length="0.001"/></geometry>
    </collision>
  </link>
  <!-- DIP 0..65 deg, coupled 1:1 to PIP [L08]; torque ~0.35 N*m [L08]; velocity limit [OURS] -->
  <joint name="thumb_dip" type="revolute">
    <parent link="thumb_middle"/>
    <child link="thumb_distal"/>
    <origin xyz="0 0 0.025" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.0" upper="1.1345" effort="0.35" velocity="3.0"/>
    <dynamics damping="0.01" friction="0"/>
    <mimic joint="thumb_pip" multiplier="1" offset="0"/>
  </joint>
  <!-- fingertip frame: 55 + 25 + 35 = 115 mm from the MCP axis [RD] -->
  <link name="thumb_tip">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="1e-8" ixy="0" ixz="0" iyy="1e-8" iyz="0" izz="1e-8"/>
    </inertial>
  </link>
  <joint name="thumb_tip_joint" type="fixed">
    <parent link="thumb_distal"/>
    <child link="thumb_tip"/>
    <origin xyz="0 0 0.035" rpy="0 0 0"/>
  </joint>

  <!-- ===== index: index base (-2.5, 36.8, 107.8) mm [RD] ===== -->
  <!-- abduction link: zero-length link between the two base hinges (2-DoF base as two hinges) -->
  <link name="index_base">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="2e-6" ixy="0" ixz="0" iyy="2e-6" iyz="0" izz="2e-6"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.006" rpy="0 0 0"/>
      <geometry><box size="0.02 0.02 0.012"/></geometry>
      <material name="joint_dark"/>
    </visual>
  </link>
  <!-- abduction +-15 deg [L08]; torque ~1.15 N*m (base joint) [L08]; velocity limit [OURS] -->
  <joint name="index_abd" type="revolute">
    <parent link="palm"/>
    <child link="index_base"/>
    <origin xyz="-0.0025 0.0368 0.1078" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.2618" upper="0.2618" effort="1.15" velocity="3.0"/>
    <dynamics damping="0.01" friction="0"/>
  </joint>
  <!-- proximal phalanx 55 mm [RD]; mass [OURS] -->
  <link name="index_proximal">
    <inertial>
      <origin xyz="0 0 0.0275" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="1.395e-05" ixy="0" ixz="0" iyy="1.395e-05" iyz="0" izz="2.7e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.0275" rpy="0 0 0"/>
      <geometry><box size="0.018 0.018 0.055"/></geometry>
      <material name="link_blue"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.0095" length="0.02"/></geometry>
      <material name="joint_dark"/>
    </visual>
    <!-- collision: capsule of radius 9 mm spanning the phalanx [OURS] -->
    <collision>
      <origin xyz="0 0 0.0275" rpy="0 0 0"/>
      <geometry><capsule radius="0.009" length="0.0370"/></geometry>
    </collision>
  </link>
  <!-- MCP flexion 0..85 deg [L08]; torque ~1.15 N*m [L08]; velocity limit [OURS] -->
  <joint name="index_mcp" type="revolute">
    <parent link="index_base"/>
    <child link="index_proximal"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.0" upper="1.4835" effort="1.15" velocity="3.0"/>
    <dynamics damping="0.01" friction="0"/>
  </joint>
  <!-- middle phalanx 25 mm [RD]; mass [OURS] -->
  <link name="index_middle">
    <inertial>
      <origin xyz="0 0 0.0125" rpy="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="1.582e-06" ixy="0" ixz="0" iyy="1.582e-06" iyz="0" izz="1.08e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.0125" rpy="0 0 0"/>
      <geometry><box size="0.018 0.018 0.025"/></geometry>
      <material name="link_blue"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.0095" length="0.02"/></geometry>
      <material name="joint_dark"/>
    </visual>
    <!-- collision: capsule of radius 9 mm spanning the phalanx [OURS] -->
    <collision>
      <origin xyz="0 0 0.0125" rpy="0 0 0"/>
      <geometry><capsule radius="0.009" length="0.0070"/></geometry>
    </collision>
  </link>
  <!-- PIP 0..65 deg [L08]; torque ~0.6 N*m [L08]; velocity limit [OURS] -->
  <joint name="index_pip" type="revolute">
    <parent link="index_proximal"/>
    <child link="index_middle"/>
    <origin xyz="0 0 0.055" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.0" upper="1.1345" effort="0.6" velocity="3.0"/>
    <dynamics damping="0.01" friction="0"/>
  </joint>
  <!-- distal phalanx ~35 mm to the tip [RD]; mass [OURS] -->
  <link name="index_distal">
    <inertial>
      <origin xyz="0 0 0.0175" rpy="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="2.582e-06" ixy="0" ixz="0" iyy="2.582e-06" iyz="0" izz="1.08e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.0175" rpy="0 0 0"/>
      <geometry><box size="0.018 0.018 0.035"/></geometry>
      <material name="pad_orange"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.0095" length="0.02"/></geometry>
      <material name="joint_dark"/>
    </visual>
    <!-- collision: capsule of radius 9 mm spanning the phalanx [OURS] -->
    <collision>
      <origin xyz="0 0 0.0175" rpy="0 0 0"/>
      <geometry><capsule radius="0.009" length="0.0170"/></geometry>
    </collision>
    <!-- fingertip pad: a 1 mm capsule across the tip, centred on the end cap [OURS]: a
         1 mm contact patch instead of a point, so a two-finger pinch resists twisting about
         the pinch axis (Rapier's point contacts have no torsional friction) while the tip
         still rolls in flexion. Longer pads (3-6 mm) couple Z-rotations of 3-finger grasps
         into Y-rotation; without one a pinched box spins 100+ deg while being translated -->
    <collision>
      <origin xyz="0 0 0.026" rpy="1.5707963 0 0"/>
      <geometry><capsule radius="0.009" length="0.001"/></geometry>
    </collision>
  </link>
  <!-- DIP 0..65 deg, coupled 1:1 to PIP [L08]; torque ~0.35 N*m [L08]; velocity limit [OURS] -->
  <joint name="index_dip" type="revolute">
    <parent link="index_middle"/>
    <child link="index_distal"/>
    <origin xyz="0 0 0.025" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.0" upper="1.1345" effort="0.35" velocity="3.0"/>
    <dynamics damping="0.01" friction="0"/>
    <mimic joint="index_pip" multiplier="1" offset="0"/>
  </joint>
  <!-- fingertip frame: 55 + 25 + 35 = 115 mm from the MCP axis [RD] -->
  <link name="index_tip">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="1e-8" ixy="0" ixz="0" iyy="1e-8" iyz="0" izz="1e-8"/>
    </inertial>
  </link>
  <joint name="index_tip_joint" type="fixed">
    <parent link="index_distal"/>
    <child link="index_tip"/>
    <origin xyz="0 0 0.035" rpy="0 0 0"/>
  </joint>

  <!-- ===== middle: middle base (-3.7, 10.0, 117.8) mm [RD] ===== -->
  <!-- abduction link: zero-length link between the two base hinges (2-DoF base as two hinges) -->
  <link name="middle_base">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="2e-6" ixy="0" ixz="0" iyy="2e-6" iyz="0" izz="2e-6"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.006" rpy="0 0 0"/>
      <geometry><box size="0.02 0.02 0.012"/></geometry>
      <material name="joint_dark"/>
    </visual>
  </link>
  <!-- abduction +-15 deg [L08]; torque ~1.15 N*m (base joint) [L08]; velocity limit [OURS] -->
  <joint name="middle_abd" type="revolute">
    <parent link="palm"/>
    <child link="middle_base"/>
    <origin xyz="-0.0037 0.01 0.1178" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.2618" upper="0.2618" effort="1.15" velocity="3.0"/>
    <dynamics damping="0.01" friction="0"/>
  </joint>
  <!-- proximal phalanx 55 mm [RD]; mass [OURS] -->
  <link name="middle_proximal">
    <inertial>
      <origin xyz="0 0 0.0275" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="1.395e-05" ixy="0" ixz="0" iyy="1.395e-05" iyz="0" izz="2.7e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.0275" rpy="0 0 0"/>
      <geometry><box size="0.018 0.018 0.055"/></geometry>
      <material name="link_blue"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.0095" length="0.02"/></geometry>
      <material name="joint_dark"/>
    </visual>
    <!-- collision: capsule of radius 9 mm spanning the phalanx [OURS] -->
    <collision>
      <origin xyz="0 0 0.0275" rpy="0 0 0"/>
      <geometry><capsule radius="0.009" length="0.0370"/></geometry>
    </collision>
  </link>
  <!-- MCP flexion 0..85 deg [L08]; torque ~1.15 N*m [L08]; velocity limit [OURS] -->
  <joint name="middle_mcp" type="revolute">
    <parent link="middle_base"/>
    <child link="middle_proximal"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.0" upper="1.4835" effort="1.15" velocity="3.0"/>
    <dynamics damping="0.01" friction="0"/>
  </joint>
  <!-- middle phalanx 25 mm [RD]; mass [OURS] -->
  <link name="middle_middle">
    <inertial>
      <origin xyz="0 0 0.0125" rpy="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="1.582e-06" ixy="0" ixz="0" iyy="1.582e-06" iyz="0" izz="1.08e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.0125" rpy="0 0 0"/>
      <geometry><box size="0.018 0.018 0.025"/></geometry>
      <material name="link_blue"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.0095" length="0.02"/></geometry>
      <material name="joint_dark"/>
    </visual>
    <!-- collision: capsule of radius 9 mm spanning the phalanx [OURS] -->
    <collision>
      <origin xyz="0 0 0.0125" rpy="0 0 0"/>
      <geometry><capsule radius="0.009" length="0.0070"/></geometry>
    </collision>
  </link>
  <!-- PIP 0..65 deg [L08]; torque ~0.6 N*m [L08]; velocity limit [OURS] -->
  <joint name="middle_pip" type="revolute">
    <parent link="middle_proximal"/>
    <child link="middle_middle"/>
    <origin xyz="0 0 0.055" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.0" upper="1.1345" effort="0.6" velocity="3.0"/>
    <dynamics damping="0.01" friction="0"/>
  </joint>
  <!-- distal phalanx ~35 mm to the tip [RD]; mass [OURS] -->
  <link name="middle_distal">
    <inertial>
      <origin xyz="0 0 0.0175" rpy="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="2.582e-06" ixy="0" ixz="0" iyy="2.582e-06" iyz="0" izz="1.08e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.0175" rpy="0 0 0"/>
      <geometry><box size="0.018 0.018 0.035"/></geometry>
      <material name="pad_orange"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.0095" length="0.02"/></geometry>
      <material name="joint_dark"/>
    </visual>
    <!-- collision: capsule of radius 9 mm spanning the phalanx [OURS] -->
    <collision>
      <origin xyz="0 0 0.0175" rpy="0 0 0"/>
      <geometry><capsule radius="0.009" length="0.0170"/></geometry>
    </collision>
    <!-- fingertip pad: a 1 mm capsule across the tip, centred on the end cap [OURS]: a
         1 mm contact patch instead of a point, so a two-finger pinch resists twisting about
         the pinch axis (Rapier's point contacts have no torsional friction) while the tip
         still rolls in flexion. Longer pads (3-6 mm) couple Z-rotations of 3-finger grasps
         into Y-rotation; without one a pinched box spins 100+ deg while being translated -->
    <collision>
      <origin xyz="0 0 0.026" rpy="1.5707963 0 0"/>
      <geometry><capsule radius="0.009" length="0.001"/></geometry>
    </collision>
  </link>
  <!-- DIP 0..65 deg, coupled 1:1 to PIP [L08]; torque ~0.35 N*m [L08]; velocity limit [OURS] -->
  <joint name="middle_dip" type="revolute">
    <parent link="middle_middle"/>
    <child link="middle_distal"/>
    <origin xyz="0 0 0.025" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.0" upper="1.1345" effort="0.35" velocity="3.0"/>
    <dynamics damping="0.01" friction="0"/>
    <mimic joint="middle_pip" multiplier="1" offset="0"/>
  </joint>
  <!-- fingertip frame: 55 + 25 + 35 = 115 mm from the MCP axis [RD] -->
  <link name="middle_tip">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="1e-8" ixy="0" ixz="0" iyy="1e-8" iyz="0" izz="1e-8"/>
    </inertial>
  </link>
  <joint name="middle_tip_joint" type="fixed">
    <parent link="middle_distal"/>
    <child link="middle_tip"/>
    <origin xyz="0 0 0.035" rpy="0 0 0"/>
  </joint>

  <!-- ===== ring: ring base (0.0, -16.8, 112.6) mm [RD] ===== -->
  <!-- abduction link: zero-length link between the two base hinges (2-DoF base as two hinges) -->
  <link name="ring_base">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="2e-6" ixy="0" ixz="0" iyy="2e-6" iyz="0" izz="2e-6"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.006" rpy="0 0 0"/>
      <geometry><box size="0.02 0.02 0.012"/></geometry>
      <material name="joint_dark"/>
    </visual>
  </link>
  <!-- abduction +-15 deg [L08]; torque ~1.15 N*m (base joint) [L08]; velocity limit [OURS] -->
  <joint name="ring_abd" type="revolute">
    <parent link="palm"/>
    <child link="ring_base"/>
    <origin xyz="0.0 -0.0168 0.1126" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.2618" upper="0.2618" effort="1.15" velocity="3.0"/>
    <dynamics damping="0.01" friction="0"/>
  </joint>
  <!-- proximal phalanx 55 mm [RD]; mass [OURS] -->
  <link name="ring_proximal">
    <inertial>
      <origin xyz="0 0 0.0275" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="1.395e-05" ixy="0" ixz="0" iyy="1.395e-05" iyz="0" izz="2.7e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.0275" rpy="0 0 0"/>
      <geometry><box size="0.018 0.018 0.055"/></geometry>
      <material name="link_blue"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.0095" length="0.02"/></geometry>
      <material name="joint_dark"/>
    </visual>
    <!-- collision: capsule of radius 9 mm spanning the phalanx [OURS] -->
    <collision>
      <origin xyz="0 0 0.0275" rpy="0 0 0"/>
      <geometry><capsule radius="0.009" length="0.0370"/></geometry>
    </collision>
  </link>
  <!-- MCP flexion 0..85 deg [L08]; torque ~1.15 N*m [L08]; velocity limit [OURS] -->
  <joint name="ring_mcp" type="revolute">
    <parent link="ring_base"/>
    <child link="ring_proximal"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.0" upper="1.4835" effort="1.15" velocity="3.0"/>
    <dynamics damping="0.01" friction="0"/>
  </joint>
  <!-- middle phalanx 25 mm [RD]; mass [OURS] -->
  <link name="ring_middle">
    <inertial>
      <origin xyz="0 0 0.0125" rpy="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="1.582e-06" ixy="0" ixz="0" iyy="1.582e-06" iyz="0" izz="1.08e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.0125" rpy="0 0 0"/>
      <geometry><box size="0.018 0.018 0.025"/></geometry>
      <material name="link_blue"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.0095" length="0.02"/></geometry>
      <material name="joint_dark"/>
    </visual>
    <!-- collision: capsule of radius 9 mm spanning the phalanx [OURS] -->
    <collision>
      <origin xyz="0 0 0.0125" rpy="0 0 0"/>
      <geometry><capsule radius="0.009" length="0.0070"/></geometry>
    </collision>
  </link>
  <!-- PIP 0..65 deg [L08]; torque ~0.6 N*m [L08]; velocity limit [OURS] -->
  <joint name="ring_pip" type="revolute">
    <parent link="ring_proximal"/>
    <child link="ring_middle"/>
    <origin xyz="0 0 0.055" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.0" upper="1.1345" effort="0.6" velocity="3.0"/>
    <dynamics damping="0.01" friction="0"/>
  </joint>
  <!-- distal phalanx ~35 mm to the tip [RD]; mass [OURS] -->
  <link name="ring_distal">
    <inertial>
      <origin xyz="0 0 0.0175" rpy="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="2.582e-06" ixy="0" ixz="0" iyy="2.582e-06" iyz="0" izz="1.08e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.0175" rpy="0 0 0"/>
      <geometry><box size="0.018 0.018 0.035"/></geometry>
      <material name="pad_orange"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.0095" length="0.02"/></geometry>
      <material name="joint_dark"/>
    </visual>
    <!-- collision: capsule of radius 9 mm spanning the phalanx [OURS] -->
    <collision>
      <origin xyz="0 0 0.0175" rpy="0 0 0"/>
      <geometry><capsule radius="0.009" length="0.0170"/></geometry>
    </collision>
    <!-- fingertip pad: a 1 mm capsule across the tip, centred on the end cap [OURS]: a
         1 mm contact patch instead of a point, so a two-finger pinch resists twisting about
         the pinch axis (Rapier's point contacts have no torsional friction) while the tip
         still rolls in flexion. Longer pads (3-6 mm) couple Z-rotations of 3-finger grasps
         into Y-rotation; without one a pinched box spins 100+ deg while being translated -->
    <collision>
      <origin xyz="0 0 0.026" rpy="1.5707963 0 0"/>
      <geometry><capsule radius="0.009" length="0.001"/></geometry>
    </collision>
  </link>
  <!-- DIP 0..65 deg, coupled 1:1 to PIP [L08]; torque ~0.35 N*m [L08]; velocity limit [OURS] -->
  <joint name="ring_dip" type="revolute">
    <parent link="ring_middle"/>
    <child link="ring_distal"/>
    <origin xyz="0 0 0.025" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.0" upper="1.1345" effort="0.35" velocity="3.0"/>
    <dynamics damping="0.01" friction="0"/>
    <mimic joint="ring_pip" multiplier="1" offset="0"/>
  </joint>
  <!-- fingertip frame: 55 + 25 + 35 = 115 mm from the MCP axis [RD] -->
  <link name="ring_tip">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="1e-8" ixy="0" ixz="0" iyy="1e-8" iyz="0" izz="1e-8"/>
    </inertial>
  </link>
  <joint name="ring_tip_joint" type="fixed">
    <parent link="ring_distal"/>
    <child link="ring_tip"/>
    <origin xyz="0 0 0.035" rpy="0 0 0"/>
  </joint>

  <!-- ===== little: little base (1.0, -43.4, 93.6) mm [RD] ===== -->
  <!-- abduction link: zero-length link between the two base hinges (2-DoF base as two hinges) -->
  <link name="little_base">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="2e-6" ixy="0" ixz="0" iyy="2e-6" iyz="0" izz="2e-6"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.006" rpy="0 0 0"/>
      <geometry><box size="0.02 0.02 0.012"/></geometry>
      <material name="joint_dark"/>
    </visual>
  </link>
  <!-- abduction +-15 deg [L08]; torque ~1.15 N*m (base joint) [L08]; velocity limit [OURS] -->
  <joint name="little_abd" type="revolute">
    <parent link="palm"/>
    <child link="little_base"/>
    <origin xyz="0.001 -0.0434 0.0936" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.2618" upper="0.2618" effort="1.15" velocity="3.0"/>
    <dynamics damping="0.01" friction="0"/>
  </joint>
  <!-- proximal phalanx 55 mm [RD]; mass [OURS] -->
  <link name="little_proximal">
    <inertial>
      <origin xyz="0 0 0.0275" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="1.395e-05" ixy="0" ixz="0" iyy="1.395e-05" iyz="0" izz="2.7e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.0275" rpy="0 0 0"/>
      <geometry><box size="0.018 0.018 0.055"/></geometry>
      <material name="link_blue"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.0095" length="0.02"/></geometry>
      <material name="joint_dark"/>
    </visual>
    <!-- collision: capsule of radius 9 mm spanning the phalanx [OURS] -->
    <collision>
      <origin xyz="0 0 0.0275" rpy="0 0 0"/>
      <geometry><capsule radius="0.009" length="0.0370"/></geometry>
    </collision>
  </link>
  <!-- MCP flexion 0..85 deg [L08]; torque ~1.15 N*m [L08]; velocity limit [OURS] -->
  <joint name="little_mcp" type="revolute">
    <parent link="little_base"/>
    <child link="little_proximal"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.0" upper="1.4835" effort="1.15" velocity="3.0"/>
    <dynamics damping="0.01" friction="0"/>
  </joint>
  <!-- middle phalanx 25 mm [RD]; mass [OURS] -->
  <link name="little_middle">
    <inertial>
      <origin xyz="0 0 0.0125" rpy="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="1.582e-06" ixy="0" ixz="0" iyy="1.582e-06" iyz="0" izz="1.08e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.0125" rpy="0 0 0"/>
      <geometry><box size="0.018 0.018 0.025"/></geometry>
      <material name="link_blue"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.0095" length="0.02"/></geometry>
      <material name="joint_dark"/>
    </visual>
    <!-- collision: capsule of radius 9 mm spanning the phalanx [OURS] -->
    <collision>
      <origin xyz="0 0 0.0125" rpy="0 0 0"/>
      <geometry><capsule radius="0.009" length="0.0070"/></geometry>
    </collision>
  </link>
  <!-- PIP 0..65 deg [L08]; torque ~0.6 N*m [L08]; velocity limit [OURS] -->
  <joint name="little_pip" type="revolute">
    <parent link="little_proximal"/>
    <child link="little_middle"/>
    <origin xyz="0 0 0.055" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.0" upper="1.1345" effort="0.6" velocity="3.0"/>
    <dynamics damping="0.01" friction="0"/>
  </joint>
  <!-- distal phalanx ~35 mm to the tip [RD]; mass [OURS] -->
  <link name="little_distal">
    <inertial>
      <origin xyz="0 0 0.0175" rpy="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="2.582e-06" ixy="0" ixz="0" iyy="2.582e-06" iyz="0" izz="1.08e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.0175" rpy="0 0 0"/>
      <geometry><box size="0.018 0.018 0.035"/></geometry>
      <material name="pad_orange"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.0095" length="0.02"/></geometry>
      <material name="joint_dark"/>
    </visual>
    <!-- collision: capsule of radius 9 mm spanning the phalanx [OURS] -->
    <collision>
      <origin xyz="0 0 0.0175" rpy="0 0 0"/>
      <geometry><capsule radius="0.009" length="0.0170"/></geometry>
    </collision>
    <!-- fingertip pad: a 1 mm capsule across the tip, centred on the end cap [OURS]: a
         1 mm contact patch instead of a point, so a two-finger pinch resists twisting about
         the pinch axis (Rapier's point contacts have no torsional friction) while the tip
         still rolls in flexion. Longer pads (3-6 mm) couple Z-rotations of 3-finger grasps
         into Y-rotation; without one a pinched box spins 100+ deg while being translated -->
    <collision>
      <origin xyz="0 0 0.026" rpy="1.5707963 0 0"/>
      <geometry><capsule radius="0.009" length="0.001"/></geometry>
    </collision>
  </link>
  <!-- DIP 0..65 deg, coupled 1:1 to PIP [L08]; torque ~0.35 N*m [L08]; velocity limit [OURS] -->
  <joint name="little_dip" type="revolute">
    <parent link="little_middle"/>
    <child link="little_distal"/>
    <origin xyz="0 0 0.025" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.0" upper="1.1345" effort="0.35" velocity="3.0"/>
    <dynamics damping="0.01" friction="0"/>
    <mimic joint="little_pip" multiplier="1" offset="0"/>
  </joint>
  <!-- fingertip frame: 55 + 25 + 35 = 115 mm from the MCP axis [RD] -->
  <link name="little_tip">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="1e-8" ixy="0" ixz="0" iyy="1e-8" iyz="0" izz="1e-8"/>
    </inertial>
  </link>
  <joint name="little_tip_joint" type="fixed">
    <parent link="little_distal"/>
    <child link="little_tip"/>
    <origin xyz="0 0 0.035" rpy="0 0 0"/>
  </joint>
</robot>
