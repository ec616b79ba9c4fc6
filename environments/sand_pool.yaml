# The default multiarm scene: the thesis's ground-penetrating-radar rig (ch. 5).
# Two 6-DOF gantries carry the sender (transmitter) and receiver antennas over a sand pool.
# Units: SI everywhere — metres, radians, seconds (m/s, m/s², rad/s, rad/s²).
#
# World frame: z up, the pool floor at z = 0, the pool interior from (0, 0) to (10, 6).
# Walls 0.2 m thick and 1.2 m high surround it; the sand layer is 0.5 m thick (less than
# half the pool depth), so its surface is at z = 0.5.
#
# The rig (every body drawn is a collision body; see the URDFs):
# transmitter (robots/gantry.urdf), the HIGH gantry: base at (0.5, 0.5, 0), no rotation. Its
#   bridge girder (z 2.8-3.2) spans the pool's width (world y -0.3 to 6.3) and rides floor rails
#   along x outside the south and north walls; x_axis runs along world +x, y_axis along +y.
#   Tool (antenna bottom) at wrist zero = (0.5 + x, 0.5 + y, 1.65 - z): 0.15 m above the sand
#   with the mast down (z = 1), at 1.65 with it up (z = 0).
# receiver (robots/low_gantry.urdf), the LOW gantry: base at (9.5, 0.5, 0), yaw +pi/2: its
#   x_axis runs along world +y, its y_axis along world -x. Its bridge girder (z 1.30-1.45)
#   spans the pool's length (world x -0.2 to 10.2) with its end trucks on rails on top of the
#   west and east walls, 0.1 m above them; the girder lies 0.3 m south of the receiver's
#   antenna (world y = 0.2 + x). Tool at wrist zero = (9.5 - y, 0.5 + x, 1.15 - z), z in
#   [0, 0.6]: 0.15 m above the sand at z = 0.5. Its x_axis is narrowed to [0, 5] m.
# The receiver's whole structure stays below 2.5 m, under the transmitter's girder and carriage
# (2.8 m and up). The transmitter's mast reaches down through the receiver's level, so the
# receiver's girder is a moving obstacle across the whole pool: the transmitter crosses it only
# with its antenna lifted over it (z <= 0.1: antenna bottom >= 1.55 = girder top + the 0.1 m
# safety distance; the problems lift it fully, to 1.65 m). Lifted, the transmitter's antenna still meets the receiver's carriage, mast
# and wrist (up to 1.7-2.5 m) wherever the two tools meet: that is where they must coordinate.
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
    urdf: robots/low_gantry.urdf
    base: {xyz: [9.5, 0.5, 0.0], rpy: [0.0, 0.0, 1.5707963267948966]}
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

# Adjacent links of each gantry (bridge-carriage, carriage-mast, mast-wrist, wrist-antenna)
# are allowed by default. The pairs below cannot touch by construction (the girder sits beside
# the carriage, the mast and wrist at the carriage's centre; the transmitter's antenna cannot
# swing up to its girder, 0.55 m above the lowest wrist); mast-antenna, carriage-antenna and the
# receiver's bridge-antenna (a rolled antenna can swing into its low girder) are checked.
allowed_collisions:
  - [transmitter/bridge, transmitter/mast]
  - [transmitter/bridge, transmitter/wrist]
  - [transmitter/bridge, transmitter/antenna]
  - [receiver/bridge, receiver/mast]
  - [receiver/bridge, receiver/wrist]

