# The thesis's Cartesian robot 1 and robot 2 (ch. 2.3, appendices A and B) sharing one workspace.
# Units: SI — metres, radians, seconds.
#
# Robot frames are exactly the thesis's (eqs. 2.14-2.17, see the URDFs); the bases place
# both tips in one region:
#   robot1: base (0, 0, 2.5); tip at wrist zero = (q3, 2 + q1, 0.5 + q2)
#   robot2: base (0, 0, 0);   tip at wrist zero = (q2, 2.5 + q3, 0.5 + q1)
# Joint vectors: [joint1, joint2, joint3, wrist_roll, wrist_pitch, wrist_yaw].
# Only link 3 and the tool carry collision geometry (sec. 4.3.2).
name: thesis_robots
description: Thesis robots 1 and 2 (appendices A, B) in a common task space
units: SI
safety_distance: 0.05

robots:
  - name: robot1
    urdf: robots/thesis_robot1.urdf
    base: {xyz: [0.0, 0.0, 2.5], rpy: [0.0, 0.0, 0.0]}
    acceleration_limits: [0.5, 0.5, 0.5, 2.0, 2.0, 2.0]
  - name: robot2
    urdf: robots/thesis_robot2.urdf
    base: {xyz: [0.0, 0.0, 0.0], rpy: [0.0, 0.0, 0.0]}
    acceleration_limits: [0.5, 0.5, 0.5, 2.0, 2.0, 2.0]

obstacles:
  - name: floor
    type: box
    size: [6.0, 8.0, 0.2]
    pose: {xyz: [0.0, 2.5, -0.7]}

problems:
  - name: crossing
    description: Robot 1's tip runs along x, robot 2's along y; the paths cross at (0, 2.5, 0.5).
    start:
      robot1: [0.5, 0.0, -1.5, 0.0, 0.0, 0.0]   # tip (-1.5, 2.5, 0.5)
      robot2: [0.0, 0.0, -1.5, 0.0, 0.0, 0.0]   # tip (0, 1.0, 0.5)
    goal:
      robot1: [0.5, 0.0, 1.5, 0.0, 0.0, 0.0]    # tip (1.5, 2.5, 0.5)
      robot2: [0.0, 0.0, 1.5, 0.0, 0.0, 0.0]    # tip (0, 4.0, 0.5)
  - name: tool_lines
    description: Robot 1's tool follows Cartesian straight lines (thesis sec. 3.3.1) from (-1.5, 2.5, 0.5)
      through (0, 2.5, 0.5) to (1, 3.5, 0.5), turning 0.5 rad about the vertical on the second line,
      blended 0.2 m at the corner; robot 2's tip crosses the first line at (0, 2.5, 0.5), where both
      would arrive together.
    # Tool poses in the world frame; robot 1's joints come from resolved rate (eqs. 5.3-5.5).
    tip_path:
      robot1:
        speed: 0.2   # m/s along the lines
        blend: 0.2   # m before and after the corner
        waypoints:
          - {xyz: [-1.5, 2.5, 0.5], rpy: [0.0, 0.0, 0.0]}
          - {xyz: [0.0, 2.5, 0.5], rpy: [0.0, 0.0, 0.0]}
          - {xyz: [1.0, 3.5, 0.5], rpy: [0.0, 0.0, 0.5]}
    start:
      robot2: [0.0, 0.0, -2.0, 0.0, 0.0, 0.0]   # tip (0, 0.5, 0.5)
    goal:
      robot2: [0.0, 0.0, 2.0, 0.0, 0.0, 0.0]    # tip (0, 4.5, 0.5)
