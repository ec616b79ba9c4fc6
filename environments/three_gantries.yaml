# Three gantries over one sand pool (N > 2): the sand_pool.yaml rig plus a second low gantry.
# Units: SI — metres, radians, seconds. Same pool as sand_pool.yaml: interior (0,0)-(10,6),
# floor z = 0, walls 1.2 m high, sand surface at z = 0.5.
#
# transmitter (robots/gantry.urdf), HIGH: base (0.5, 0.5, 0); girder z 2.8-3.2 spanning the
#   pool's width, on floor rails along x outside the long walls; tool at wrist zero =
#   (0.5 + x, 0.5 + y, 1.65 - z).
# receiver (robots/low_gantry.urdf), LOW: base (9.5, 0.5, 0), yaw +pi/2; girder z 1.30-1.45
#   spanning the pool's length on rails on top of the west and east walls, 0.3 m south of its
#   antenna; tool = (9.5 - y, 0.5 + x, 1.15 - z), reaching x in [4.5, 9.5].
# surveyor (robots/low_gantry.urdf), LOW, on the same wall rails as the receiver: base
#   (0.5, 5.5, 0), yaw -pi/2 (x_axis along world -y, y_axis along world +x); its girder lies
#   0.3 m north of its antenna; tool = (0.5 + y, 5.5 - x, 1.15 - z), reaching x in [0.5, 5.5].
# The two low girders share rails and can never pass each other: the receiver always stays
# south of the surveyor (its carriage at least 0.1 m from the surveyor's girder), which the
# problems respect. The transmitter crosses either low girder only with its antenna lifted
# (z <= 0.1); lifted, it still meets the low gantries' carriages, masts and wrists.
name: three_gantries
description: Three gantries sharing the sand pool (one high, two low on shared rails)
units: SI
safety_distance: 0.1

robots:
  - name: transmitter
    urdf: robots/gantry.urdf
    base: {xyz: [0.5, 0.5, 0.0]}
    acceleration_limits: [0.5, 0.5, 0.5, 2.0, 2.0, 2.0]
  - name: receiver
    urdf: robots/low_gantry.urdf
    base: {xyz: [9.5, 0.5, 0.0], rpy: [0.0, 0.0, 1.5707963267948966]}
    acceleration_limits: [0.5, 0.5, 0.5, 2.0, 2.0, 2.0]
  - name: surveyor
    urdf: robots/low_gantry.urdf
    base: {xyz: [0.5, 5.5, 0.0], rpy: [0.0, 0.0, -1.5707963267948966]}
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

# Pairs that cannot touch by construction (see sand_pool.yaml and the URDFs).
allowed_collisions:
  - [transmitter/bridge, transmitter/mast]
  - [transmitter/bridge, transmitter/wrist]
  - [transmitter/bridge, transmitter/antenna]
  - [receiver/bridge, receiver/mast]
  - [receiver/bridge, receiver/wrist]
  - [surveyor/bridge, surveyor/mast]
  - [surveyor/bridge, surveyor/wrist]

problems:
  - name: three_way
    description: The transmitter runs along y = 3 (+x) with its antenna lifted; the receiver comes
      up x = 7 (+y) and the surveyor down x = 5.2 (-y), each to just past that line, the surveyor
      staying north of the receiver (their girders share rails); all moving at once, the
      transmitter meets the surveyor near x = 5.2 and the receiver near x = 7.
    start:
      transmitter: [3.0, 2.5, 0.04, 0.0, 0.0, 0.0]   # tool (3.5, 3, 1.61)
      receiver:    [0.5, 2.5, 0.02, 0.0, 0.0, 0.0]   # tool (7, 1, 1.13)
      surveyor:    [1.9, 4.7, 0.02, 0.0, 0.0, 0.0]   # tool (5.2, 3.6, 1.13)
    goal:
      transmitter: [7.0, 2.5, 0.04, 0.0, 0.0, 0.0]   # tool (7.5, 3)
      receiver:    [2.6, 2.5, 0.02, 0.0, 0.0, 0.0]   # tool (7, 3.1)
      surveyor:    [2.3, 4.7, 0.02, 0.0, 0.0, 0.0]   # tool (5.2, 3.2)
  - name: parallel_scan
    description: All three scan side by side without meeting (a problem that needs no avoidance).
    start:
      transmitter: [0.5, 0.5, 0.8, 0.0, 0.0, 0.0]   # tool (1, 1, 0.85)
      receiver:    [2.5, 4.0, 0.3, 0.0, 0.0, 0.0]   # tool (5.5, 3, 0.85)
      surveyor:    [0.0, 0.5, 0.3, 0.0, 0.0, 0.0]   # tool (1, 5.5, 0.85)
    goal:
      transmitter: [3.5, 0.5, 0.8, 0.0, 0.0, 0.0]   # tool (4, 1)
      receiver:    [4.5, 4.0, 0.3, 0.0, 0.0, 0.0]   # tool (5.5, 5)
      surveyor:    [0.0, 3.5, 0.3, 0.0, 0.0, 0.0]   # tool (4, 5.5)
