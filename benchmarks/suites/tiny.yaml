# A one-run suite for CI: checks that the logs load into ompl_benchmark_statistics.
runs: 1
time_limit: 2.0
strategies: [time-adjust, path-modify]
planners: [RRTConnect]
entries:
  - scene: ../../environments/sand_pool.yaml
    problems: [crossing]
  # One seeded random start/goal pair: problems not in the scene file go through every strategy.
  - scene: ../../environments/sand_pool.yaml
    random_problems: {count: 1, seed: 3}
