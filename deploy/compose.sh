#!/usr/bin/env bash
# Starts the stack's services, each in its own process with its log in a
# run folder, runs a driver command against them, watches them all and
# stops them all (also on Ctrl-C). A service that dies stops the run.
# Usage: deploy/compose.sh [--run DIR] [--services "sim mapping planning navigation"]
#                          [--timeout S] [--sim-args "ARGS"] -- DRIVER [ARGS...]
# The driver is a lockstep participant too (tiago_route, say). Exit code: the driver's, or 1.
#        deploy/compose.sh mission TREE [--out DIR] [--world FILE] [--map MAP.yaml] [--timeout S]
#        deploy/compose.sh up [--run DIR] [--services "..."] [--sim-args "ARGS"] [--map MAP.yaml]
#        deploy/compose.sh down [--run DIR]
# `mission` runs all six services, tiago_bt on TREE and the judge (tiago_evaluate):
# DIR/result.json says how it went; exit 0 only if every jar was placed.
# --map starts the mapping service from a saved map (a run's map.yaml): the trees then skip mapping.
# `up` starts the services (default: all six, the simulator in real time)
# and returns, for working by hand; `down` stops them (the last `up`'s by default).
set -euo pipefail
usage() { sed -n '2,15p' "$0" | sed 's/^# \{0,1\}//'; }
top=$(cd "$(dirname "$0")/.." && pwd)
build=${TIAGO_BUILD_DIR:-$top/build}
run=$top/runs/compose-$(date +%Y%m%d-%H%M%S)
services="sim mapping planning navigation"
timeout=600
sim_args=""
command=run
run_given=
case "${1:-}" in up|down|mission) command=$1; shift ;; esac
world=""
map=""
if [[ $command == mission ]]; then
  [[ $# -gt 0 && "$1" != -* ]] || { echo "compose: mission needs a tree file (services/bt/trees/three_jars.xml)" >&2; exit 2; }
  tree=$(readlink -f "$1"); shift
  [[ -f "$tree" ]] || { echo "compose: no tree file $tree" >&2; exit 2; }
  services="sim mapping planning navigation perception manipulation"
  run=$top/runs/mission-$(date +%Y%m%d-%H%M%S)
fi
if [[ $command == up ]]; then
  services="sim mapping planning navigation perception manipulation"
  sim_args="--mode realtime"
fi
while [[ $# -gt 0 ]]; do
  case "$1" in
    -h|--help) usage; exit 0 ;;
    --run|--out) run=$2; run_given=1; shift 2 ;;
    --world) world=$(readlink -f "$2"); sim_args="$sim_args --world $world"; shift 2 ;;
    --map) map=$(readlink -f "$2"); [[ -f "$map" ]] || { echo "compose: no map file $2" >&2; exit 2; }; shift 2 ;;
    --services) services=$2; shift 2 ;;
    --timeout) timeout=$2; shift 2 ;;
    --sim-args) sim_args=$2; shift 2 ;;
    --) shift; break ;;
    *) echo "compose: unknown option $1" >&2; usage >&2; exit 2 ;;
  esac
done
export TIAGO_DOMAIN_ID=${TIAGO_DOMAIN_ID:-42}
current=$top/runs/compose-current  # the last `up`'s run folder

if [[ $command == down ]]; then
  [[ -n "$run_given" ]] || run=$(readlink -f "$current" 2>/dev/null || true)
  [[ -n "$run" && -f "$run/pids" ]] || { echo "compose: nothing to stop (no $current/pids; give --run DIR)" >&2; exit 1; }
  # The reverse order of starting: the simulator last.
  tac "$run/pids" | while read -r name p; do
    if kill -0 "$p" 2>/dev/null; then
      kill -INT "$p" 2>/dev/null || true
      for _ in $(seq 50); do kill -0 "$p" 2>/dev/null || break; sleep 0.1; done
      kill -0 "$p" 2>/dev/null && { echo "compose: $name did not stop in 5 s: killed" >&2; kill -KILL "$p" 2>/dev/null || true; }
      echo "compose: stopped $name (pid $p)"
    fi
  done
  rm -f "$run/pids"
  [[ "$(readlink -f "$current" 2>/dev/null)" == "$run" ]] && rm -f "$current"
  exit 0
