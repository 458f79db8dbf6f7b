#!/usr/bin/env bash
# Runs the whole test suite (unit, integration, end to end) of a build.
# Usage: deploy/test.sh [extra ctest options, e.g. -L unit]
set -euo pipefail
if [[ "${1:-}" == "--help" || "${1:-}" == "-h" ]]; then
  sed -n '2,3p' "$0" | sed 's/^# \{0,1\}//'
  exit 0
fi
top=$(cd "$(dirname "$0")/.." && pwd)
build=${TIAGO_BUILD_DIR:-$top/build}
[[ -d "$build" ]] || { echo "test: no build in $build: run deploy/build.sh first" >&2; exit 1; }
# Tests pick their DDS domains from this base, so that two checkouts
# testing on one machine never see each other.
export TIAGO_TEST_DOMAIN_BASE=${TIAGO_TEST_DOMAIN_BASE:-100}
export SKIP_DEFAULT_XML_FILE=1
cd "$build"
ctest --output-on-failure --no-tests=error -j "${TIAGO_JOBS:-$(nproc)}" "$@"
