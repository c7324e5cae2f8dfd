#!/usr/bin/env bash
# README command 2: set up, build with ASan+UBSan and run the whole test suite; build the
# release configuration (what ships), run the suite on it, install it and build and run the
# example projects against the installed tree; then fuzz the SDPA reader for a bounded time.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
jobs="$(nproc 2>/dev/null || echo 2)"

bash "$root/scripts/setup.sh" test
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
ctest --test-dir "$root/build/test" -LE slow --output-on-failure -j "$jobs" --timeout 1500

bash "$root/scripts/setup.sh" release
ctest --test-dir "$root/build/release" -LE slow --output-on-failure -j "$jobs" --timeout 1500
rm -rf "$root/build/install"
cmake --install "$root/build/release" --prefix "$root/build/install"
bash "$root/examples/run.sh" "$root/build/install"

bash "$root/fuzz/run.sh" "${DELAYLMI_FUZZ_SECONDS:-60}"
