#!/usr/bin/env bash
# Quick start, command 1: installs what is missing, builds, and runs the main job on the
# embedded default scene (a generated `paper` scene), writing into out/demo/.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD_DIR="${OCTOCLEAR_BUILD_DIR:-$ROOT/build}"
"$ROOT/scripts/install-deps.sh"
"$ROOT/scripts/build.sh"
cd "$ROOT"
exec "$BUILD_DIR/apps/octoclear" run --out out/demo --overwrite "$@"
