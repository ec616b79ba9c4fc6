# A factory cell: two pick-and-place portals over one work table with a press standing on it.
# Units: SI everywhere — metres, radians, seconds (m/s, m/s², rad/s, rad/s²).
#
# World frame: z up, the floor at z = 0. The table top (4 m x 2 m) is at z = 0.8 and spans
# x in [0.5, 4.5], y in [0.5, 2.5]; the press stands on it, x in [2.2, 2.8], y in [1.1, 1.9],
# its top at z = 1.5.
#
# Both portals (robots/portal.urdf) ride ONE pair of floor rails along x, at y = -0.2 and 3.2,
# beyond the table and out of the arms' reach; their girders (z 2.45-2.75) span y in [-0.2, 3.2]
# at the same height, so they can never pass each other: the loader always works west of the
# unloader (its carriage at least the 0.05 m safety distance from the unloader's girder). That
# is a constraint the robots' coordination must keep.
# loader:   base (0.5, 0, 0), no rotation; girder 0.325 m west of its tool.
#   Tool (fingertips) at wrist zero = (0.5 + x, y, 1.73 - z).
# unloader: base (4.5, 3, 0), yaw pi: its x_axis runs along world -x, its y_axis along world -y;
#   girder 0.325 m east of its tool. Tool at wrist zero = (4.5 - x, 3 - y, 1.73 - z).
#
# Joint vectors: [x_axis, y_axis, z_axis, wrist_roll, wrist_pitch, wrist_yaw] in m and rad.
# In `transfer` the loader's own profiled path runs straight through the press: its fixed
# path is a single-arm plan around it (fixed_paths.hpp), which the robots' coordination then
# works with; the unloader clears the loader's set-down area, moving east ahead of it.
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
    base: {xyz: [4.5, 3.0, 0.0], rpy: [0.0, 0.0, 3.141592653589793]}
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

# Pairs that cannot touch by construction (see robots/portal.urdf).
allowed_collisions:
  - [loader/bridge, loader/mast]
  - [loader/bridge, loader/wrist]
  - [loader/bridge, loader/gripper]
  - [unloader/bridge, unloader/mast]
  - [unloader/bridge, unloader/wrist]
  - [unloader/bridge, unloader/gripper]

problems:
  - name: transfer
    description: The loader carries a part from (1, 1.25) to (4, 1.25) on the table, its
      lift-off height below the press top; the unloader carries a full tray from beside the
      press at (3.2, 2.3) to the out-feed at (4.4, 0.6), slowly, across the loader's set-down place.
    start:
      loader:   [0.5, 1.25, 0.85, 0.0, 0.0, 0.0]   # tool (1.0, 1.25, 0.88)
      unloader: [1.3, 0.7, 0.85, 0.0, 0.0, 0.0]    # tool (3.2, 2.3, 0.88)
    lift_off:
      loader:   [0.5, 1.25, 0.45, 0.0, 0.0, 0.0]   # tool z 1.28: under the press top
      unloader: [1.3, 0.7, 0.65, 0.0, 0.0, 0.0]    # tool z 1.08; it keeps rising (to 1.25 with 434, 1.63 with five-cubic)
    set_down:
      unloader: [0.1, 2.4, 0.65, 0.0, 0.0, 0.0]
      loader:   [3.5, 1.25, 0.45, 0.0, 0.0, 0.0]
    goal:
      loader:   [3.5, 1.25, 0.85, 0.0, 0.0, 0.0]   # tool (4.0, 1.25, 0.88)
      unloader: [0.1, 2.4, 0.85, 0.0, 0.0, 0.0]    # tool (4.4, 0.6, 0.88)
    durations:
      unloader: [6.0, 12.0, 6.0]
