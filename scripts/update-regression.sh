#!/usr/bin/env bash
# Regenerates the regression expectations (datasets/regression/<case>.json) from the current
# pipeline: builds octoclear and the regression tests, runs every case of
# datasets/regression/cases.json and writes what it observed. Review the change with
# `git diff datasets/regression` before committing it.
# Cases whose input is absent (the recorded clouds in ../shared) are skipped and keep their file.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD_DIR="${OCTOCLEAR_BUILD_DIR:-$ROOT/build}"
cmake -S "$ROOT" -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$BUILD_DIR" -j "${OCTOCLEAR_JOBS:-2}" --target octoclear octoclear_regression_tests
OCTOCLEAR_UPDATE_REGRESSION=1 OCTOCLEAR_TEST_TMP="$BUILD_DIR/tests/tmp" \
  "$BUILD_DIR/tests/octoclear_regression_tests" --gtest_filter='Cases/*' "$@"
cd "$ROOT"
git --no-pager diff --stat -- datasets/regression || true
