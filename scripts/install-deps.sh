#!/usr/bin/env bash
# Installs exactly the Debian packages octoclear needs that are missing. Idempotent: when
# everything is installed it changes nothing and does not touch the network.
# Works as root; uses sudo otherwise.
# --cluster also installs Slurm and munge (slurm-wlm, munge) for the `cluster` tests and
# scripts/slurm-bench.sh.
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
  liburdfdom-dev libtinyxml-dev
  liborocos-kdl-dev
  libopencv-dev
  libpng-dev
  nlohmann-json3-dev
  libcli11-dev
  libgtest-dev libgmock-dev
  libbenchmark-dev
  # Bags: ROS 1 .bag (rosbag_storage, sensor_msgs, tf2_msgs) and rosbag2 .db3 (SQLite 3).
  librosbag-storage-dev libsensor-msgs-dev libtf2-msgs-dev
  libsqlite3-dev
  ccache
)
for arg in "$@"; do
  case "$arg" in
    --cluster) PACKAGES+=(slurm-wlm munge) ;;
    --fuzz) PACKAGES+=(clang-14 libclang-rt-14-dev) ;;
    *) echo "install-deps: unknown option '$arg' (expected --cluster or --fuzz)" >&2; exit 2 ;;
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
