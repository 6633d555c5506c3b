#!/usr/bin/env bash
# Builds the libFuzzer targets of tests/fuzz (clang, -fsanitize=fuzzer,address,undefined) in
# build-fuzz/ and runs each for SECONDS_PER_TARGET (default 60) on its seed corpus, with its
# dictionary when there is one. Needs `scripts/install-deps.sh --fuzz` (clang-14, libclang-rt).
# Prints per target: the CPU seconds (user + system) the fuzzer used, the executions, the
# executions per second (libFuzzer's, per second of wall time, and per CPU second), coverage
# (cov: edges, ft: features), corpus size, and whether anything was found. New corpus entries go
# to build-fuzz/corpus/ (not committed); crashes, leaks and timeouts to build-fuzz/artifacts/.
# Exits non-zero when any target found one.
# Usage: scripts/fuzz.sh [SECONDS_PER_TARGET] [TARGET...]
# Environment:
#   OCTOCLEAR_FUZZ_BUDGET=cpu   SECONDS_PER_TARGET are CPU seconds of the fuzzer, not wall
#                               seconds (on a shared or niced machine a wall second is less CPU);
#                               the fuzzer is asked to stop (SIGUSR1) once it has used them.
#   OCTOCLEAR_FUZZ_PARALLEL=N   runs N targets at a time (default 1).
set -uo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
SECONDS_PER_TARGET="${1:-60}"
shift || true
BUILD="${OCTOCLEAR_FUZZ_BUILD_DIR:-$ROOT/build-fuzz}"
CXX_FUZZ="${OCTOCLEAR_FUZZ_CXX:-clang++-14}"
BUDGET="${OCTOCLEAR_FUZZ_BUDGET:-wall}"
PARALLEL="${OCTOCLEAR_FUZZ_PARALLEL:-1}"
ALL=(fuzz_pcd fuzz_ply fuzz_scene fuzz_perception_config fuzz_robot_config fuzz_pddl fuzz_plan)
TARGETS=("$@")
[ ${#TARGETS[@]} -eq 0 ] && TARGETS=("${ALL[@]}")
case "$BUDGET" in wall|cpu) ;; *) echo "fuzz.sh: OCTOCLEAR_FUZZ_BUDGET must be wall or cpu" >&2; exit 2 ;; esac
command -v "$CXX_FUZZ" >/dev/null || { echo "fuzz.sh: $CXX_FUZZ not found; run scripts/install-deps.sh --fuzz" >&2; exit 2; }
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
cmake -S "$ROOT/tests/fuzz" -B "$BUILD" -DCMAKE_CXX_COMPILER="$CXX_FUZZ" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  "${launcher[@]}" >/dev/null || exit 2
cmake --build "$BUILD" -j "${OCTOCLEAR_JOBS:-2}" --target "${TARGETS[@]}" || exit 2

# CPU seconds (user + system, all threads) of a running process, from /proc/PID/stat.
cpu_seconds() {
  local f
  f=$(cut -d')' -f2- "/proc/$1/stat" 2>/dev/null) || return 1
  awk -v tck="$(getconf CLK_TCK)" '{ printf "%d", ($12 + $13) / tck }' <<<"$f"
}

# Runs one target; writes its result line to $BUILD/$t.result and returns 1 when it found one.
run_target() {
  local t="$1" name="${1#fuzz_}"
  local seeds="$ROOT/tests/fuzz/corpus/$name" work="$BUILD/corpus/$name"
  local art="$BUILD/artifacts/$name/$(date +%Y%m%d-%H%M%S)/" log="$BUILD/$t.log"
  mkdir -p "$work" "$art"
  local dict=()
  [ -f "$ROOT/tests/fuzz/$name.dict" ] && dict=(-dict="$ROOT/tests/fuzz/$name.dict")
  local limit=(-max_total_time="$SECONDS_PER_TARGET")
  [ "$BUDGET" = cpu ] && limit=()
  # -rss_limit_mb: a reader must not need more than 2 GB for a 64 KB input; -timeout: 5 s.
  ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    "$BUILD/$t" "$work" "$seeds" "${dict[@]}" "${limit[@]}" -max_len=65536 \
    -timeout=5 -rss_limit_mb=2048 -artifact_prefix="$art" -print_final_stats=1 >"$log" 2>&1 &
  local pid=$! cpu=0 c
  while kill -0 "$pid" 2>/dev/null; do
    c=$(cpu_seconds "$pid") && cpu=$c
    if [ "$BUDGET" = cpu ] && [ "$cpu" -ge "$SECONDS_PER_TARGET" ]; then
      kill -USR1 "$pid" 2>/dev/null
      break
    fi
    sleep 2
  done
  wait "$pid"
  local rc=$?
  local last cov ft corp eps runs per_cpu result=ok
  last=$(grep -E '^#[0-9]+' "$log" | tail -1)
  cov=$(sed -n 's/.*cov: \([0-9]*\).*/\1/p' <<<"$last")
  ft=$(sed -n 's/.*ft: \([0-9]*\).*/\1/p' <<<"$last")
  corp=$(sed -n 's/.*corp: \([0-9]*\/[0-9a-zA-Z]*\).*/\1/p' <<<"$last")
  eps=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log")
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log")
  per_cpu=?
  [ -n "$runs" ] && [ "$cpu" -gt 0 ] && per_cpu=$((runs / cpu))
  if [ $rc -ne 0 ] || ls "$art" | grep -q .; then
    result="FOUND: $(ls "$art" | head -3 | tr '\n' ' ') (see $log)"
  fi
  printf '%-24s %7s %10s %8s %9s %6s %6s %10s  %s\n' "$t" "$cpu" "${runs:-?}" "${eps:-?}" "$per_cpu" \
    "${cov:-?}" "${ft:-?}" "${corp:-?}" "$result" >"$BUILD/$t.result"
  [ "$result" = ok ]
}

found=0
running=0
for t in "${TARGETS[@]}"; do
  if [ "$running" -ge "$PARALLEL" ]; then
    wait -n || found=1
    running=$((running - 1))
  fi
  run_target "$t" &
  running=$((running + 1))
done
while [ "$running" -gt 0 ]; do
  wait -n || found=1
  running=$((running - 1))
done
printf '%-24s %7s %10s %8s %9s %6s %6s %10s  %s\n' target cpu_s execs exec/s exec/cpu_s cov ft corpus result
for t in "${TARGETS[@]}"; do cat "$BUILD/$t.result"; done
exit $found
