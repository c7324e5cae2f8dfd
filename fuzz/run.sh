#!/usr/bin/env bash
# Builds the SDPA reader's libFuzzer target with clang (ASan + UBSan) and fuzzes it for a
# bounded time. Usage: fuzz/run.sh [SECONDS]   (default 60)
# Everything it writes goes to build/fuzz/: the binary, and work/ with the corpus (seeded from
# small SDPLIB files and fuzz/seeds/, never written back into the repository), the log and any
# crash artifacts. Exits non-zero if the build fails or the fuzzer finds a crash, leak, timeout
# or out-of-memory.
set -euo pipefail
seconds="${1:-60}"
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out="$root/build/fuzz"
work="$out/work"
cxx="${DELAYLMI_FUZZ_CXX:-}"
if [ -z "$cxx" ]; then
  for c in clang++ clang++-14; do
    if command -v "$c" >/dev/null 2>&1; then cxx="$c"; break; fi
  done
fi
if [ -z "$cxx" ]; then
  echo "fuzz/run.sh: clang++ not found (install clang and libclang-rt-14-dev)" >&2
  exit 2
fi

# Only the sources the parser needs.
sources=("$root/sdp/src/sdpa_io.cpp" "$root/sdp/src/sdpa_parser.cpp" "$root/sdp/src/sdpa_names.cpp" "$root/sdp/src/problem.cpp")
[ -f "$root/sdp/src/status.cpp" ] && sources+=("$root/sdp/src/status.cpp")

mkdir -p "$out"
echo "fuzz: building $out/sdpa_fuzzer with $cxx"
"$cxx" -std=c++20 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined \
  -fno-omit-frame-pointer -I"$root/sdp/include" -isystem /usr/include/eigen3 \
  "$root/fuzz/sdpa_fuzzer.cpp" "${sources[@]}" -o "$out/sdpa_fuzzer" -lfmt -lz

rm -rf "$work"
mkdir -p "$work/corpus" "$work/artifacts"
for f in truss1 truss4 hinf1 hinf4 control1 mcp124-1; do
  cp "$root/tests/data/sdplib/$f.dat-s" "$work/corpus/"
done
cp "$root"/fuzz/seeds/*.dat-s "$work/corpus/"
chmod u+w "$work"/corpus/*

echo "fuzz: running for ${seconds}s (log: $work/fuzz.log)"
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1}:abort_on_error=1"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1}:halt_on_error=1"
status=0
(cd "$work" && "$out/sdpa_fuzzer" \
  -max_total_time="$seconds" -rss_limit_mb=2048 -max_len=65536 -timeout=30 \
  -dict="$root/fuzz/sdpa.dict" -artifact_prefix="$work/artifacts/" -print_final_stats=1 \
  "$work/corpus") >"$work/fuzz.log" 2>&1 || status=$?
grep -E '^(#[0-9]+[[:space:]]+DONE|stat::)' "$work/fuzz.log" || tail -n 5 "$work/fuzz.log"
if [ "$status" -ne 0 ]; then
  echo "fuzz: FAILED (exit $status); see $work/fuzz.log and $work/artifacts/" >&2
  grep -E 'ERROR|SUMMARY|sdpa_fuzzer:' "$work/fuzz.log" | head -n 20 >&2 || true
  exit "$status"
fi
echo "fuzz: no crash in ${seconds}s"