fi
if [[ $command == mission ]]; then
  set -- "$build/services/bt/tiago_bt" "$tree"
  [[ -x "$1" ]] || { echo "compose: $1 is missing: run deploy/build.sh first" >&2; exit 1; }
fi
[[ $command == up || $# -gt 0 ]] || { echo "compose: no driver command after --" >&2; usage >&2; exit 2; }
mkdir -p "$run"

exe() {
  case "$1" in
    sim) echo "$build/simulator/tiago_sim" ;;
    mapping) echo "$build/services/mapping/tiago_mapping" ;;
    planning) echo "$build/services/planning/tiago_planning" ;;
    navigation) echo "$build/services/navigation/tiago_navigation" ;;
    perception) echo "$build/services/perception/tiago_perception" ;;
    manipulation) echo "$build/services/manipulation/tiago_manipulation" ;;
  esac
}
participants=1  # the driver
for s in $services; do
  case "$s" in sim|mapping|planning|navigation|perception|manipulation) ;;
    *) echo "compose: unknown service '$s' (sim, mapping, planning, navigation, perception, manipulation)" >&2; exit 2 ;; esac
  [[ -x "$(exe "$s")" ]] || { echo "compose: $(exe "$s") is missing: run deploy/build.sh first" >&2; exit 1; }
  [[ "$s" == sim ]] || participants=$((participants + 1))
done

if [[ $command == up ]]; then
  [[ -f "$current/pids" ]] && { echo "compose: services of $(readlink -f "$current") are up: deploy/compose.sh down first" >&2; exit 1; }
  : > "$run/pids"
  mkdir -p "$(dirname "$current")"
  ln -sfn "$run" "$current"
  for s in $services; do
    args=()
    # shellcheck disable=SC2206
    [[ "$s" == sim && -n "$sim_args" ]] && args=($sim_args)
    [[ "$s" == mapping ]] && args=(--save "$run/map.yaml" ${map:+--load "$map"})
    setsid "$(exe "$s")" "${args[@]}" > "$run/$s.log" 2>&1 < /dev/null &
    echo "$s $!" >> "$run/pids"
    echo "compose: started $s (pid $!, log $run/$s.log)"
  done
  echo "compose: up on domain $TIAGO_DOMAIN_ID; inspect with build/common/topic/tiago_topic list; stop with deploy/compose.sh down"
  exit 0
fi

declare -A pid=()
order=()
# A service that has ended and been waited for: nothing left to stop.
forget() {
  local rest=() o
  for o in "${order[@]}"; do [[ "$o" == "$1" ]] || rest+=("$o"); done
  order=("${rest[@]}")
}
# One SIGINT, 5 s to stop, then SIGKILL; says so unless it stopped cleanly.
stop_one() {
  local name=$1 p=$2 code=0
  if kill -0 "$p" 2>/dev/null; then
    kill -INT "$p" 2>/dev/null || true
    for _ in $(seq 50); do kill -0 "$p" 2>/dev/null || break; sleep 0.1; done
    kill -0 "$p" 2>/dev/null && { echo "compose: $name did not stop in 5 s: killed" >&2; kill -KILL "$p" 2>/dev/null || true; }
  fi
  wait "$p" 2>/dev/null || code=$?
  # The driver may fail when stopped early; a service must stop cleanly.
  [[ $code -eq 0 || $name == driver ]] || echo "compose: $name ended with code $code while stopping (log $run/$name.log)" >&2
}
stop_all() {
  # The driver first, then the services in the reverse order of starting:
  # the simulator last, so that the others still see the clock as they go.
  [[ -n "${driver_pid:-}" ]] && stop_one driver "$driver_pid"
  driver_pid=
  for ((i = ${#order[@]} - 1; i >= 0; i--)); do stop_one "${order[$i]}" "${pid[${order[$i]}]}"; done
  order=()
  # The judge last: it writes the result once the simulator has stopped.
  if [[ -n "${judge_pid:-}" ]]; then
    kill -INT "$judge_pid" 2>/dev/null || true
    set +e; wait "$judge_pid"; judge_rc=$?; set -e
    judge_pid=
  fi
}
# Every process below runs in a session of its own (setsid), so that a
# Ctrl-C in the terminal reaches this script alone, which stops them in
# order: each gets one SIGINT (a second one makes a service quit at once).
interrupted=
trap 'interrupted=1' INT TERM
trap 'stop_all' EXIT

judge_rc=
if [[ $command == mission ]]; then
  judge=$build/tests/eval/tiago_evaluate
  [[ -x "$judge" ]] || { echo "compose: $judge is missing: run deploy/build.sh first" >&2; exit 1; }
  setsid "$judge" --out "$run/result.json" ${world:+--world "$world"} > "$run/evaluate.log" 2>&1 < /dev/null &
  judge_pid=$!
  echo "compose: started the judge tiago_evaluate (pid $judge_pid, log $run/evaluate.log)"
fi
for s in $services; do
  args=()
  case "$s" in
    sim) args=(--wait-for "$participants" --stop-on-leave --snapshots "$run")
         # shellcheck disable=SC2206
         [[ -n "$sim_args" ]] && args+=($sim_args) ;;
    mapping) args=(--save "$run/map.yaml" ${map:+--load "$map"}) ;;
    perception) args=(--snapshots "$run/detections") ;;
  esac
  setsid "$(exe "$s")" "${args[@]}" > "$run/$s.log" 2>&1 < /dev/null &
  pid[$s]=$!
  order+=("$s")
  echo "compose: started $s (pid ${pid[$s]}, log $run/$s.log)"
