#!/usr/bin/env bash
# Installs exactly the Debian 12 packages ExoBalance needs (idempotent), then configures and builds.
# Usage: scripts/setup.sh [--no-build]     Env: BUILD_DIR (default build), JOBS (default nproc)
set -euo pipefail
cd "$(dirname "$0")/.."

PACKAGES=(
  cmake g++ make pkg-config                      # toolchain
  qt6-base-dev qt6-charts-dev qt6-serialbus-dev  # Qt 6: Core Gui Widgets PrintSupport Test, Charts, SerialBus
  libqt6opengl6-dev libxkbcommon-dev             # needed by Qt6Charts' CMake package
  libqt6serialbus6-bin                           # canbusutil, an independent CAN peer
  libmujoco-dev libqhull-dev libosmesa6-dev      # physics (its CMake target needs qhull headers), offscreen rendering
  libeigen3-dev libsqlite3-dev zlib1g-dev        # linear algebra, database, PNG compression
  nlohmann-json3-dev                             # JSON: protocols, gait clip, CLI output
  libbenchmark-dev                               # bench/
  xvfb xauth                                     # screenshots of the real window
)

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

[ "${1:-}" = "--no-build" ] && exit 0
BUILD_DIR=${BUILD_DIR:-build}
cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$BUILD_DIR" -j"${JOBS:-$(nproc)}"