# Lift-off/set-down problems: the antennas start and end 0.15 m above the sand (the
# transmitter's mast at its lower end stop, z = 1.0), rise (the transmitter 1.0 m to 1.65 m,
# over the receiver's girder), travel, and come down again; segments of 6 s, 16 s and 6 s (the
# transmitter's longer lift fits in 6 s at its limits, so both robots reach the crossing point
# together). All problems cross at the point (7, 3) of the pool.
# The receiver's profile passes through its lift-off and set-down knots without stopping (all
# four thesis profiles: 434, 353, five-cubic, spline): its knots sit 0.08 m above the start
# (z 0.42), and the profile keeps rising through them to its highest point mid-travel (z 0.33
# with 434 and the spline, 0.11 with 353, 0.10 with five-cubic; 0.8-1.05 m above the floor).
# The transmitter cannot: it must hold its antenna within 0.1 m of its upper end stop (z <= 0.1)
# while the receiver's girder passes under it, and a profile through knots of equal height
# swings past them in the middle segment (the 4-3-4 by v T/4, 3-5-3 and five-cubic ~3x
# further), so no knot height keeps all four profiles between the end stop and z = 0.1 for
# the girder's passage; its knots are at the end stop and it rests at them (the plan report's
# profile_fallback_reason says so).
# head_on and san_diego run at cruise height: the transmitter's antenna at 1.65 m (over the
# receiver's girder), the receiver's at 1.13 m — so they meet the receiver's carriage and mast.
problems:
  - name: crossing
    description: Perpendicular tip paths; the transmitter scans along x while the receiver scans along y.
    start:
      transmitter: [4.5, 2.5, 1.0, 0.0, 0.0, 0.0]  # tool (5, 3, 0.65)
      receiver:    [0.5, 2.5, 0.5, 0.0, 0.0, 0.0]   # tool (7, 1)
    lift_off:
      transmitter: [4.5, 2.5, 0.0, 0.0, 0.0, 0.0]
      receiver:    [0.5, 2.5, 0.42, 0.0, 0.0, 0.0]
    set_down:
      transmitter: [8.5, 2.5, 0.0, 0.0, 0.0, 0.0]
      receiver:    [4.5, 2.5, 0.42, 0.0, 0.0, 0.0]
    goal:
      transmitter: [8.5, 2.5, 1.0, 0.0, 0.0, 0.0]  # tool (9, 3, 0.65)
      receiver:    [4.5, 2.5, 0.5, 0.0, 0.0, 0.0]   # tool (7, 5)
    durations:
      transmitter: [6.0, 16.0, 6.0]
      receiver:    [6.0, 16.0, 6.0]
  - name: acute
    description: Tip paths at 45 degrees, both heading the same general way.
    # The receiver scans 2.8 m, (6, 2) to (8, 4). Over the old 4.2 m scan, (5.5, 1.5) to (8.5, 4.5),
    # the least start delay on this rig (1.06 s by a 10 ms brute-force scan; 1.19 s, delaying the
    # transmitter, when its scan height was 0.98) lies in a window of delays narrower than a
    # collision-map cell (0.22 s) that the certified minimum delay cannot prove (it gave 1.39 s).
    start:
      transmitter: [4.5, 2.5, 1.0, 0.0, 0.0, 0.0]  # tool (5, 3, 0.65)
      receiver:    [1.5, 3.5, 0.5, 0.0, 0.0, 0.0]   # tool (6, 2)
    lift_off:
      transmitter: [4.5, 2.5, 0.0, 0.0, 0.0, 0.0]
      receiver:    [1.5, 3.5, 0.42, 0.0, 0.0, 0.0]
    set_down:
      transmitter: [8.5, 2.5, 0.0, 0.0, 0.0, 0.0]
      receiver:    [3.5, 1.5, 0.42, 0.0, 0.0, 0.0]
    goal:
      transmitter: [8.5, 2.5, 1.0, 0.0, 0.0, 0.0]  # tool (9, 3, 0.65)
      receiver:    [3.5, 1.5, 0.5, 0.0, 0.0, 0.0]   # tool (8, 4)
    durations:
      transmitter: [6.0, 16.0, 6.0]
      receiver:    [6.0, 16.0, 6.0]
  - name: obtuse
    description: Tip paths at 135 degrees, heading towards each other at an angle.
    start:
      transmitter: [4.5, 2.5, 1.0, 0.0, 0.0, 0.0]  # tool (5, 3, 0.65)
      receiver:    [1.0, 1.0, 0.5, 0.0, 0.0, 0.0]   # tool (8.5, 1.5)
    lift_off:
      transmitter: [4.5, 2.5, 0.0, 0.0, 0.0, 0.0]
      receiver:    [1.0, 1.0, 0.42, 0.0, 0.0, 0.0]
    set_down:
      transmitter: [8.5, 2.5, 0.0, 0.0, 0.0, 0.0]
      receiver:    [4.0, 4.0, 0.42, 0.0, 0.0, 0.0]
    goal:
      transmitter: [8.5, 2.5, 1.0, 0.0, 0.0, 0.0]  # tool (9, 3, 0.65)
      receiver:    [4.0, 4.0, 0.5, 0.0, 0.0, 0.0]   # tool (5.5, 4.5)
    durations:
      transmitter: [6.0, 16.0, 6.0]
      receiver:    [6.0, 16.0, 6.0]
  - name: head_on
    description: The same line y = 3 in opposite directions, antennas at cruise height (transmitter over the receiver).
    start:
      transmitter: [4.5, 2.5, 0.0, 0.0, 0.0, 0.0]   # tool (5, 3, 1.65)
      receiver:    [2.5, 0.5, 0.02, 0.0, 0.0, 0.0]   # tool (9, 3, 1.13)
    goal:
      transmitter: [8.5, 2.5, 0.0, 0.0, 0.0, 0.0]   # tool (9, 3, 1.65)
      receiver:    [2.5, 4.5, 0.02, 0.0, 0.0, 0.0]   # tool (5, 3, 1.13)
  - name: san_diego
    description: The same line y = 3 in the same direction; the receiver starts behind, is faster and must pass.
    start:
      transmitter: [5.5, 2.5, 0.0, 0.0, 0.0, 0.0]   # tool (6, 3, 1.65), front
      receiver:    [2.5, 4.5, 0.02, 0.0, 0.0, 0.0]   # tool (5, 3), rear
    goal:
      transmitter: [7.0, 2.5, 0.0, 0.0, 0.0, 0.0]   # tool (7.5, 3): 1.5 m
      receiver:    [2.5, 0.5, 0.02, 0.0, 0.0, 0.0]   # tool (9, 3): 4 m in the same time

