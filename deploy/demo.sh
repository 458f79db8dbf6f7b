#!/usr/bin/env bash
# The DDS layer at work, until the mission exists: two services in their own
# processes over shared memory, inspected with tiago_topic, a request
# round trip, and the latency benchmark. Leaves nothing running and nothing
# in /dev/shm.
# Usage: deploy/demo.sh
set -euo pipefail
if [[ "${1:-}" == "--help" || "${1:-}" == "-h" ]]; then
  sed -n '2,6p' "$0" | sed 's/^# \{0,1\}//'
  exit 0
fi
top=$(cd "$(dirname "$0")/.." && pwd)
build=${TIAGO_BUILD_DIR:-$top/build}
export TIAGO_DOMAIN_ID=${TIAGO_DOMAIN_ID:-42}
export TIAGO_LOG_LEVEL=${TIAGO_LOG_LEVEL:-warn}
peer=$build/tests/tiago_dds_peer
topic=$build/common/topic/tiago_topic
for p in "$peer" "$topic" "$build/tests/bench/bench_dds"; do
  [[ -x "$p" ]] || { echo "demo: $p is missing: run deploy/build.sh first" >&2; exit 1; }
done

pids=()
stop() {
  for pid in "${pids[@]}"; do kill -TERM "$pid" 2>/dev/null || true; done
  for pid in "${pids[@]}"; do wait "$pid" 2>/dev/null || true; done
}
trap stop EXIT

echo "== demo: domain $TIAGO_DOMAIN_ID, shared-memory transport"
"$peer" latched-map > /dev/null & pids+=($!)
"$peer" heartbeat & pids+=($!)
"$peer" plan-server & pids+=($!)
sleep 1
echo "== tiago_topic list"
"$topic" list
echo "== tiago_topic echo map --once (a latched map, received by a late joiner)"
"$topic" echo map --once
echo "== tiago_topic hz test/heartbeat --count 2"
"$topic" hz test/heartbeat --count 2
stop
pids=()
trap - EXIT
echo "== bench_dds (round-trip latency between two processes)"
"$build/tests/bench/bench_dds"
left=$(ls /dev/shm 2>/dev/null | grep -c '^fastrtps_' || true)
echo "== demo finished; Fast DDS segments left in /dev/shm: $left"
