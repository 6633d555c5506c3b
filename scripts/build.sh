#!/usr/bin/env bash
# Configures (Release) and builds octoclear into build/ (or $OCTOCLEAR_BUILD_DIR).
# Extra arguments go to cmake's configure step, e.g. -DOCTOCLEAR_SANITIZE=ON.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD_DIR="${OCTOCLEAR_BUILD_DIR:-$ROOT/build}"
JOBS="${OCTOCLEAR_JOBS:-$(nproc)}"
cmake -S "$ROOT" -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
cmake --build "$BUILD_DIR" -j "$JOBS"
