<?xml version="1.0"?>
<!--
  A 6-DOF pick-and-place portal of a factory cell: three prismatic axes (bridge along x,
  carriage along y, mast down along -z) and a spherical wrist of three revolute joints with
  coincident origins, carrying a parallel gripper. Units: SI (m, rad, m/s, rad/s). The
  base_link frame sits at the rails' origin corner, z up; the carriage runs 2.6 m above it.
  Acceleration limits are not part of URDF: the scene file gives them.
  Tool (gripper fingertips) at wrist zero: (x, y, 1.73 - z) in the base frame.
  Collision geometry: every drawn body. The bridge is a box girder (0.25 m wide, 0.3 m deep,
  z in [2.45, 2.75]) on the -x side of the carriage, which runs along its +x face: mast, wrist
  and gripper never reach it (bridge-mast, bridge-wrist, bridge-gripper cannot touch by
  construction; scenes allow them). The girder spans y in [-0.2, 3.2]; its legs stand on floor
  rails beyond that, out of any arm's reach, and are not modelled.
-->
<robot name="portal">
  <link name="base_link"/>

  <joint name="x_axis" type="prismatic">
    <parent link="base_link"/>
    <child link="bridge"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0.0" upper="4.0" velocity="1.0" effort="1500"/>
  </joint>
  <link name="bridge">
    <visual>
      <origin xyz="-0.325 1.5 2.6" rpy="0 0 0"/>
      <geometry><box size="0.25 3.4 0.3"/></geometry>
    </visual>
    <collision>
      <origin xyz="-0.325 1.5 2.6" rpy="0 0 0"/>
      <geometry><box size="0.25 3.4 0.3"/></geometry>
    </collision>
  </link>

  <joint name="y_axis" type="prismatic">
    <parent link="bridge"/>
    <child link="carriage"/>
    <origin xyz="0 0 2.6" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.0" upper="3.0" velocity="1.0" effort="800"/>
  </joint>
  <link name="carriage">
    <visual><geometry><box size="0.4 0.4 0.25"/></geometry></visual>
    <collision><geometry><box size="0.4 0.4 0.25"/></geometry></collision>
  </link>

  <!-- Mast: slides down through the carriage; its frame is at the wrist centre. -->
  <joint name="z_axis" type="prismatic">
    <parent link="carriage"/>
    <child link="mast"/>
    <origin xyz="0 0 -0.6" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="0.0" upper="0.9" velocity="0.5" effort="600"/>
  </joint>
  <link name="mast">
    <visual>
      <origin xyz="0 0 0.77" rpy="0 0 0"/>
      <geometry><box size="0.12 0.12 1.4"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0.77" rpy="0 0 0"/>
      <geometry><box size="0.12 0.12 1.4"/></geometry>
    </collision>
  </link>

  <!-- Spherical wrist: three revolute joints about x, y, z with one origin (eq. 2.13). -->
  <joint name="wrist_roll" type="revolute">
    <parent link="mast"/>
    <child link="wrist_roll_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.5708" upper="1.5708" velocity="2.0" effort="40"/>
  </joint>
  <link name="wrist_roll_link"/>
  <joint name="wrist_pitch" type="revolute">
    <parent link="wrist_roll_link"/>
    <child link="wrist_pitch_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5708" upper="1.5708" velocity="2.0" effort="40"/>
  </joint>
  <link name="wrist_pitch_link"/>
  <joint name="wrist_yaw" type="revolute">
    <parent link="wrist_pitch_link"/>
    <child link="wrist"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.1416" upper="3.1416" velocity="2.0" effort="40"/>
  </joint>
  <link name="wrist">
    <visual><geometry><box size="0.14 0.14 0.14"/></geometry></visual>
    <collision><geometry><box size="0.14 0.14 0.14"/></geometry></collision>
  </link>

  <!-- Gripper: hangs below the wrist; the tool frame is at its fingertips. -->
  <joint name="gripper_mount" type="fixed">
    <parent link="wrist"/>
    <child link="gripper"/>
    <origin xyz="0 0 -0.17" rpy="0 0 0"/>
  </joint>
  <link name="gripper">
    <visual><geometry><box size="0.16 0.1 0.2"/></geometry></visual>
    <collision><geometry><box size="0.16 0.1 0.2"/></geometry></collision>
  </link>
  <joint name="tool_mount" type="fixed">
    <parent link="gripper"/>
    <child link="tool"/>
    <origin xyz="0 0 -0.1" rpy="0 0 0"/>
  </joint>
  <link name="tool"/>
</robot>
