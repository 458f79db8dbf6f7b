#!/usr/bin/env bash
# Configures and builds the stack into build/ (or $TIAGO_BUILD_DIR).
# Usage: deploy/build.sh [extra cmake -D options]
set -euo pipefail
if [[ "${1:-}" == "--help" || "${1:-}" == "-h" ]]; then
  sed -n '2,3p' "$0" | sed 's/^# \{0,1\}//'
  exit 0
fi
top=$(cd "$(dirname "$0")/.." && pwd)
build=${TIAGO_BUILD_DIR:-$top/build}
jobs=${TIAGO_JOBS:-$(nproc)}
echo "build: configuring $build"
mkdir -p "$build"
cmake -S "$top" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo "$@" > "$build/configure.log" 2>&1 || {
  cat "$build/configure.log" >&2
  echo "build: cmake configure failed (log above)" >&2
  exit 1
}
echo "build: compiling with $jobs jobs (first build takes a few minutes)"
cmake --build "$build" -j "$jobs"
echo "build: done, programs are in $build"
