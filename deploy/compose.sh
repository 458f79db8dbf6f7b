#!/usr/bin/env bash
# Starts the stack's services, each in its own process with its log in a
# run folder, runs a driver command against them, watches them all and
# stops them all (also on Ctrl-C). A robot service that dies is started
# again, up to --restarts N times each (default 3; 0.5 s, 1 s, 2 s ... later;
# not after exit code 2, bad input), and so is a mission's tree that a signal
# ended (it resumes from its checkpoint); the simulator or the judge dying stops the run.
# Usage: deploy/compose.sh [--run DIR] [--services "sim mapping planning navigation"] [--timeout S]
#                          [--world FILE] [--time-limit S] [--sim-args "ARGS"] [--sim-arg ARG] [--restarts N]
#                          -- DRIVER [ARGS...]
# The driver is a lockstep participant too (tiago_route, say). Exit code: the driver's, or 1.
#        deploy/compose.sh mission TREE [--out DIR] [--world FILE] [--map MAP.yaml] [--time-limit S] [--timeout S]
#                          [--restarts N]
#        deploy/compose.sh up [--run DIR] [--services "..."] [--world FILE] [--sim-args "ARGS"] [--map MAP.yaml]
#        deploy/compose.sh down [--run DIR]
# `mission` runs all six services, tiago_bt on TREE and the judge (tiago_evaluate):
# DIR/result.json says how it went; exit 0 only if the judge passed the run and the tree exited 0.
# The tree keeps its progress in DIR/bt_checkpoint.json (removed when the run starts).
# --map starts the mapping service from a saved map (a run's map.yaml): the trees then skip mapping.
# --time-limit S: the simulator stops at S s of simulated time (--duration) and the judge fails the run
#   at S (its --time-limit); the wall-clock --timeout then defaults to max(600, 4 S + 120) s.
# --world FILE goes to the simulator and the judge whatever --sim-args says; --sim-args "ARGS" is split
#   on blanks (a default of `up` is --mode realtime); --sim-arg ARG adds one argument as it is.
# The run folder gets compose.json, how the run ended: {"exit": code, "reason": R, "service": name, ...},
#   R one of ok (every process ended as it should: the judge's verdict is result.json's), tree_failed
#   (the driver exited non-zero), crash (a process ended early: service, its code), time_limit (the
#   simulator reached --time-limit first), wall_timeout (--timeout), interrupted (Ctrl-C, SIGTERM);
#   "restarts" counts each service's.
# `up` starts the services (default: all six, the simulator in real time)
# and returns, for working by hand; `down` stops them (the last `up`'s by default).
# Each service is started with --config DIR/<service>.yaml where that file exists, DIR being
#   $TIAGO_CONFIG_DIR (default deploy/config): edit those files, or point it at a copy.
set -euo pipefail
usage() { sed -n '2,30p' "$0" | sed 's/^# \{0,1\}//'; }
top=$(cd "$(dirname "$0")/.." && pwd)
build=${TIAGO_BUILD_DIR:-$top/build}
configs=${TIAGO_CONFIG_DIR:-$top/deploy/config}
run=$top/runs/compose-$(date +%Y%m%d-%H%M%S)
services="sim mapping planning navigation"
timeout=
time_limit=
max_restarts=3
sim_args=()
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
  sim_args=(--mode realtime)
