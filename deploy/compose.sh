#!/usr/bin/env bash
# Starts the stack's services, each in its own process with its log in a
# run folder, runs a driver command against them, watches them all and
# stops them all (also on Ctrl-C). A service that dies stops the run.
# Usage: deploy/compose.sh [--run DIR] [--services "sim mapping planning navigation"]
#                          [--timeout S] [--sim-args "ARGS"] -- DRIVER [ARGS...]
# The driver is a lockstep participant too (tiago_route, say). Exit code: the driver's, or 1.
set -euo pipefail
usage() { sed -n '2,8p' "$0" | sed 's/^# \{0,1\}//'; }
top=$(cd "$(dirname "$0")/.." && pwd)
build=${TIAGO_BUILD_DIR:-$top/build}
run=$top/runs/compose-$(date +%Y%m%d-%H%M%S)
services="sim mapping planning navigation"
timeout=600
sim_args=""
while [[ $# -gt 0 ]]; do
  case "$1" in
    -h|--help) usage; exit 0 ;;
    --run) run=$2; shift 2 ;;
    --services) services=$2; shift 2 ;;
    --timeout) timeout=$2; shift 2 ;;
    --sim-args) sim_args=$2; shift 2 ;;
    --) shift; break ;;
    *) echo "compose: unknown option $1" >&2; usage >&2; exit 2 ;;
  esac
done
[[ $# -gt 0 ]] || { echo "compose: no driver command after --" >&2; usage >&2; exit 2; }
export TIAGO_DOMAIN_ID=${TIAGO_DOMAIN_ID:-42}
mkdir -p "$run"

exe() {
  case "$1" in
    sim) echo "$build/simulator/tiago_sim" ;;
    mapping) echo "$build/services/mapping/tiago_mapping" ;;
    planning) echo "$build/services/planning/tiago_planning" ;;
    navigation) echo "$build/services/navigation/tiago_navigation" ;;
  esac
}
participants=1  # the driver
for s in $services; do
  case "$s" in sim|mapping|planning|navigation) ;; *) echo "compose: unknown service '$s' (sim, mapping, planning, navigation)" >&2; exit 2 ;; esac
  [[ -x "$(exe "$s")" ]] || { echo "compose: $(exe "$s") is missing: run deploy/build.sh first" >&2; exit 1; }
  [[ "$s" == sim ]] || participants=$((participants + 1))
done

declare -A pid=()
order=()
stop_all() {
  # The driver first, then the services in the reverse order of starting:
  # the simulator last, so that the others still see the clock as they go.
  if [[ -n "${driver_pid:-}" ]] && kill -0 "$driver_pid" 2>/dev/null; then kill -INT "$driver_pid" 2>/dev/null || true; wait "$driver_pid" 2>/dev/null || true; fi
  for ((i = ${#order[@]} - 1; i >= 0; i--)); do
    local s=${order[$i]}
    if kill -0 "${pid[$s]}" 2>/dev/null; then
      kill -INT "${pid[$s]}" 2>/dev/null || true
      for _ in $(seq 50); do kill -0 "${pid[$s]}" 2>/dev/null || break; sleep 0.1; done
      kill -0 "${pid[$s]}" 2>/dev/null && { echo "compose: $s did not stop in 5 s: killed" >&2; kill -KILL "${pid[$s]}" 2>/dev/null || true; }
    fi
    wait "${pid[$s]}" 2>/dev/null || true
  done
  order=()
}
trap 'stop_all; exit 130' INT TERM
trap 'stop_all' EXIT

for s in $services; do
  args=()
  case "$s" in
    sim) args=(--wait-for "$participants" --stop-on-leave --snapshots "$run")
         # shellcheck disable=SC2206
         [[ -n "$sim_args" ]] && args+=($sim_args) ;;
    mapping) args=(--save "$run/map.yaml") ;;
  esac
  "$(exe "$s")" "${args[@]}" > "$run/$s.log" 2>&1 &
  pid[$s]=$!
  order+=("$s")
  echo "compose: started $s (pid ${pid[$s]}, log $run/$s.log)"
done

"$@" > "$run/driver.log" 2>&1 &
driver_pid=$!
echo "compose: driver '$*' (pid $driver_pid, log $run/driver.log); $participants lockstep participants, domain $TIAGO_DOMAIN_ID"
start=$SECONDS
rc=
while true; do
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
          rest=(); for o in "${order[@]}"; do [[ "$o" == sim ]] || rest+=("$o"); done
          order=("${rest[@]}")
          continue 2
        fi
      fi
      echo "compose: $s exited early with code $src; the end of its log:" >&2
      tail -n 15 "$run/$s.log" >&2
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
exit "$rc"
