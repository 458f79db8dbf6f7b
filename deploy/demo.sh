#!/usr/bin/env bash
# What runs today, until the mission exists: the simulator in its own
# process publishing the robot's sensors over shared-memory DDS, inspected
# with tiago_topic, then the DDS latency benchmark. Stops everything and
# leaves nothing in /dev/shm. Logs go to runs/demo-<time>/.
# Usage: deploy/demo.sh
set -euo pipefail
if [[ "${1:-}" == "--help" || "${1:-}" == "-h" ]]; then
  sed -n '2,6p' "$0" | sed 's/^# \{0,1\}//'
  exit 0
fi
top=$(cd "$(dirname "$0")/.." && pwd)
build=${TIAGO_BUILD_DIR:-$top/build}
export TIAGO_DOMAIN_ID=${TIAGO_DOMAIN_ID:-42}
sim=$build/simulator/tiago_sim
topic=$build/common/topic/tiago_topic
bench=$build/tests/bench/bench_dds
for p in "$sim" "$topic" "$bench"; do
  [[ -x "$p" ]] || { echo "demo: $p is missing: run deploy/build.sh first" >&2; exit 1; }
done
run=$top/runs/demo-$(date +%Y%m%d-%H%M%S)
shm_before=$(ls /dev/shm 2>/dev/null | grep -c '^fastrtps_' || true)
mkdir -p "$run"

sim_pid=
stop() {
  if [[ -n "$sim_pid" ]]; then
    kill -TERM "$sim_pid" 2>/dev/null || true
    wait "$sim_pid" 2>/dev/null || true
    sim_pid=
  fi
}
trap stop EXIT INT TERM

echo "== demo: tiago_sim in real time on DDS domain $TIAGO_DOMAIN_ID (log: $run/tiago_sim.log)"
"$sim" --mode realtime --snapshots "$run" > "$run/tiago_sim.log" 2>&1 &
sim_pid=$!
sleep 2
if ! kill -0 "$sim_pid" 2>/dev/null; then
  echo "demo: tiago_sim stopped early:" >&2
  cat "$run/tiago_sim.log" >&2
  exit 1
fi
echo "== tiago_topic list"
"$topic" list
echo "== tiago_topic echo compass --once (heading of the base at the start pose)"
"$topic" echo compass --once
echo "== tiago_topic echo scan --once (667 lidar beams, summarised)"
"$topic" echo scan --once --max-items 6
echo "== tiago_topic hz scan --count 2 (the lidar runs at 10 Hz)"
"$topic" hz scan --count 2
stop
trap - EXIT INT TERM
tail -n 1 "$run/tiago_sim.log"
echo "== bench_dds (round-trip latency between two processes)"
"$bench" | tee "$run/bench_dds.txt"
shm_after=$(ls /dev/shm 2>/dev/null | grep -c '^fastrtps_' || true)
echo "== demo finished: logs, figures and pictures (top_down_start.png, head_camera_start.png, ..._end.png) in $run"
echo "   Fast DDS files in /dev/shm before the demo: $shm_before, after: $shm_after"