fi
is_number() { [[ "$1" =~ ^[0-9]+([.][0-9]+)?$ ]]; }
while [[ $# -gt 0 ]]; do
  case "$1" in
    -h|--help) usage; exit 0 ;;
    --run|--out) run=$2; run_given=1; shift 2 ;;
    --world) [[ -f "${2:-}" ]] || { echo "compose: no world file '${2:-}'" >&2; exit 2; }
             world=$(readlink -f "$2"); shift 2 ;;
    --map) map=$(readlink -f "$2"); [[ -f "$map" ]] || { echo "compose: no map file $2" >&2; exit 2; }; shift 2 ;;
    --services) services=$2; shift 2 ;;
    --timeout) is_number "${2:-}" || { echo "compose: --timeout needs seconds, got '${2:-}'" >&2; exit 2; }
               timeout=$(awk -v t="$2" 'BEGIN { printf "%d", t }'); shift 2 ;;
    --time-limit) { is_number "${2:-}" && [[ ! "$2" =~ ^0*([.]0*)?$ ]]; } ||
                    { echo "compose: --time-limit needs seconds of simulated time > 0, got '${2:-}'" >&2; exit 2; }
                  time_limit=$(awk -v t="$2" 'BEGIN { print t + 0 }'); shift 2 ;;
    --sim-args) read -r -a sim_args <<< "$2"; shift 2 ;;
    --sim-arg) sim_args+=("$2"); shift 2 ;;
    --restarts) [[ "${2:-}" =~ ^[0-9]+$ ]] || { echo "compose: --restarts needs a count, got '${2:-}'" >&2; exit 2; }
                max_restarts=$2; shift 2 ;;
    --) shift; break ;;
    *) echo "compose: unknown option $1" >&2; usage >&2; exit 2 ;;
  esac
done
# The wall-clock limit: generous beside the simulated one, which is what judges.
if [[ -z "$timeout" ]]; then
  timeout=600
  [[ -n "$time_limit" ]] && timeout=$(awk -v t="$time_limit" 'BEGIN { w = 4 * t + 120; if (w < 600) w = 600; printf "%d", w + 0.999 }')
fi
# What the simulator is given: the world and the time limit are kept apart
# from --sim-args, so that neither can drop the other.
sim_fixed_args=()
[[ -n "$world" ]] && sim_fixed_args+=(--world "$world")
[[ -n "$time_limit" ]] && sim_fixed_args+=(--duration "$time_limit")
export TIAGO_DOMAIN_ID=${TIAGO_DOMAIN_ID:-42}
current=$top/runs/compose-current  # the last `up`'s run folder

# interrupt NAME PID SECONDS: SIGINT, SECONDS to stop, then SIGKILL, said
# so; nothing if PID is gone.
interrupt() {
  local name=$1 p=$2 seconds=$3
  kill -0 "$p" 2>/dev/null || return 0
  kill -INT "$p" 2>/dev/null || true
  for _ in $(seq $((seconds * 10))); do kill -0 "$p" 2>/dev/null || break; sleep 0.1; done
  kill -0 "$p" 2>/dev/null && { echo "compose: $name did not stop in $seconds s: killed" >&2; kill -KILL "$p" 2>/dev/null || true
                               killed=1; }
  return 0
}
killed=  # set once a process of the run was ended by a signal: it left files in /dev/shm
if [[ $command == down ]]; then
  [[ -n "$run_given" ]] || run=$(readlink -f "$current" 2>/dev/null || true)
  [[ -n "$run" && -f "$run/pids" ]] || { echo "compose: nothing to stop (no $current/pids; give --run DIR)" >&2; exit 1; }
  # The reverse order of starting: the simulator last.
  tac "$run/pids" | while read -r name p; do
    kill -0 "$p" 2>/dev/null || continue
    interrupt "$name" "$p" 5
    echo "compose: stopped $name (pid $p)"
  done
  rm -f "$run/pids"
  [[ "$(readlink -f "$current" 2>/dev/null)" == "$run" ]] && rm -f "$current"
  exit 0
fi
if [[ $command == mission ]]; then
  set -- "$build/services/bt/tiago_bt" "$tree" --checkpoint "$run/bt_checkpoint.json"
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

# service_args NAME [MAP]: the arguments of service NAME, into the array
# `args`: its config file, and what this run gives it (`up` runs the
# simulator free, with no driver); MAP, for mapping, is the map to start
# from (default: --map's).
service_args() {
  local s=$1 load=${2:-$map}
  args=()
  [[ -f "$configs/$s.yaml" ]] && args+=(--config "$configs/$s.yaml")
  case "$s" in
    sim) [[ $command == up ]] || args+=(--wait-for "$participants" --stop-on-leave --snapshots "$run")
         args+=("${sim_args[@]}" "${sim_fixed_args[@]}") ;;
    mapping) args+=(--save "$run/map.yaml" ${load:+--load "$load"}) ;;
    perception) [[ $command == up ]] || args+=(--snapshots "$run/detections") ;;
  esac
  return 0
}

