#!/usr/bin/env bash
# tools/fuzz.sh [--seconds N] [--runs N] [--target NAME]...
# Builds the libFuzzer targets of tests/fuzz/ (scene, urdf, plan_json, http_request,
# profile_args) with clang-14 (-fsanitize=fuzzer,address,undefined) in build-fuzz/ and runs each
# for N seconds (default 60) or N executions (--runs; with both, whichever comes first), one
# after the other, from its seed corpus tests/fuzz/corpus/<target>/ (new inputs go to
# build-fuzz/corpus/<target>/). Prints the executions per target; exits 1 on any crash, leak,
# timeout or out-of-memory, naming the reproducer (rerun: build-fuzz/tests/fuzz/<target>_fuzzer FILE).
set -euo pipefail
cd "$(dirname "$0")/.."

usage() { sed -n '2,9s/^# \{0,1\}//p' "$0"; }
all_targets=(scene urdf plan_json http_request profile_args)
seconds=60
runs=-1
targets=()
while (($#)); do
  case "$1" in
    --seconds) seconds="${2:?--seconds needs a number}"; shift 2 ;;
    --runs) runs="${2:?--runs needs a number}"; shift 2 ;;
    --target) targets+=("${2:?--target needs a name}"); shift 2 ;;
    -h|--help) usage; exit 0 ;;
    *) echo "fuzz.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
if ! [[ $seconds =~ ^[0-9]+$ ]] || ((seconds == 0)); then
  echo "fuzz.sh: --seconds must be a positive whole number, got '$seconds'" >&2
  exit 2
fi
if ! [[ $runs =~ ^(-1|[0-9]+)$ ]]; then
  echo "fuzz.sh: --runs must be a whole number, got '$runs'" >&2
  exit 2
fi
((${#targets[@]})) || targets=("${all_targets[@]}")
for t in "${targets[@]}"; do
  if [[ ! -f tests/fuzz/${t}_fuzzer.cpp ]]; then echo "fuzz.sh: no target '$t' (${all_targets[*]})" >&2; exit 2; fi
done
for tool in clang-14 clang++-14; do
  command -v "$tool" >/dev/null || { echo "fuzz.sh: $tool not found (run tools/setup.sh)" >&2; exit 2; }
done

build=build-fuzz
# Eigen's aligned malloc must match Debian's uninstrumented libompl (TOOLCHAIN.md).
flags="-O2 -g -fno-omit-frame-pointer -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined"
flags+=" -DEIGEN_MALLOC_ALREADY_ALIGNED=1"
launcher=()
if command -v ccache >/dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
mkdir -p "$build"
cmake -S . -B "$build" -DCMAKE_CXX_COMPILER=clang++-14 "${launcher[@]}" \
  -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS_RELEASE="$flags" \
  -DMULTIARM_BUILD_TESTS=OFF -DMULTIARM_BUILD_BENCHMARKS=OFF -DMULTIARM_BUILD_FUZZERS=ON >"$build/configure.log" 2>&1 ||
  { cat "$build/configure.log" >&2; exit 2; }
cmake --build "$build" -j"${FUZZ_JOBS:-2}" --target "${targets[@]/%/_fuzzer}"

export ASAN_OPTIONS="detect_leaks=1:${ASAN_OPTIONS:-}"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:${UBSAN_OPTIONS:-}"
status=0
summary=()
for t in "${targets[@]}"; do
  work="$build/corpus/$t"
  artifacts="$build/artifacts/$t/"
  log="$build/$t.log"
  mkdir -p "$work" "$artifacts"
  dict=()
  if [[ -f tests/fuzz/$t.dict ]]; then dict=(-dict="tests/fuzz/$t.dict"); fi
  echo "fuzz: $t for $seconds s (log: $log)" >&2
  set +e
  "$build/tests/fuzz/${t}_fuzzer" -max_total_time="$seconds" -runs="$runs" -timeout=30 -rss_limit_mb=2048 -max_len=65536 \
    -print_final_stats=1 -artifact_prefix="$artifacts" "${dict[@]}" "$work" "tests/fuzz/corpus/$t" >"$log" 2>&1
  rc=$?
  set -e
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -n 1 || true)
  if ((rc != 0)); then
    reproducer=$(grep -o 'Test unit written to [^ ]*' "$log" | tail -n 1 | sed 's/Test unit written to //' || true)
    grep -m 1 -E '^(==[0-9]+==ERROR|SUMMARY|.*runtime error)' "$log" >&2 || tail -n 5 "$log" >&2
    summary+=("$t: FAILED (exit $rc) after ${execs:-?} executions; reproducer: ${reproducer:-none written, see $log}")
    status=1
  else
    summary+=("$t: ${execs:-?} executions ($(grep -o 'Done [0-9]* runs in [0-9]* second' "$log" | tail -n 1 || echo "at most $seconds s")), no crash")
  fi
done
printf 'fuzz: %s\n' "${summary[@]}"
exit "$status"
