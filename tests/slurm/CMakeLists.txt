# A real single-node Slurm (munged, slurmctld, slurmd on localhost) runs the bench job array of
# tools/slurm/bench_array.sbatch and its merge job; the merged result must equal the unsharded
# run (issue #18). Needs root (the daemons' SlurmUser) and tools/setup.sh's slurm-wlm and munge.
add_test(NAME slurm.bench_array_single_node
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_bench_test.sh $<TARGET_FILE:multiarm_cli> ${PROJECT_SOURCE_DIR})
set_tests_properties(slurm.bench_array_single_node PROPERTIES TIMEOUT 900 LABELS no_sanitizer)
