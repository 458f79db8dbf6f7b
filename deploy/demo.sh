#!/usr/bin/env bash
# What runs today, until the whole mission exists: the mapping phase. The
# simulator, mapping, planning and navigation run as separate processes on
# shared-memory DDS (deploy/compose.sh) while tiago_route drives the robot
# along the exploration route; then the map is scored against the world
# file, and a short real-time run shows the topics with tiago_topic.
# Everything lands in runs/demo-<time>/. Usage: deploy/demo.sh
set -euo pipefail
if [[ "${1:-}" == "--help" || "${1:-}" == "-h" ]]; then
  sed -n '2,7p' "$0" | sed 's/^# \{0,1\}//'
  exit 0
fi
top=$(cd "$(dirname "$0")/.." && pwd)
build=${TIAGO_BUILD_DIR:-$top/build}
export TIAGO_BUILD_DIR=$build
export TIAGO_DOMAIN_ID=${TIAGO_DOMAIN_ID:-42}
sim=$build/simulator/tiago_sim
topic=$build/common/topic/tiago_topic
route=$build/services/navigation/tiago_route
iou=$build/tests/eval/tiago_map_iou
for p in "$sim" "$topic" "$route" "$iou"; do
  [[ -x "$p" ]] || { echo "demo: $p is missing: run deploy/build.sh first" >&2; exit 1; }
done
run=$top/runs/demo-$(date +%Y%m%d-%H%M%S)
shm_before=$(ls /dev/shm 2>/dev/null | grep -c '^fastrtps_' || true)
mkdir -p "$run"

echo "== mapping phase: tiago_route drives deploy/config/exploration.yaml (lockstep, logs in $run)"
"$top/deploy/compose.sh" --run "$run" -- "$route" "$top/deploy/config/exploration.yaml"
# The route's progress and the collision count, without the log prefixes.
grep -h "route: step\|collision" "$run/driver.log" "$run/sim.log" | sed -E 's/^(\[[^]]*\] ){3}//'
echo "== the map against the world file (green found, blue missed, red wrong: $run/map_vs_world.png)"
"$iou" --map "$run/map.yaml" --picture "$run/map_vs_world.png" --min-iou 0.9 | tee "$run/map_iou.txt"

echo "== tiago_sim in real time, inspected with tiago_topic"
"$sim" --mode realtime --duration 30 > "$run/tiago_sim_realtime.log" 2>&1 &
sim_pid=$!
trap 'kill -TERM $sim_pid 2>/dev/null || true; wait $sim_pid 2>/dev/null || true' EXIT INT TERM
sleep 2
kill -0 "$sim_pid" 2>/dev/null || { echo "demo: tiago_sim stopped early:" >&2; cat "$run/tiago_sim_realtime.log" >&2; exit 1; }
echo "-- tiago_topic list"
"$topic" list
echo "-- tiago_topic echo compass --once (heading of the base at the start pose)"
"$topic" echo compass --once
echo "-- tiago_topic hz scan --count 2 (the lidar runs at 10 Hz)"
"$topic" hz scan --count 2
kill -TERM "$sim_pid"; wait "$sim_pid" 2>/dev/null || true
trap - EXIT INT TERM
shm_after=$(ls /dev/shm 2>/dev/null | grep -c '^fastrtps_' || true)
echo "== demo finished. In $run:"
echo "   map.yaml/.pgm (map_server format) and map_cspace.*: the map the lidar built and its configuration space"
echo "   map_vs_world.png, map_iou.txt: the map scored against the world file"
echo "   top_down_{start,end}.png, head_camera_{start,end}.png: the room from above and the robot's camera"
echo "   sim.log, mapping.log, planning.log, navigation.log, driver.log: one log per process"
echo "   Fast DDS files in /dev/shm before the demo: $shm_before, after: $shm_after"
