# Three gantries over one sand pool (N > 2): the sand_pool.yaml rig plus a third arm.
# Units: SI — metres, radians, seconds. Same pool as sand_pool.yaml: interior (0,0)-(10,6),
# floor z = 0, walls 1.2 m high, sand surface at z = 0.5.
#
# transmitter: base (0.5, 0.5, 0), tool at wrist zero = (0.5 + x, 0.5 + y, 1.65 - z)
# receiver:    base (9.5, 0.5, -0.5), yaw +pi/2, tool = (9.5 - y, 0.5 + x, 1.15 - z)
# surveyor:    base (9.5, 5.5, 0.5), yaw pi (x_axis along world -x, y_axis along world -y),
#              mounted 0.5 m higher (its carriage passes above the others'),
#              tool = (9.5 - x, 5.5 - y, 2.15 - z)
name: three_gantries
description: Three gantries sharing the sand pool
units: SI
safety_distance: 0.1

robots:
  - name: transmitter
    urdf: robots/gantry.urdf
    base: {xyz: [0.5, 0.5, 0.0]}
    acceleration_limits: [0.5, 0.5, 0.5, 2.0, 2.0, 2.0]
  - name: receiver
    urdf: robots/gantry.urdf
    base: {xyz: [9.5, 0.5, -0.5], rpy: [0.0, 0.0, 1.5707963267948966]}
    position_limits:
      lower: [0.0, 0.0, 0.0, -1.5708, -1.5708, -3.1416]
      upper: [5.0, 5.0, 1.0, 1.5708, 1.5708, 3.1416]
    acceleration_limits: [0.5, 0.5, 0.5, 2.0, 2.0, 2.0]
  - name: surveyor
    urdf: robots/gantry.urdf
    base: {xyz: [9.5, 5.5, 0.5], rpy: [0.0, 0.0, 3.141592653589793]}
    acceleration_limits: [0.5, 0.5, 0.5, 2.0, 2.0, 2.0]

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

problems:
  - name: three_way
    description: The transmitter runs along y = 3 (+x), the receiver along x = 7 (+y), the surveyor
      diagonally; all three tool paths pass (7, 3) at mid-time.
    start:
      transmitter: [4.5, 2.5, 0.5, 0.0, 0.0, 0.0]   # tool (5, 3, 1.15)
      receiver:    [0.5, 2.5, 0.0, 0.0, 0.0, 0.0]   # tool (7, 1, 1.15)
      surveyor:    [1.0, 4.0, 0.5, 0.0, 0.0, 0.0]   # tool (8.5, 1.5, 1.65)
    goal:
      transmitter: [8.5, 2.5, 0.5, 0.0, 0.0, 0.0]   # tool (9, 3)
      receiver:    [4.5, 2.5, 0.0, 0.0, 0.0, 0.0]   # tool (7, 5)
      surveyor:    [4.0, 1.0, 0.5, 0.0, 0.0, 0.0]   # tool (5.5, 4.5)
  - name: parallel_scan
    description: All three scan side by side without meeting (a problem that needs no avoidance).
    start:
      transmitter: [0.5, 0.5, 0.8, 0.0, 0.0, 0.0]   # tool (1, 1)
      receiver:    [2.5, 4.0, 0.3, 0.0, 0.0, 0.0]   # tool (5.5, 3)
      surveyor:    [0.5, 0.5, 0.5, 0.0, 0.0, 0.0]   # tool (9, 5)
    goal:
      transmitter: [3.5, 0.5, 0.8, 0.0, 0.0, 0.0]   # tool (4, 1)
      receiver:    [4.5, 4.0, 0.3, 0.0, 0.0, 0.0]   # tool (5.5, 5)
      surveyor:    [2.5, 0.5, 0.5, 0.0, 0.0, 0.0]   # tool (7, 5)
