# The default multiarm scene: the thesis's ground-penetrating-radar rig (ch. 5).
# Two 6-DOF gantries carry the sender (transmitter) and receiver antennas over a sand pool.
# Units: SI everywhere — metres, radians, seconds (m/s, m/s², rad/s, rad/s²).
#
# World frame: z up, the pool floor at z = 0, the pool interior from (0, 0) to (10, 6).
# Walls 0.2 m thick and 1.2 m high surround it; the sand layer is 0.5 m thick (less than
# half the pool depth), so its surface is at z = 0.5.
#
# transmitter: base at (0.5, 0.5, 0), no rotation: x_axis runs along world +x, y_axis
#   along world +y. Tool (antenna bottom) at wrist zero = (0.5 + x, 0.5 + y, 1.65 - z).
# receiver: base at (9.5, 0.5, -0.5), yaw +pi/2: its x_axis runs along world +y, its y_axis
#   along world -x, mounted 0.5 m lower so the bridges and carriages pass one above the
#   other. Tool at wrist zero = (9.5 - y, 0.5 + x, 1.15 - z). Its x_axis is narrowed to
#   [0, 5] m so the mast stays inside the 6 m wide pool.
# Both reach the overlap region x in [4.5, 9.5], y in [0.5, 5.5]. With the masts fully
# lowered both antennas hang 0.15 m above the sand (transmitter z = 1.0, receiver z = 0.5);
# the receiver can push its antenna into the sand (z > 0.65), which is a collision.
#
# Joint vectors: [x_axis, y_axis, z_axis, wrist_roll, wrist_pitch, wrist_yaw] in m and rad.
# Every problem below collides if both robots move at once along their straight joint paths
# (through lift-off and set-down where given): `multiarm check` shows where and of which type.
name: sand_pool
description: Two gantries with GPR antennas over a 10 m x 6 m sand pool (thesis ch. 5)
units: SI
safety_distance: 0.1

robots:
  - name: transmitter
    urdf: robots/gantry.urdf
    base: {xyz: [0.5, 0.5, 0.0], rpy: [0.0, 0.0, 0.0]}
    # URDF has no acceleration limits: required here (m/s² for the axes, rad/s² for the wrist).
    acceleration_limits: [0.5, 0.5, 0.5, 2.0, 2.0, 2.0]
    # The antennas stay level (tilt of the tool's z axis from the vertical) and keep their heading.
    tool_orientation_tolerance_deg: 2
    tool_yaw_tolerance_deg: 5
  - name: receiver
    urdf: robots/gantry.urdf
    base: {xyz: [9.5, 0.5, -0.5], rpy: [0.0, 0.0, 1.5707963267948966]}
    position_limits:
      lower: [0.0, 0.0, 0.0, -1.5708, -1.5708, -3.1416]
      upper: [5.0, 5.0, 1.0, 1.5708, 1.5708, 3.1416]
    acceleration_limits: [0.5, 0.5, 0.5, 2.0, 2.0, 2.0]
    # The antennas stay level (tilt of the tool's z axis from the vertical) and keep their heading.
    tool_orientation_tolerance_deg: 2
    tool_yaw_tolerance_deg: 5

obstacles:
  - name: sand
    type: box
    size: [10.0, 6.0, 0.5]
    pose: {xyz: [5.0, 3.0, 0.25]}
  - name: wall_west
    type: box
    size: [0.2, 6.4, 1.2]
    pose: {xyz: [-0.1, 3.0, 0.6]}
  - name: wall_east
    type: box
    size: [0.2, 6.4, 1.2]
    pose: {xyz: [10.1, 3.0, 0.6]}
  - name: wall_south
    type: box
    size: [10.0, 0.2, 1.2]
    pose: {xyz: [5.0, -0.1, 0.6]}
  - name: wall_north
    type: box
    size: [10.0, 0.2, 1.2]
    pose: {xyz: [5.0, 6.1, 0.6]}

# Adjacent links of each gantry (carriage-mast, mast-wrist, wrist-antenna) are allowed by
# default; mast-antenna is checked (with roll near +-90 deg the laid-down antenna can reach
# the mast's corner).
allowed_collisions: []

