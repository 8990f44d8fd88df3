#!/usr/bin/env bash
# Installs every Debian 12 package the project needs (idempotent) and configures + builds
# the project into ./build (or $ECE_BUILD_DIR). Run as root (or with sudo).
#   deploy/setup.sh            install packages, configure, build
#   ECE_SKIP_APT=1 deploy/setup.sh   build only
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${ECE_BUILD_DIR:-$here/build}

packages=(
  build-essential cmake ninja-build pkg-config ccache git
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools default-jre-headless
  cyclonedds-dev cyclonedds-tools
  libeigen3-dev libfcl-dev liburdfdom-dev libassimp-dev libpcl-dev libopencv-dev
  libprotobuf-dev protobuf-compiler libyaml-cpp-dev libcli11-dev libspdlog-dev nlohmann-json3-dev
  libtinyxml2-dev libgtest-dev libgmock-dev libbenchmark-dev
  libompl-dev libboost-filesystem-dev libboost-system-dev libboost-serialization-dev
  libzstd-dev liblz4-dev zlib1g-dev iproute2 procps
  python3-matplotlib
)

if [ "${ECE_SKIP_APT:-0}" != 1 ]; then
  missing=()
  for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if [ ${#missing[@]} -gt 0 ]; then
    echo "setup: installing ${#missing[@]} package(s): ${missing[*]}"
    sudo_cmd=""
    [ "$(id -u)" -eq 0 ] || sudo_cmd="sudo"
    $sudo_cmd apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y --no-install-recommends "${missing[@]}"
  else
    echo "setup: all ${#packages[@]} packages present"
  fi
fi

werror=OFF
[ "${CI:-}" = "true" ] && werror=ON
cmake -S "$here" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=${ECE_BUILD_TYPE:-RelWithDebInfo} -DECE_WERROR=$werror ${ECE_CMAKE_ARGS:-}
# 2 jobs: the CI machine has 2 cores and PCL translation units need ~1.5 GB each.
cmake --build "$build" -j "${ECE_JOBS:-$(nproc)}"
