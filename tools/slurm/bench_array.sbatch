#!/bin/bash
# A `multiarm bench` campaign as a Slurm job array, one shard per task, and a dependent job that
# merges the shards (docs/benchmarks.md). From the checkout, with the command built:
#
#   jid=$(sbatch --parsable --array=1-4 tools/slurm/bench_array.sbatch benchmarks/suites/standard.yaml bench)
#   sbatch --dependency=afterok:$jid tools/slurm/bench_array.sbatch --merge bench
#
# Task k of an array of n tasks (any contiguous range, e.g. 1-4 or 0-3) runs shard k/n into
# OUT/shard-k-of-n/; the merge job writes OUT/merged/ (comparison.md/.csv, runs.csv, one OMPL
# log per problem, results.db). Extra arguments after OUT go to `multiarm bench` (e.g. --runs 10).
# The command: $MULTIARM, else build/multiarm in the submit directory, else `multiarm` on PATH.
#SBATCH --job-name=multiarm-bench
#SBATCH --output=multiarm-bench-%A_%a.out
#SBATCH --cpus-per-task=1
set -euo pipefail

multiarm="${MULTIARM:-}"
if [[ -z "$multiarm" ]]; then
  if [[ -x "${SLURM_SUBMIT_DIR:-.}/build/multiarm" ]]; then multiarm="${SLURM_SUBMIT_DIR:-.}/build/multiarm"; else multiarm=multiarm; fi
fi

if [[ "${1:-}" == "--merge" ]]; then
  out="${2:?usage: bench_array.sbatch --merge OUT}"
  shopt -s nullglob
  shards=("$out"/shard-*-of-*/)
  if ((${#shards[@]} == 0)); then
    echo "bench_array.sbatch: no shard directories in $out (did the array run?)" >&2
    exit 2
  fi
  exec "$multiarm" bench --merge "${shards[@]}" --out "$out/merged"
fi

suite="${1:?usage: bench_array.sbatch SUITE OUT [bench options...]}"
out="${2:?usage: bench_array.sbatch SUITE OUT [bench options...]}"
shift 2
: "${SLURM_ARRAY_TASK_ID:?run it as a job array: sbatch --array=1-N}"
count="${SLURM_ARRAY_TASK_COUNT:?run it as a job array: sbatch --array=1-N}"
index=$((SLURM_ARRAY_TASK_ID - ${SLURM_ARRAY_TASK_MIN:-1} + 1))
exec "$multiarm" bench --suite "$suite" --shard "$index/$count" --out "$out/shard-$index-of-$count" "$@"
