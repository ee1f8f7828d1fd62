#!/usr/bin/env bash
# Set-up, build and first run on a fresh Debian 12 machine (the README's two commands):
#
#   ./setup.sh run  [ARGS...]   install missing packages, build (Release, Ninja), then
#                               `bubbles run ARGS...` in the current folder (no ARGS: the
#                               default scene into ./out/)
#   ./setup.sh test             install missing packages, build, run the test suite
#                               (ctest -LE slow -j2 --output-on-failure)
#
# Idempotent: packages already installed (dpkg-query) are skipped, and apt-get runs
# only when something is missing; an existing build folder is reused, so a second run
# only rebuilds what changed. Uses sudo for apt-get only when not run as root.
# Environment: BUBBLES_BUILD_DIR (default: build), BUBBLES_JOBS (default: nproc).
set -euo pipefail
CALLER_DIR="$PWD"   # `run` runs from here, so relative scene and -o paths mean what they say
cd "$(dirname "${BASH_SOURCE[0]}")"
REPO_DIR="$PWD"

# Every Debian package the project needs, in one place. Later issues add to this list
# (embree, vulkan, osmesa, ...).
PACKAGES=(
  cmake g++ ninja-build
  libtbb-dev libtomlplusplus-dev libcli11-dev nlohmann-json3-dev libeigen3-dev
  libopenvdb-dev libboost-iostreams-dev libblosc-dev
  libgtest-dev googletest libbenchmark-dev
  gnuplot-nox
  libembree-dev libopenexr-dev libstb-dev
  libosmesa6-dev libopenvdb-tools
  libvulkan-dev glslc mesa-vulkan-drivers
)

BUILD_DIR="${BUBBLES_BUILD_DIR:-build}"
case "$BUILD_DIR" in /*) ;; *) BUILD_DIR="$REPO_DIR/$BUILD_DIR" ;; esac
JOBS="${BUBBLES_JOBS:-$(nproc)}"

install_missing_packages() {
  local missing=() p
  for p in "${PACKAGES[@]}"; do
    if ! dpkg-query -W -f='${Status}\n' "$p" 2>/dev/null | grep -q '^install ok installed$'; then
      missing+=("$p")
    fi
  done
  if [ "${#missing[@]}" -eq 0 ]; then
    echo "setup: all ${#PACKAGES[@]} packages are installed"
    return
  fi
  echo "setup: installing ${missing[*]}"
  local sudo=()
  if [ "$(id -u)" -ne 0 ]; then sudo=(sudo); fi
  "${sudo[@]}" apt-get update
  "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends "${missing[@]}"
}

build() {
  if [ ! -f "$BUILD_DIR/CMakeCache.txt" ]; then
    cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=Release
  fi
  cmake --build "$BUILD_DIR" -j "$JOBS"
}

case "${1:-}" in
  run)
    shift
    install_missing_packages
    build
    cd "$CALLER_DIR"
    exec "$BUILD_DIR/app/bubbles" run "$@"
    ;;
  test)
    install_missing_packages
    build
    ctest --test-dir "$BUILD_DIR" -LE slow -j2 --output-on-failure
    ;;
  *)
    echo "usage: ./setup.sh run [ARGS...] | ./setup.sh test" >&2
    exit 2
    ;;
esac
