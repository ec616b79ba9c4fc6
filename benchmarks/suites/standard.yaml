# The standard multiarm benchmark suite:  multiarm bench --suite benchmarks/suites/standard.yaml --out DIR
# Scenes are relative to this file. Units: SI (time_limit in seconds). An entry without
# `problems` runs all of its scene's problems, or only its random ones when it asks for some.
runs: 5
time_limit: 1.0
strategies: [time-adjust, path-modify, reactive]
# BITstar is left out: OMPL 1.5's Benchmark reads BIT*'s progress properties from a second
# thread while it plans, and its nearest-neighbour structure is not thread-safe (segfaults).
planners: [RRTConnect, PRM, RRTstar, KPIECE1]
entries:
  # The five collision types of thesis sec. 4.1 in the sand pool.
  - scene: ../../environments/sand_pool.yaml
    problems: [crossing, acute, obtuse, head_on, san_diego]
  # The thesis's robots 1 and 2 (appendix A/B frames).
  - scene: ../../environments/thesis_robots.yaml
  # Three gantries in one pool (N > 2).
  - scene: ../../environments/three_gantries.yaml
  # Two pick-and-place portals; the loader's own path hits the press (a single-arm detour first).
  - scene: ../../environments/portal_cell.yaml
  # Seeded random start/goal pairs in the sand pool (both states valid).
  - scene: ../../environments/sand_pool.yaml
    random_problems: {count: 20, seed: 7}
