#!/usr/bin/env bash
# Installs every Debian package macsi needs to build, test and run its demo.
# Idempotent: only missing packages are installed, and `apt-get update` runs only then.
# Usage: scripts/install-deps.sh [--dry-run]
set -euo pipefail

packages=(
  # toolchain
  build-essential cmake ninja-build pkg-config git
  # physics and rendering
  libmujoco-dev libqhull-dev libosmesa6-dev libegl-dev libgl-dev
  # vision and geometry
  libopencv-dev libopencv-contrib-dev libeigen3-dev libtinyxml2-dev
  # configuration, CLI, logging, persistence
  libyaml-cpp-dev libcli11-dev nlohmann-json3-dev libspdlog-dev libfmt-dev libsqlite3-dev
  # middleware: Fast DDS (ROS 2's default DDS), its CDR library and tools (`fastdds shm clean`)
  libfastrtps-dev libfastcdr-dev fastdds-tools
  # tests and benchmarks
  libgtest-dev libgmock-dev libbenchmark-dev
  # speech, plots
  espeak-ng python3-matplotlib python3-numpy
  # real data used by tests (skipped when absent)
  visp-images-data opencv-doc
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

echo "install-deps: missing ${missing[*]}"
if [ "${1:-}" = "--dry-run" ]; then exit 0; fi

sudo=""
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null; then sudo=sudo; else
    echo "install-deps: not root and no sudo; install as root: apt-get install ${missing[*]}" >&2
    exit 1
  fi
fi
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -q
$sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
