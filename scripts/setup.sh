#!/usr/bin/env bash
# Installs the Debian packages delaylmi needs (only the missing ones), then configures and builds.
# Usage: scripts/setup.sh [release|test]   (default: release)
#   release: build/release, CMAKE_BUILD_TYPE=Release
#   test:    build/test, optimised build with AddressSanitizer + UndefinedBehaviorSanitizer, -Werror
set -euo pipefail
mode="${1:-release}"
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

packages=(
  build-essential cmake pkg-config g++ clang libclang-rt-14-dev
  libeigen3-dev libsuitesparse-dev libopenblas-dev libopenblas-pthread-dev liblapack-dev
  coinor-libipopt-dev libnlopt-cxx-dev libgmp-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libcli11-dev nlohmann-json3-dev libtomlplusplus-dev libfmt-dev
  zlib1g-dev gnuplot-nox coinor-csdp sdpa libopenmpi-dev openmpi-bin
)
missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  sudo_cmd=""
  [ "$(id -u)" -ne 0 ] && sudo_cmd="sudo"
  $sudo_cmd apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

jobs="$(nproc 2>/dev/null || echo 2)"
case "$mode" in
  release)
    cmake -S "$root" -B "$root/build/release" -DCMAKE_BUILD_TYPE=Release
    cmake --build "$root/build/release" -j "$jobs"
    ;;
  test)
    cmake -S "$root" -B "$root/build/test" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
      -DDELAYLMI_SANITIZE=ON -DDELAYLMI_WERROR=ON -DDELAYLMI_BUILD_TESTS=ON
    cmake --build "$root/build/test" -j "$jobs"
    ;;
  *) echo "setup.sh: unknown mode '$mode' (expected release or test)" >&2; exit 2 ;;
esac
