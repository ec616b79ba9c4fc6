# A factory cell: two pick-and-place portals over one work table with a press standing on it.
# Units: SI everywhere — metres, radians, seconds (m/s, m/s², rad/s, rad/s²).
#
# World frame: z up, the floor at z = 0. The table top (4 m x 2 m) is at z = 0.8 and spans
# x in [0.5, 4.5], y in [0.5, 2.5]; the press stands on it, x in [2.2, 2.8], y in [1.1, 1.9],
# its top at z = 1.5.
#
# loader:   base (0.5, 0, 0), no rotation. Tool (fingertips) at wrist zero = (0.5 + x, y, 1.73 - z).
# unloader: base (4.75, 0, 0.55), yaw +pi/2: its x_axis runs along world +y, its y_axis along
#   world -x; mounted 0.55 m higher so the carriages pass one above the other.
#   Tool at wrist zero = (4.75 - y, x, 2.28 - z).
#
# Joint vectors: [x_axis, y_axis, z_axis, wrist_roll, wrist_pitch, wrist_yaw] in m and rad.
# In `transfer` the loader's own profiled path runs straight through the press: its fixed
# path is a single-arm plan around it (fixed_paths.hpp), which the robots' coordination then
# works with; the unloader's path crosses it above the press.
name: portal_cell
description: Two pick-and-place portals over a work table with a press in the middle
units: SI
safety_distance: 0.05

robots:
  - name: loader
    urdf: robots/portal.urdf
    base: {xyz: [0.5, 0.0, 0.0], rpy: [0.0, 0.0, 0.0]}
    acceleration_limits: [1.0, 1.0, 1.0, 4.0, 4.0, 4.0]
  - name: unloader
    urdf: robots/portal.urdf
    base: {xyz: [4.75, 0.0, 0.55], rpy: [0.0, 0.0, 1.5707963267948966]}
    acceleration_limits: [1.0, 1.0, 1.0, 4.0, 4.0, 4.0]

obstacles:
  - name: table
    type: box
    size: [4.0, 2.0, 0.8]
    pose: {xyz: [2.5, 1.5, 0.4]}
  - name: press
    type: box
    size: [0.6, 0.8, 0.7]
    pose: {xyz: [2.5, 1.5, 1.15]}

allowed_collisions: []

problems:
  - name: transfer
    description: The loader carries a part from (1, 1.25) to (4, 1.25) on the table, its
      lift-off height below the press top; the unloader crosses above the press along x = 2.5.
    start:
      loader:   [0.5, 1.25, 0.85, 0.0, 0.0, 0.0]   # tool (1.0, 1.25, 0.88)
      unloader: [0.2, 2.25, 0.2, 0.0, 0.0, 0.0]    # tool (2.5, 0.2, 2.08)
    lift_off:
      loader:   [0.5, 1.25, 0.45, 0.0, 0.0, 0.0]   # tool z 1.28: under the press top
    set_down:
      loader:   [3.5, 1.25, 0.45, 0.0, 0.0, 0.0]
    goal:
      loader:   [3.5, 1.25, 0.85, 0.0, 0.0, 0.0]   # tool (4.0, 1.25, 0.88)
      unloader: [2.8, 2.25, 0.2, 0.0, 0.0, 0.0]    # tool (2.5, 2.8, 2.08)
