#!/usr/bin/env bash
# bench_shards_test.sh MULTIARM SOURCE_DIR OUT
# The GNU parallel recipe of docs/benchmarks.md on benchmarks/suites/tiny.yaml: 3 shards run by
# `parallel`, merged by `multiarm bench --merge`, compared with the unsharded run up to row order
# and wall times (tools/compare_bench.py); then the merge's refusals (a missing shard, a repeated
# one) exit 2 naming the shard.
set -euo pipefail
multiarm="$(realpath "$1")"
src="$(realpath "$2")"
out="$3"
suite="$src/benchmarks/suites/tiny.yaml"
rm -rf "$out"
mkdir -p "$out"
command -v parallel >/dev/null || { echo "GNU parallel is not installed (tools/setup.sh installs it)" >&2; exit 1; }

parallel --will-cite --halt now,fail=1 -j 2 \
  "$multiarm" bench --suite "$suite" --shard {}/3 --out "$out/shard-{}" ">" "$out/shard-{}.md" ::: 1 2 3
"$multiarm" bench --merge "$out"/shard-1 "$out"/shard-2 "$out"/shard-3 --out "$out/merged" >/dev/null
"$multiarm" bench --suite "$suite" --out "$out/whole" >/dev/null 2>&1
ompl_benchmark_statistics "$out"/whole/*.log -d "$out/whole/results.db" >/dev/null
/usr/bin/python3 "$src/tools/compare_bench.py" "$out/merged" "$out/whole"

expect_refusal() {  # expect_refusal TEXT ARGS...: exit 2 and TEXT on stderr
  local text="$1"
  shift
  set +e
  "$multiarm" bench "$@" >/dev/null 2>"$out/err.txt"
  local rc=$?
  set -e
  if [[ $rc -ne 2 ]] || ! grep -qF -- "$text" "$out/err.txt"; then
    echo "expected exit 2 and '$text' from: multiarm bench $*; got $rc: $(cat "$out/err.txt")" >&2
    exit 1
  fi
}
expect_refusal "shard 2/3 is missing" --merge "$out"/shard-1 "$out"/shard-3 --out "$out/bad"
expect_refusal "is also in" --merge "$out"/shard-1 "$out"/shard-1 "$out"/shard-2 --out "$out/bad"
expect_refusal "holds no shard.json" --merge "$out"/whole --out "$out/bad"
expect_refusal "--shard: expected i/n" --suite "$suite" --shard 4/3 --out "$out/bad"

# Progress: plain lines when stderr is not a terminal; a bar redrawn in place, with an ETA, on a
# terminal (script(1) gives the command a pseudo-terminal).
"$multiarm" bench --suite "$suite" --shard 1/3 --out "$out/plain" 2>"$out/plain.err" >/dev/null
if grep -q $'\r' "$out/plain.err" || ! grep -q '^bench: \[[0-9]*/[0-9]* cells\] done$' "$out/plain.err"; then
  echo "plain progress expected on a pipe, got: $(cat -v "$out/plain.err")" >&2
  exit 1
fi
script -qec "'$multiarm' bench --suite '$suite' --shard 3/3 --out '$out/tty' >/dev/null" /dev/null >"$out/tty.txt"
if ! grep -q $'\r' "$out/tty.txt" || ! grep -q 'ETA [0-9]*:[0-9][0-9]:[0-9][0-9]' "$out/tty.txt" ||
  ! grep -q '\] 3/3 ETA 0:00:00' "$out/tty.txt"; then
  echo "a progress bar with an ETA expected on a terminal, got: $(cat -v "$out/tty.txt")" >&2
  exit 1
fi
echo "bench shards: merged 3 shards equal the unsharded run; progress plain on a pipe, a bar on a terminal"
