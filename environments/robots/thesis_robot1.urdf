<?xml version="1.0"?>
<!--
  Cartesian robot 1 of the thesis (ch. 2.3), with exactly its frame assignment at the initial
  configuration q = 0 (all vectors in the base frame):
  h1 = y, h2 = z, h3 = x (eq. 2.14); l12 = 2y, l23 = -z, l34 = -0.5z, l4t = -0.5z (eq. 2.15, the tool
  pointing down: z3 read as the downward tool axis).
  Bodies 1-3 are prismatic; body 4 is the spherical wrist, three revolute joints about
  x, y, z with one origin (H_4 = [I; 0] at zero wrist angles, eq. 2.13); the tool frame
  is the tip point t. Units: SI (m, rad, m/s, rad/s). Strokes are symmetric about the
  thesis's initial configuration; roll and pitch stop short of the wrist singularity
  at pitch = ±π/2. Acceleration limits are not URDF: a scene file gives them.
  Collision geometry (thesis sec. 4.3.2: only the third links and the tool are measured):
  a 0.1 m square bar along link 3 from O3 to the wrist centre, and a 0.08 m square bar
  along the tool from the wrist centre to the tip point.
-->
<robot name="thesis_robot1">
  <link name="base_link"/>
  <joint name="joint1" type="prismatic">
    <parent link="base_link"/>
    <child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0" upper="2.0" velocity="0.5" effort="1000"/>
  </joint>
  <link name="link1"/>
  <joint name="joint2" type="prismatic">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0 2 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.0" upper="2.0" velocity="0.5" effort="1000"/>
  </joint>
  <link name="link2"/>
  <joint name="joint3" type="prismatic">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0 0 -1" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-2.0" upper="2.0" velocity="0.5" effort="1000"/>
  </joint>
  <link name="link3">
    <collision>
      <origin xyz="0 0 -0.25" rpy="0 0 0"/>
      <geometry><box size="0.1 0.1 0.5"/></geometry>
    </collision>
  </link>
  <joint name="wrist_roll" type="revolute">
    <parent link="link3"/>
    <child link="wrist_roll_link"/>
    <origin xyz="0 0 -0.5" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.5" upper="1.5" velocity="1.0" effort="50"/>
  </joint>
  <link name="wrist_roll_link"/>
  <joint name="wrist_pitch" type="revolute">
    <parent link="wrist_roll_link"/>
    <child link="wrist_pitch_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="1.5" velocity="1.0" effort="50"/>
  </joint>
  <link name="wrist_pitch_link"/>
  <joint name="wrist_yaw" type="revolute">
    <parent link="wrist_pitch_link"/>
    <child link="wrist"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.1416" upper="3.1416" velocity="1.0" effort="50"/>
  </joint>
  <link name="wrist">
    <collision>
      <origin xyz="0 0 -0.25" rpy="0 0 0"/>
      <geometry><box size="0.08 0.08 0.5"/></geometry>
    </collision>
  </link>
  <joint name="tool_mount" type="fixed">
    <parent link="wrist"/>
    <child link="tool"/>
    <origin xyz="0 0 -0.5" rpy="0 0 0"/>
  </joint>
  <link name="tool"/>
</robot>
