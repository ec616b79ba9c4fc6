<?xml version="1.0"?>
<!--
  The sand pool's low gantry (the receiver, thesis ch. 5): the same six axes as gantry.urdf
  (bridge along x, carriage along y, mast down along -z, a spherical wrist of three revolute
  joints with coincident origins, a GPR antenna), built low so that a high gantry's antenna,
  lifted, passes over its bridge. Units: SI (m, rad, m/s, rad/s). base_link is at floor level
  (z = 0) at the rails' origin; the bridge's end trucks ride rails on top of two 1.2 m pool
  walls 10.4 m apart (y in [-0.7, 9.7] of the base frame). Acceleration limits come from the
  scene file.
  Heights in the base frame: bridge girder z in [1.30, 1.45] (0.1 m above the walls); the
  carriage is a shoe riding on the girder (z in [1.45, 1.80], over the girder's width) and a
  mast guide beside it (z in [1.80, 2.10], above the highest wrist); mast z from 1.7 - q_z to
  2.5 - q_z; tool (antenna bottom) at (x, y, 1.15 - q_z), q_z in [0, 0.6]
  (the mast stays 0.1 m in its guide at full stroke).
  Collision geometry: every drawn body. The mast and wrist keep off the girder by construction
  (bridge-mast, bridge-wrist cannot touch; scenes allow them); the antenna can swing into the
  girder with the wrist rolled, so bridge-antenna is checked.
-->
<robot name="low_gantry">
  <link name="base_link"/>

  <joint name="x_axis" type="prismatic">
    <parent link="base_link"/>
    <child link="bridge"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0.0" upper="5.0" velocity="0.5" effort="1500"/>
  </joint>
  <link name="bridge">
    <visual>
      <origin xyz="-0.3 4.5 1.375" rpy="0 0 0"/>
      <geometry><box size="0.2 10.4 0.15"/></geometry>
    </visual>
    <collision>
      <origin xyz="-0.3 4.5 1.375" rpy="0 0 0"/>
      <geometry><box size="0.2 10.4 0.15"/></geometry>
    </collision>
  </link>

  <!-- Carriage: runs along the girder's +x face (y). -->
  <joint name="y_axis" type="prismatic">
    <parent link="bridge"/>
    <child link="carriage"/>
    <origin xyz="0 0 1.95" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.0" upper="5.0" velocity="0.5" effort="800"/>
  </joint>
  <link name="carriage">
    <visual><geometry><box size="0.4 0.3 0.3"/></geometry></visual>
    <collision><geometry><box size="0.4 0.3 0.3"/></geometry></collision>
    <visual>
      <origin xyz="-0.3 0 -0.325" rpy="0 0 0"/>
      <geometry><box size="0.2 0.3 0.35"/></geometry>
    </visual>
    <collision>
      <origin xyz="-0.3 0 -0.325" rpy="0 0 0"/>
      <geometry><box size="0.2 0.3 0.35"/></geometry>
    </collision>
  </link>

  <!-- Mast: slides down through the carriage; its frame is at the wrist centre. -->
  <joint name="z_axis" type="prismatic">
    <parent link="carriage"/>
    <child link="mast"/>
    <origin xyz="0 0 -0.35" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="0.0" upper="0.6" velocity="0.3" effort="600"/>
  </joint>
  <link name="mast">
    <visual>
      <origin xyz="0 0 0.5" rpy="0 0 0"/>
      <geometry><box size="0.12 0.12 0.8"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0.5" rpy="0 0 0"/>
      <geometry><box size="0.12 0.12 0.8"/></geometry>
    </collision>
  </link>

  <!-- Spherical wrist: three revolute joints about x, y, z with one origin (eq. 2.13). -->
  <joint name="wrist_roll" type="revolute">
    <parent link="mast"/>
    <child link="wrist_roll_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.5708" upper="1.5708" velocity="1.0" effort="50"/>
  </joint>
  <link name="wrist_roll_link"/>
  <joint name="wrist_pitch" type="revolute">
    <parent link="wrist_roll_link"/>
    <child link="wrist_pitch_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5708" upper="1.5708" velocity="1.0" effort="50"/>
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
    <visual><geometry><box size="0.2 0.2 0.2"/></geometry></visual>
    <collision><geometry><box size="0.2 0.2 0.2"/></geometry></collision>
  </link>

  <!-- Antenna: hangs below the wrist; the tool frame is its lowest point. -->
  <joint name="antenna_mount" type="fixed">
    <parent link="wrist"/>
    <child link="antenna"/>
    <origin xyz="0 0 -0.275" rpy="0 0 0"/>
  </joint>
  <link name="antenna">
    <visual><geometry><box size="0.3 0.3 0.35"/></geometry></visual>
    <collision><geometry><box size="0.3 0.3 0.35"/></geometry></collision>
  </link>
  <joint name="tool_mount" type="fixed">
    <parent link="antenna"/>
    <child link="tool"/>
    <origin xyz="0 0 -0.175" rpy="0 0 0"/>
  </joint>
  <link name="tool"/>
</robot>