# GPR surveys (issue 16; `multiarm survey environments/sand_pool.yaml [--survey NAME]`). The
# antennas fly 0.15 m over the sand (z = 0.65: the transmitter's mast at z = 1.0, the receiver's
# at 0.5), level, with the heading they have at home. Both surveys separate the antennas along
# world y with the transmitter on the + (north) side, because of the receiver's low girder: it
# spans the whole pool along x at y = receiver antenna - 0.3 (z 1.30-1.45), and the
# transmitter's mast reaches down through that level (z 1.2-2.8 at survey height). With the
# transmitter north of the receiver the girder is always on the far side of the receiver; along
# x (the same y for both antennas) the mast would pass 0.3 m from the girder's centre line,
# inside its half width + the mast's + the 0.1 m safety distance. The binding pair is then the
# transmitter's mast against the receiver's carriage (0.4 m along y, z 1.8-2.1): at offset D
# they are D - 0.2 - 0.075 apart, and the antennas (0.3 m boxes) D - 0.3, so D >= 0.4 + margin;
# both surveys keep D >= 0.6 (0.3 m between the antennas, 0.2 beyond the safety distance).
# Stations stay where both antennas reach: the receiver's tool covers world x 4.5-9.5 and both
# cover y 0.5-5.5 (plus the continuous run-in, 0.08 m at 0.2 m/s). Home is above each survey's
# first run-in start with both antennas lifted 0.3 m, so the survey starts and ends by lowering
# and lifting the masts; transitions between lines shift both antennas 0.25 m along x together.
surveys:
  - name: grid_common_offset
    pattern: common_offset
    transmitter: transmitter
    receiver: receiver
    surface: sand
    height: 0.15
    height_tolerance: 0.002
    home: {transmitter: [5.0, 1.22, 0.7, 0.0, 0.0, 0.0], receiver: [0.62, 4.0, 0.2, 0.0, 0.0, 0.0]}
    lines: {direction: y, from: [5.5, 1.5], length: 3.0, count: 12, spacing: 0.25}
    trace_spacing: 0.05     # 61 stations a line, 732 in all
    offset: 0.6
    speed: 0.2
    mode: continuous
  - name: cmp_center
    pattern: common_midpoint
    transmitter: transmitter
    receiver: receiver
    surface: sand
    height: 0.15
    home: {transmitter: [6.5, 2.8, 0.7, 0.0, 0.0, 0.0], receiver: [2.2, 2.5, 0.2, 0.0, 0.0, 0.0]}
    midpoint: [7.0, 3.0]
    direction: y
    offsets: {from: 0.6, to: 3.0, step: 0.1}   # 25 stations: Tx y 3.3-4.5, Rx y 2.7-1.5
    mode: step
    dwell: 0.2
