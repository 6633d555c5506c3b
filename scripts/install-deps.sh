#!/usr/bin/env bash
# Installs exactly the Debian packages octoclear needs that are missing. Idempotent: when
# everything is installed it changes nothing and does not touch the network.
# Works as root; uses sudo otherwise.
# Options: --fuzz also installs what scripts/fuzz.sh needs (clang 14 and its sanitizer and
# libFuzzer runtimes); not part of the default set.
set -euo pipefail

PACKAGES=(
  build-essential cmake pkg-config
  libeigen3-dev
  libpcl-dev
  liboctomap-dev
  libfcl-dev
  libompl-dev
  liburdfdom-dev
  liborocos-kdl-dev
  libopencv-dev
  nlohmann-json3-dev
  libcli11-dev
  libgtest-dev libgmock-dev
  libbenchmark-dev
  ccache
)
for arg in "$@"; do
  case "$arg" in
    --fuzz) PACKAGES+=(clang-14 libclang-rt-14-dev) ;;
    *) echo "install-deps: unknown option '$arg' (expected --fuzz)" >&2; exit 2 ;;
  esac
done

missing=()
for pkg in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$pkg")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null 2>&1; then
    SUDO="sudo"
  else
    echo "install-deps: not root and no sudo; install these as root: ${missing[*]}" >&2
    exit 1
  fi
fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