if [[ $command == up ]]; then
  [[ -f "$current/pids" ]] && { echo "compose: services of $(readlink -f "$current") are up: deploy/compose.sh down first" >&2; exit 1; }
  : > "$run/pids"
  mkdir -p "$(dirname "$current")"
  ln -sfn "$run" "$current"
  for s in $services; do
    service_args "$s"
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
# The exit code of the ended child $1, into $reaped. A trapped signal (a
# second Ctrl-C, a SIGTERM) ends a wait early with 128 + its number: then
# wait again (127 then means the first wait had the real code).
reap() {
  local c=0 again=0
  wait "$1" 2>/dev/null || c=$?
  if (( c > 128 )); then
    wait "$1" 2>/dev/null || again=$?
    (( again == 127 )) || c=$again
  fi
  reaped=$c
  (( c <= 128 )) || killed=1
}
# One SIGINT, 5 s to stop, then SIGKILL; says so unless it stopped cleanly.
stop_one() {
  local name=$1 p=$2 code=0
  interrupt "$name" "$p" 5
  reap "$p"; code=$reaped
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
  # The judge last: it writes the result once the simulator has stopped; one
  # that hangs must not hang the run.
  if [[ -n "${judge_pid:-}" ]]; then
    interrupt "the judge" "$judge_pid" 30
    reap "$judge_pid"; judge_rc=$reaped
    judge_pid=
  fi
}
# A JSON string of $1.
json_str() {
  local s=$1
  s=${s//\\/\\\\}; s=${s//\"/\\\"}; s=${s//$'\n'/\\n}; s=${s//$'\t'/\\t}; s=${s//$'\r'/\\r}
  s=$(printf '%s' "$s" | tr -d '\000-\037')
  printf '"%s"' "$s"
}
json_or_null() { if [[ -n "$1" ]]; then printf '%s' "$1"; else printf null; fi; }
# finish CODE REASON [SERVICE SERVICE_EXIT DETAIL]: stops everything, writes
# the run's compose.json (how the run ended) and exits with CODE.
finish() {
  local code=$1 reason=$2 service=${3:-} service_exit=${4:-} detail=${5:-}
  stop_all
  local wall
  wall=$(awk -v a="$start_ns" -v b="$(date +%s%N)" 'BEGIN { printf "%.3f", (b - a) / 1e9 }')
  {
    printf '{\n  "exit": %d,\n  "reason": %s,\n' "$code" "$(json_str "$reason")"
    printf '  "service": %s,\n' "$(if [[ -n "$service" ]]; then json_str "$service"; else printf null; fi)"
    printf '  "service_exit": %s,\n  "detail": %s,\n' "$(json_or_null "$service_exit")" "$(json_str "$detail")"
    printf '  "driver_exit": %s,\n  "judge_exit": %s,\n' "$(json_or_null "${rc:-}")" "$(json_or_null "${judge_rc:-}")"
    printf '  "wall_time_s": %s,\n  "time_limit_s": %s,\n  "timeout_s": %s,\n' "$wall" "$(json_or_null "$time_limit")" "$timeout"
    printf '  "command": %s,\n  "driver": %s,\n' "$(json_str "$command")" "$(json_str "$driver_line")"
    printf '  "world": %s,\n  "domain": %s,\n' "$(json_str "${world:-}")" "$TIAGO_DOMAIN_ID"
    local sep="" name
    printf '  "restarts": {'
    for name in $services driver; do
      (( ${restarts[$name]:-0} > 0 )) || continue
      printf '%s%s: %d' "$sep" "$(json_str "$name")" "${restarts[$name]}"
      sep=", "
    done
    printf '}\n}\n'
  } > "$run/compose.json.tmp" && mv "$run/compose.json.tmp" "$run/compose.json"
  # A process that a signal ended left its shared memory behind; a clean
  # exit leaves none, and the scan takes most of a second.
  [[ -z "$killed" ]] || bash "$top/deploy/dds/shm-clean.sh" --quiet || true
  if [[ $command == mission && -f "$run/result.json" ]]; then
    echo "compose: the result (tiago_evaluate, from ground truth): $run/result.json"
    grep -E '"(success|jars_placed|sim_time_s|wall_time_s|distance_driven_m|collisions)"' "$run/result.json" | sed 's/^ */  /' || true
    # Why the judge failed it, one line a reason (its log has them).
    grep -E 'tiago_evaluate:   ' "$run/evaluate.log" 2>/dev/null | sed 's/.*tiago_evaluate:   /  failed: /' || true
    echo "compose: pictures: $run/top_down_{start,end}.png, $run/head_camera_{start,end}.png; map: $run/map.yaml"
  fi
  [[ "$reason" == ok ]] || echo "compose: the run ended with '$reason'${detail:+: $detail}; $run/compose.json" >&2
  exit "$code"
}
# Whether the simulator stopped at the time limit (its --duration).
sim_reached_limit() {
  [[ -n "$time_limit" ]] || return 1
  local t
  t=$(sed -n 's/.*tiago_sim: stopped at t = \([0-9.]*\) s.*/\1/p' "$run/sim.log" | tail -n 1)
  [[ -n "$t" ]] && awk -v t="$t" -v l="$time_limit" 'BEGIN { exit !(t + 0.01 >= l) }'
}
# restart NAME CODE: starts the robot service NAME, or the driver, again
# after it ended with CODE, after its back-off, if it has restarts left;
# false if not (the simulator, exit code 2, the limit reached). Its log goes
# on in the same file.
declare -A restarts=([driver]=0)
restart() {
  local s=$1 code=$2 how
  [[ "$s" != sim && $code -ne 2 && ${restarts[$s]} -lt $max_restarts ]] || return 1
  restarts[$s]=$((restarts[$s] + 1))
  local wait_s
  wait_s=$(awk -v k="${restarts[$s]}" 'BEGIN { printf "%g", 0.5 * 2 ^ (k - 1) }')
  how="exited with code $code"
  (( code > 128 )) && how="was ended by signal $((code - 128))"
  echo "compose: $s $how; restarting it in $wait_s s (restart ${restarts[$s]} of $max_restarts)" >&2
  sleep "$wait_s"
  echo "---- compose: restart ${restarts[$s]} of $s ----" >> "$run/$s.log"
  if [[ $s == driver ]]; then
    setsid "${driver[@]}" >> "$run/driver.log" 2>&1 < /dev/null &
    driver_pid=$!
    echo "compose: restarted the driver (pid $driver_pid)" >&2
    return 0
  fi
  # Mapping goes on from the map it saved last (every save_period).
  if [[ "$s" == mapping && -f "$run/map.yaml" ]]; then service_args "$s" "$run/map.yaml"; else service_args "$s"; fi
  setsid "$(exe "$s")" "${args[@]}" >> "$run/$s.log" 2>&1 < /dev/null &
  pid[$s]=$!
  echo "compose: restarted $s (pid ${pid[$s]})" >&2
}

# Every process below runs in a session of its own (setsid), so that a
# Ctrl-C in the terminal reaches this script alone, which stops them in
# order: each gets one SIGINT (a second one makes a service quit at once).
interrupted=
trap 'interrupted=1' INT TERM
trap 'stop_all' EXIT

start_ns=$(date +%s%N)
judge_rc=
rc=
if [[ $command == mission ]]; then
  judge=$build/tests/eval/tiago_evaluate
  [[ -x "$judge" ]] || { echo "compose: $judge is missing: run deploy/build.sh first" >&2; exit 1; }
  judge_args=(--out "$run/result.json")
  [[ -n "$world" ]] && judge_args+=(--world "$world")
  [[ -n "$time_limit" ]] && judge_args+=(--time-limit "$time_limit")
  setsid "$judge" "${judge_args[@]}" > "$run/evaluate.log" 2>&1 < /dev/null &
  judge_pid=$!
  echo "compose: started the judge tiago_evaluate (pid $judge_pid, log $run/evaluate.log)"
fi
for s in $services; do
  service_args "$s"
  setsid "$(exe "$s")" "${args[@]}" > "$run/$s.log" 2>&1 < /dev/null &
  pid[$s]=$!
  restarts[$s]=0
  order+=("$s")
  echo "compose: started $s (pid ${pid[$s]}, log $run/$s.log)"
done

driver_line="$*"
driver=("$@")
[[ $command == mission ]] && rm -f "$run/bt_checkpoint.json"
setsid "$@" > "$run/driver.log" 2>&1 < /dev/null &
driver_pid=$!
echo "compose: driver '$*' (pid $driver_pid, log $run/driver.log); $participants lockstep participants, domain $TIAGO_DOMAIN_ID${time_limit:+, time limit $time_limit s}, timeout $timeout s"
start=$SECONDS
while true; do
  if [[ -n "$interrupted" ]]; then
    echo "compose: interrupted: stopping everything" >&2
    finish 130 interrupted "" "" "stopped by SIGINT or SIGTERM"
  fi
  if ! kill -0 "$driver_pid" 2>/dev/null; then
    reap "$driver_pid"; rc=$reaped
    driver_pid=
    # A mission's tree that a signal ended takes up the mission again.
    if [[ $command == mission ]] && (( rc > 128 )) && restart driver "$rc"; then continue; fi
    break
  fi
  # The services before the simulator: one that dies makes the simulator
  # stop too, and the report must name the first.
  for ((i = ${#order[@]} - 1; i >= 0; i--)); do
    s=${order[$i]}
    if ! kill -0 "${pid[$s]}" 2>/dev/null; then
      reap "${pid[$s]}"; src=$reaped
      if [[ "$s" == sim && $src -eq 0 ]]; then
        if sim_reached_limit; then
          forget sim
          kill -0 "$driver_pid" 2>/dev/null || continue 2  # the driver ended on the last tick
          finish 1 time_limit sim 0 "the simulator reached the time limit of $time_limit s of simulated time before the driver finished"
        fi
        # The simulator stops by itself once the driver leaves; the driver
        # may take a moment more to exit.
        for _ in $(seq 100); do kill -0 "$driver_pid" 2>/dev/null || break; sleep 0.1; done
        if ! kill -0 "$driver_pid" 2>/dev/null; then
          forget sim
          continue 2
        fi
      fi
      if restart "$s" "$src"; then continue; fi
      echo "compose: $s exited early with code $src; the end of its log:" >&2
      tail -n 15 "$run/$s.log" >&2
      forget "$s"
      finish 1 crash "$s" "$src" "$s exited early with code $src (log $s.log)"
    fi
  done
  if [[ -n "${judge_pid:-}" ]] && ! kill -0 "$judge_pid" 2>/dev/null; then
    reap "$judge_pid"; judge_rc=$reaped
    judge_pid=
    echo "compose: the judge tiago_evaluate exited early with code $judge_rc; the end of its log:" >&2
    tail -n 15 "$run/evaluate.log" >&2
    finish 1 crash evaluate "$judge_rc" "the judge tiago_evaluate exited early with code $judge_rc (log evaluate.log)"
  fi
  if (( SECONDS - start > timeout )); then
    echo "compose: the driver did not finish in $timeout s: stopping everything" >&2
    finish 1 wall_timeout "" "" "the driver did not finish in $timeout s of wall-clock time"
  fi
  sleep 0.2 || true  # a signal that ends the sleep is handled above
done
stop_all
echo "compose: driver exited with code $rc after $((SECONDS - start)) s; logs in $run"
reason=ok
service=
detail=
if (( rc > 128 )); then
  reason=crash service=driver detail="the driver was ended by signal $((rc - 128))"
elif (( rc != 0 )); then
  reason=tree_failed service=driver detail="the driver exited with code $rc (log driver.log)"
fi
if [[ $command == mission ]]; then
  [[ "$rc" -eq 0 && "${judge_rc:-1}" -eq 0 ]] && finish 0 ok
  echo "compose: the mission did not succeed (tree exit $rc, judge exit ${judge_rc:-none})" >&2
  finish 1 "$reason" "$service" "${service:+$rc}" "$detail"
fi
finish "$rc" "$reason" "$service" "${service:+$rc}" "$detail"