# Lift-off/set-down problems: the antennas start and end 0.15 m above the sand, rise
# 0.6 m, travel level, and come down again; segments of 4 s, 16 s and 4 s.
# All problems cross at the point (7, 3) of the pool.
problems:
  - name: crossing
    description: Perpendicular tip paths; the transmitter scans along x while the receiver scans along y.
    start:
      transmitter: [4.5, 2.5, 1.0, 0.0, 0.0, 0.0]   # tool (5, 3)
      receiver:    [0.5, 2.5, 0.5, 0.0, 0.0, 0.0]   # tool (7, 1)
    lift_off:
      transmitter: [4.5, 2.5, 0.4, 0.0, 0.0, 0.0]
      receiver:    [0.5, 2.5, 0.0, 0.0, 0.0, 0.0]
    set_down:
      transmitter: [8.5, 2.5, 0.4, 0.0, 0.0, 0.0]
      receiver:    [4.5, 2.5, 0.0, 0.0, 0.0, 0.0]
    goal:
      transmitter: [8.5, 2.5, 1.0, 0.0, 0.0, 0.0]   # tool (9, 3)
      receiver:    [4.5, 2.5, 0.5, 0.0, 0.0, 0.0]   # tool (7, 5)
    durations:
      transmitter: [4.0, 16.0, 4.0]
      receiver:    [4.0, 16.0, 4.0]
  - name: acute
    description: Tip paths at 45 degrees, both heading the same general way.
    start:
      transmitter: [4.5, 2.5, 1.0, 0.0, 0.0, 0.0]   # tool (5, 3)
      receiver:    [1.0, 4.0, 0.5, 0.0, 0.0, 0.0]   # tool (5.5, 1.5)
    lift_off:
      transmitter: [4.5, 2.5, 0.4, 0.0, 0.0, 0.0]
      receiver:    [1.0, 4.0, 0.0, 0.0, 0.0, 0.0]
    set_down:
      transmitter: [8.5, 2.5, 0.4, 0.0, 0.0, 0.0]
      receiver:    [4.0, 1.0, 0.0, 0.0, 0.0, 0.0]
    goal:
      transmitter: [8.5, 2.5, 1.0, 0.0, 0.0, 0.0]   # tool (9, 3)
      receiver:    [4.0, 1.0, 0.5, 0.0, 0.0, 0.0]   # tool (8.5, 4.5)
    durations:
      transmitter: [4.0, 16.0, 4.0]
      receiver:    [4.0, 16.0, 4.0]
  - name: obtuse
    description: Tip paths at 135 degrees, heading towards each other at an angle.
    start:
      transmitter: [4.5, 2.5, 1.0, 0.0, 0.0, 0.0]   # tool (5, 3)
      receiver:    [1.0, 1.0, 0.5, 0.0, 0.0, 0.0]   # tool (8.5, 1.5)
    lift_off:
      transmitter: [4.5, 2.5, 0.4, 0.0, 0.0, 0.0]
      receiver:    [1.0, 1.0, 0.0, 0.0, 0.0, 0.0]
    set_down:
      transmitter: [8.5, 2.5, 0.4, 0.0, 0.0, 0.0]
      receiver:    [4.0, 4.0, 0.0, 0.0, 0.0, 0.0]
    goal:
      transmitter: [8.5, 2.5, 1.0, 0.0, 0.0, 0.0]   # tool (9, 3)
      receiver:    [4.0, 4.0, 0.5, 0.0, 0.0, 0.0]   # tool (5.5, 4.5)
    durations:
      transmitter: [4.0, 16.0, 4.0]
      receiver:    [4.0, 16.0, 4.0]
  - name: head_on
    description: The same line y = 3 in opposite directions, antennas at cruise height.
    start:
      transmitter: [4.5, 2.5, 0.5, 0.0, 0.0, 0.0]   # tool (5, 3, 1.15)
      receiver:    [2.5, 0.5, 0.0, 0.0, 0.0, 0.0]   # tool (9, 3, 1.15)
    goal:
      transmitter: [8.5, 2.5, 0.5, 0.0, 0.0, 0.0]   # tool (9, 3, 1.15)
      receiver:    [2.5, 4.5, 0.0, 0.0, 0.0, 0.0]   # tool (5, 3, 1.15)
  - name: san_diego
    description: The same line y = 3 in the same direction; the receiver starts behind, is faster and must pass.
    start:
      transmitter: [5.5, 2.5, 0.5, 0.0, 0.0, 0.0]   # tool (6, 3), front
      receiver:    [2.5, 4.5, 0.0, 0.0, 0.0, 0.0]   # tool (5, 3), rear
    goal:
      transmitter: [7.0, 2.5, 0.5, 0.0, 0.0, 0.0]   # tool (7.5, 3): 1.5 m
      receiver:    [2.5, 0.5, 0.0, 0.0, 0.0, 0.0]   # tool (9, 3): 4 m in the same time
