name: lonely
units: SI
safety_distance: 0.05
robots:
  - name: only
    urdf: robots/gantry.urdf
    base: {xyz: [0.5, 0.5, 0.0], rpy: [0, 0, 0]}
    position_limits: {lower: [0, 0, 0, -1, -1, -1], upper: [5, 5, 1, 1, 1, 1]}
    velocity_limits: [0.5, 0.5, 0.3, 1, 1, 1]
    acceleration_limits: 0.5
obstacles:
  - {name: post, type: cylinder, radius: 0.1, length: 1.0, pose: {xyz: [3, 3, 0.5]}}
  - {name: ball, type: sphere, radius: 0.2, pose: {xyz: [4, 1, 0.2]}}
allowed_collisions:
  - [only/antenna, post]
problems:
  - name: move
    start: {only: [1, 1, 0, 0, 0, 0]}
    goal: {only: [2, 2, 0, 0, 0, 0]}
    lift_off: {only: [1, 1, 0.2, 0, 0, 0]}
    set_down: {only: [2, 2, 0.2, 0, 0, 0]}
    durations: {only: [1, 4, 1]}
