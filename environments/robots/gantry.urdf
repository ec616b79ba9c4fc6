<?xml version="1.0"?>
<!--
  A 6-DOF Cartesian gantry of the sand-pool scanner (thesis ch. 5): three prismatic
  axes (bridge along x, carriage along y, mast down along -z) and a spherical wrist
  made of three revolute joints with coincident origins, carrying a GPR antenna.
  Units: SI (m, rad, m/s, rad/s). The base_link frame sits at the rails' origin
  corner, z up. Acceleration limits are not part of URDF: the scene file gives
  them per robot (as MoveIt's joint_limits.yaml does).
  Collision geometry: every drawn body. The bridge is a box girder (0.3 m wide, 0.4 m deep) on
  the -x side of the carriage, which runs along its +x face: the mast (at the carriage's centre)
  never passes through it, so bridge-mast, bridge-wrist and bridge-antenna cannot touch by
  construction (scenes allow those pairs). The girder is 6.6 m long, y in [-0.8, 5.8] of the base
  frame: its end trucks stand on floor rails outside a 6 m pool and are not modelled (no arm
  reaches them).
-->
<robot name="gantry">
  <link name="base_link"/>

  <!-- Bridge: rides the rails along x. -->
  <joint name="x_axis" type="prismatic">
    <parent link="base_link"/>
    <child link="bridge"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0.0" upper="9.0" velocity="0.5" effort="2000"/>
  </joint>
  <link name="bridge">
    <visual>
      <origin xyz="-0.4 2.5 3.0" rpy="0 0 0"/>
      <geometry><box size="0.3 6.6 0.4"/></geometry>
    </visual>
    <collision>
      <origin xyz="-0.4 2.5 3.0" rpy="0 0 0"/>
      <geometry><box size="0.3 6.6 0.4"/></geometry>
    </collision>
  </link>

  <!-- Carriage: runs along the bridge's +x face (y), 3 m above the base. -->
  <joint name="y_axis" type="prismatic">
    <parent link="bridge"/>
    <child link="carriage"/>
    <origin xyz="0 0 3.0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.0" upper="5.0" velocity="0.5" effort="1000"/>
  </joint>
  <link name="carriage">
    <visual><geometry><box size="0.5 0.5 0.3"/></geometry></visual>
    <collision><geometry><box size="0.5 0.5 0.3"/></geometry></collision>
  </link>

  <!-- Mast: slides down through the carriage; its frame is at the wrist centre. -->
  <joint name="z_axis" type="prismatic">
    <parent link="carriage"/>
    <child link="mast"/>
    <origin xyz="0 0 -0.9" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="0.0" upper="1.0" velocity="0.3" effort="800"/>
  </joint>
  <link name="mast">
    <visual>
      <origin xyz="0 0 0.9" rpy="0 0 0"/>
      <geometry><box size="0.15 0.15 1.6"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0.9" rpy="0 0 0"/>
      <geometry><box size="0.15 0.15 1.6"/></geometry>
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
