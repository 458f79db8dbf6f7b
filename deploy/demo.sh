#!/usr/bin/env bash
# The whole mission: the simulator and the six services run as separate
# processes on shared-memory DDS (deploy/compose.sh mission) while tiago_bt
# runs services/bt/trees/three_jars.xml: explore the kitchen, then carry the
# three jars from the worktops to the table. tiago_evaluate judges the end
# from ground truth (result.json); the map is scored against the world
# file; a short real-time run shows the topics with tiago_topic.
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
bt=$build/services/bt/tiago_bt
iou=$build/tests/eval/tiago_map_iou
for p in "$sim" "$topic" "$bt" "$iou"; do
  [[ -x "$p" ]] || { echo "demo: $p is missing: run deploy/build.sh first" >&2; exit 1; }
done
run=$top/runs/demo-$(date +%Y%m%d-%H%M%S)
shm_before=$(ls /dev/shm 2>/dev/null | grep -c '^fastrtps_' || true)
mkdir -p "$run"

echo "== the mission: tiago_bt runs services/bt/trees/three_jars.xml (lockstep, logs in $run)"
set +e
"$top/deploy/compose.sh" mission "$top/services/bt/trees/three_jars.xml" --out "$run"
mission_rc=$?
set -e
# The tree's progress and the collision count, without the log prefixes.
grep -h "bt: t = .*: \(.* of the map is known\|map made\|found\|pick up\|gripped\|released\|gave up\|finished\)\|collision\|touches" \
  "$run/driver.log" "$run/sim.log" | sed -E 's/^(\[[^]]*\] ){3}//'
echo "== the map against the world file (green found, blue missed, red wrong: $run/map_vs_world.png)"
"$iou" --map "$run/map.yaml" --picture "$run/map_vs_world.png" --min-iou 0.9 | tee "$run/map_iou.txt" || echo "demo: the map is below the IoU target of 0.9"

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
echo "   result.json: the mission judged from ground truth (success, jars_placed, times, distance, collisions)"
echo "   map.yaml/.pgm (map_server format) and map_cspace.*: the map the lidar built and its configuration space"
echo "   map_vs_world.png, map_iou.txt: the map scored against the world file"
echo "   top_down_{start,end}.png, head_camera_{start,end}.png: the room from above (path driven green, paths"
echo "   planned blue, where the jars stood orange) and the robot's camera; detections/: the camera at each new track"
echo "   sim.log, mapping.log, planning.log, navigation.log, perception.log, manipulation.log, driver.log"
echo "   (tiago_bt), evaluate.log: one log per process"
echo "   Fast DDS files in /dev/shm before the demo: $shm_before, after: $shm_after"
echo "   Again on the map this run saved (no mapping phase):"
echo "   deploy/compose.sh mission services/bt/trees/three_jars.xml --map $run/map.yaml"
exit "$mission_rc"
