#!/usr/bin/env bash
# Quick start, command 2: installs what is missing, builds, runs the whole test suite with
# ctest and prints its summary; then builds the unit tests with AddressSanitizer +
# UndefinedBehaviorSanitizer in build-asan/ (or $OCTOCLEAR_ASAN_BUILD_DIR) and runs them
# (docs/reliability.md). Exits non-zero on any failure.
# Extra arguments go to the first ctest, e.g. `scripts/test.sh -L unit`.
# OCTOCLEAR_SKIP_SANITIZE=1 skips the sanitizer stage (for developers; CI runs it).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD_DIR="${OCTOCLEAR_BUILD_DIR:-$ROOT/build}"
ASAN_DIR="${OCTOCLEAR_ASAN_BUILD_DIR:-$ROOT/build-asan}"
"$ROOT/scripts/install-deps.sh"
if [ -z "${CMAKE_CXX_COMPILER_LAUNCHER:-}" ] && command -v ccache >/dev/null 2>&1; then
  export CMAKE_CXX_COMPILER_LAUNCHER=ccache
fi
"$ROOT/scripts/build.sh"
if ! command -v slurmctld >/dev/null 2>&1 || ! command -v munged >/dev/null 2>&1; then
  echo "test.sh: Slurm and munge are not installed: the cluster test (label cluster) is skipped;" \
       "scripts/install-deps.sh --cluster installs them"
fi
(cd "$BUILD_DIR" && ctest --output-on-failure -j "$(nproc)" --timeout 900 "$@")

if [ "${OCTOCLEAR_SKIP_SANITIZE:-0}" = "1" ]; then
  echo "test.sh: sanitizer stage skipped (OCTOCLEAR_SKIP_SANITIZE=1)"
  exit 0
fi
start=$(date +%s)
# Only what the unit label runs (the libraries, the octoclear binary and the unit-test
# executables): no benchmarks, no integration or regression suites, no header checks; at -O1,
# the level AddressSanitizer's documentation suggests, which compiles much faster than -O3.
cmake -S "$ROOT" -B "$ASAN_DIR" -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS_RELEASE="-O1 -DNDEBUG" \
  -DOCTOCLEAR_SANITIZE=ON -DOCTOCLEAR_BUILD_BENCHMARKS=OFF >/dev/null
unit_targets=()  # one per tests/<module>/unit folder (tests/CMakeLists.txt)
for dir in "$ROOT"/tests/*/unit; do
  unit_targets+=(--target "octoclear_$(basename "$(dirname "$dir")")_unit_tests")
done
cmake --build "$ASAN_DIR" -j "${OCTOCLEAR_JOBS:-$(nproc)}" "${unit_targets[@]}"
built=$(date +%s)
if (cd "$ASAN_DIR" && ctest -N) | grep -q "unit_tests_NOT_BUILT"; then
  echo "test.sh: a unit-test executable was not built in $ASAN_DIR (its tests would be skipped)" >&2
  exit 1
fi
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
(cd "$ASAN_DIR" && ctest --output-on-failure -j "$(nproc)" --timeout 900 -L unit)
end=$(date +%s)
echo "test.sh: sanitizer stage: build $((built - start)) s, unit tests $((end - built)) s"
