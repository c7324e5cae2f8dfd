#!/usr/bin/env bash
# Start-up phases of a command (fork/exec/ld.so, static initialisation, main, exit), medians
# over N launches. Compiles the two small C helpers next to it into a temporary directory.
# Usage: bash benchmarks/startup/run.sh N COMMAND [ARGS...]
#   e.g. bash benchmarks/startup/run.sh 50 build/release/cli/delaylmi sdp solve \
#          tests/data/sdplib/truss1.dat-s --quiet
set -euo pipefail
if [ $# -lt 2 ]; then
  echo "usage: $0 N COMMAND [ARGS...]" >&2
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
