#!/usr/bin/env bash
# tools/sanitizers.sh [BUILD_DIR]
# Builds the C++ tests with AddressSanitizer + UndefinedBehaviorSanitizer (LeakSanitizer on) in
# BUILD_DIR (default build-asan) and runs them, all but the tests labelled no_sanitizer (Python,
# the browser, Slurm's daemons and the find_package consumer: processes that are not instrumented;
# the Python module is not built here). Any report
# fails the test that triggered it. Used by .ci/run after the plain suite.
set -euo pipefail
cd "$(dirname "$0")/.."
build="${1:-build-asan}"
# -DEIGEN_MALLOC_ALREADY_ALIGNED=1: Eigen's inline aligned malloc would differ from Debian's
# uninstrumented libompl and ASan would report a false bad-free (TOOLCHAIN.md).
# -O1: what ASan recommends (fast enough to run, quicker to build than -O2 on 2 cores).
flags="-O1 -g1 -fno-omit-frame-pointer -fsanitize=address,undefined -fno-sanitize-recover=undefined"
flags+=" -DEIGEN_MALLOC_ALREADY_ALIGNED=1"
launcher=()
if command -v ccache >/dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
cmake -S . -B "$build" "${launcher[@]}" -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS_RELEASE="$flags" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" -DMULTIARM_BUILD_BENCHMARKS=OFF -DMULTIARM_TEST_TIMEOUT=1500 \
  -DMULTIARM_BUILD_PYTHON=OFF  # an uninstrumented interpreter cannot load an ASan module
cmake --build "$build" -j2
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:halt_on_error=1:${ASAN_OPTIONS:-}"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:${UBSAN_OPTIONS:-}"
export LSAN_OPTIONS="suppressions=$PWD/tools/lsan.supp:print_suppressions=0:${LSAN_OPTIONS:-}"
ctest --test-dir "$build" --output-on-failure -j2 -LE no_sanitizer
