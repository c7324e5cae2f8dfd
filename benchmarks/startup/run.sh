#!/usr/bin/env bash
# Start-up phases of a command (fork/exec/ld.so, static initialisation, main, exit), medians
# over N launches. Compiles the two small C helpers next to it into a temporary directory.
# Usage: bash benchmarks/startup/run.sh N COMMAND [ARGS...]
#   e.g. bash benchmarks/startup/run.sh 50 build/release/cli/delaylmi-nlp sdp solve \
#          tests/data/sdplib/truss1.dat-s --quiet
# Only for dynamically linked programs (the time stamps come from a preloaded library): the
# release `delaylmi` is static, measure it with `perf stat`; delaylmi-nlp is its dynamic twin.
set -euo pipefail
if [ $# -lt 2 ]; then
  echo "usage: $0 N COMMAND [ARGS...]" >&2
  exit 2
fi
program="$(command -v "$2" || true)"
if [ -n "$program" ] && ! ldd "$program" > /dev/null 2>&1; then
  echo "$0: $2 is not a dynamically linked program (nothing can be preloaded into it);" \
    "use perf stat -r N -e page-faults,task-clock instead" >&2
  exit 2
fi
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cc -O2 -shared -fPIC -o "$work/stamps.so" "$here/stamps.c" -ldl
cc -O2 -o "$work/phases" "$here/phases.c"
n="$1"
shift
"$work/phases" "$n" "$work/stamps.so" "$@"