done

setsid "$@" > "$run/driver.log" 2>&1 < /dev/null &
driver_pid=$!
echo "compose: driver '$*' (pid $driver_pid, log $run/driver.log); $participants lockstep participants, domain $TIAGO_DOMAIN_ID"
start=$SECONDS
rc=
while true; do
  if [[ -n "$interrupted" ]]; then
    echo "compose: interrupted: stopping everything" >&2
    stop_all
    echo "compose: stopped; logs in $run" >&2
    exit 130
  fi
  if ! kill -0 "$driver_pid" 2>/dev/null; then
    set +e; wait "$driver_pid"; rc=$?; set -e
    driver_pid=
    break
  fi
  # The services before the simulator: one that dies makes the simulator
  # stop too, and the report must name the first.
  for ((i = ${#order[@]} - 1; i >= 0; i--)); do
    s=${order[$i]}
    if ! kill -0 "${pid[$s]}" 2>/dev/null; then
      set +e; wait "${pid[$s]}"; src=$?; set -e
      if [[ "$s" == sim && $src -eq 0 ]]; then
        # The simulator stops by itself once the driver leaves; the driver
        # may take a moment more to exit.
        for _ in $(seq 100); do kill -0 "$driver_pid" 2>/dev/null || break; sleep 0.1; done
        if ! kill -0 "$driver_pid" 2>/dev/null; then
          forget sim
          continue 2
        fi
      fi
      echo "compose: $s exited early with code $src; the end of its log:" >&2
      tail -n 15 "$run/$s.log" >&2
      forget "$s"
      stop_all
      exit 1
    fi
  done
  if (( SECONDS - start > timeout )); then
    echo "compose: the driver did not finish in $timeout s: stopping everything" >&2
    stop_all
    exit 1
  fi
  sleep 0.2
done
stop_all
echo "compose: driver exited with code $rc after $((SECONDS - start)) s; logs in $run"
if [[ $command == mission ]]; then
  echo "compose: the result (tiago_evaluate, from ground truth): $run/result.json"
  grep -E '"(success|jars_placed|sim_time_s|wall_time_s|distance_driven_m|collisions)"' "$run/result.json" | sed 's/^ */  /' || true
  echo "compose: pictures: $run/top_down_{start,end}.png, $run/head_camera_{start,end}.png; map: $run/map.yaml"
  [[ "$rc" -eq 0 && "${judge_rc:-1}" -eq 0 ]] && exit 0
  echo "compose: the mission did not succeed (tree exit $rc, judge exit ${judge_rc:-none})" >&2
  exit 1
fi
exit "$rc"
