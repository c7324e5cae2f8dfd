#!/usr/bin/env bash
# Configures, builds and runs the example projects against an installed delaylmi, as a user's
# project would find it: find_package(delaylmi) with CMAKE_PREFIX_PATH set to the install prefix.
# Usage: examples/run.sh PREFIX [BUILD_DIR]   (BUILD_DIR default: build/examples)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
prefix="$(cd "${1:?usage: examples/run.sh PREFIX [BUILD_DIR]}" && pwd)"
out="${2:-$root/build/examples}"
jobs="$(nproc 2>/dev/null || echo 2)"
for name in hinf_norm solve_sdpa; do
  cmake -S "$root/examples/$name" -B "$out/$name" -DCMAKE_BUILD_TYPE=Release \
    -DCMAKE_PREFIX_PATH="$prefix"
  cmake --build "$out/$name" -j "$jobs"
done
"$out/hinf_norm/hinf_norm" 0.1
# SDPLIB control1 (tests/data/sdplib/optimal.tsv: 17.78463).
"$out/solve_sdpa/solve_sdpa" "$root/tests/data/sdplib/control1.dat-s" 17.78463
echo "examples: built against $prefix and run"
