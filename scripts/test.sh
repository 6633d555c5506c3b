#!/usr/bin/env bash
# Quick start, command 2: installs what is missing, builds, runs the whole test suite with
# ctest and prints its summary. Exits non-zero on any failure.
# Extra arguments go to ctest, e.g. `scripts/test.sh -L unit`.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD_DIR="${OCTOCLEAR_BUILD_DIR:-$ROOT/build}"
"$ROOT/scripts/install-deps.sh"
"$ROOT/scripts/build.sh"
cd "$BUILD_DIR"
if ! command -v slurmctld >/dev/null 2>&1 || ! command -v munged >/dev/null 2>&1; then
  echo "test.sh: Slurm and munge are not installed: the cluster test (label cluster) is skipped;" \
       "scripts/install-deps.sh --cluster installs them"
fi
ctest --output-on-failure -j "$(nproc)" --timeout 900 "$@"
