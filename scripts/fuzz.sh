#!/usr/bin/env bash
# Builds the libFuzzer targets of tests/fuzz (clang, -fsanitize=fuzzer,address,undefined) in
# build-fuzz/ and runs each for SECONDS_PER_TARGET (default 60) on its seed corpus, with its
# dictionary when there is one. Needs `scripts/install-deps.sh --fuzz` (clang-14, libclang-rt).
# Prints per target: executions per second, coverage (cov: edges, ft: features), corpus size,
# and whether anything was found. New corpus entries go to build-fuzz/corpus/ (not committed);
# crashes, leaks and timeouts to build-fuzz/artifacts/. Exits non-zero when any target found one.
# Usage: scripts/fuzz.sh [SECONDS_PER_TARGET] [TARGET...]
set -uo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
SECONDS_PER_TARGET="${1:-60}"
shift || true
BUILD="${OCTOCLEAR_FUZZ_BUILD_DIR:-$ROOT/build-fuzz}"
CXX_FUZZ="${OCTOCLEAR_FUZZ_CXX:-clang++-14}"
ALL=(fuzz_pcd fuzz_ply fuzz_scene fuzz_perception_config fuzz_robot_config fuzz_pddl fuzz_plan)
TARGETS=("$@")
[ ${#TARGETS[@]} -eq 0 ] && TARGETS=("${ALL[@]}")
command -v "$CXX_FUZZ" >/dev/null || { echo "fuzz.sh: $CXX_FUZZ not found; run scripts/install-deps.sh --fuzz" >&2; exit 2; }
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
cmake -S "$ROOT/tests/fuzz" -B "$BUILD" -DCMAKE_CXX_COMPILER="$CXX_FUZZ" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  "${launcher[@]}" >/dev/null || exit 2
cmake --build "$BUILD" -j "${OCTOCLEAR_JOBS:-2}" --target "${TARGETS[@]}" || exit 2

found=0
printf '%-24s %10s %8s %8s %8s  %s\n' target exec/s cov ft corpus result
for t in "${TARGETS[@]}"; do
  name="${t#fuzz_}"
  seeds="$ROOT/tests/fuzz/corpus/$name"
  work="$BUILD/corpus/$name"
  art="$BUILD/artifacts/$name/$(date +%Y%m%d-%H%M%S)/"
  mkdir -p "$work" "$art"
  dict=()
  [ -f "$ROOT/tests/fuzz/$name.dict" ] && dict=(-dict="$ROOT/tests/fuzz/$name.dict")
  log="$BUILD/$t.log"
  # -rss_limit_mb: a reader must not need more than 2 GB for a 64 KB input; -timeout: 5 s.
  ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    "$BUILD/$t" "$work" "$seeds" "${dict[@]}" -max_total_time="$SECONDS_PER_TARGET" -max_len=65536 \
    -timeout=5 -rss_limit_mb=2048 -artifact_prefix="$art" -print_final_stats=1 >"$log" 2>&1
  rc=$?
  last=$(grep -E '^#[0-9]+' "$log" | tail -1)
  cov=$(sed -n 's/.*cov: \([0-9]*\).*/\1/p' <<<"$last")
  ft=$(sed -n 's/.*ft: \([0-9]*\).*/\1/p' <<<"$last")
  corp=$(sed -n 's/.*corp: \([0-9]*\/[0-9a-zA-Z]*\).*/\1/p' <<<"$last")
  eps=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log")
  result=ok
  if [ $rc -ne 0 ] || ls "$art" | grep -q .; then
    result="FOUND: $(ls "$art" | head -3 | tr '\n' ' ') (see $log)"
    found=1
  fi
  printf '%-24s %10s %8s %8s %8s  %s\n' "$t" "${eps:-?}" "${cov:-?}" "${ft:-?}" "${corp:-?}" "$result"
done
exit $found
