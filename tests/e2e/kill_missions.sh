#!/usr/bin/env bash
# The stock mission with one robot service killed (SIGKILL) at a seeded
# random moment, run after run: compose must start it again and the mission
# still place every jar. Prints a Markdown table (service, run, when it was
# killed, success, jars, contacts, restarts, /dev/shm files left behind)
# and exits 0 only if every run succeeded. About a minute a run; a run
# ends at --time-limit S of simulated time (default 600; the stock mission
# takes 106). --clean-shm: a run that leaves files in /dev/shm fails too
# (only meaningful when nothing else uses Fast DDS meanwhile: ctest runs it
# alone).
# Usage: tests/e2e/kill_missions.sh [--services "planning perception mapping navigation manipulation bt"]
#                                   [--runs N] [--seed S] [--time-limit S] [--clean-shm] [--out DIR]
set -euo pipefail
top=$(cd "$(dirname "$0")/../.." && pwd)
services="planning perception mapping navigation manipulation bt"
runs=3
seed=1
time_limit=600
clean_shm=false
out=$top/runs/kill-$(date +%Y%m%d-%H%M%S)
while [[ $# -gt 0 ]]; do
  case "$1" in
    -h|--help) sed -n '2,12p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    --services) services=$2; shift 2 ;;
    --runs) [[ "${2:-}" =~ ^[1-9][0-9]*$ ]] || { echo "kill_missions: --runs needs a count, got '${2:-}'" >&2; exit 2; }
            runs=$2; shift 2 ;;
    --seed) [[ "${2:-}" =~ ^[0-9]+$ ]] || { echo "kill_missions: --seed needs a number, got '${2:-}'" >&2; exit 2; }
            seed=$2; shift 2 ;;
    --time-limit) [[ "${2:-}" =~ ^[1-9][0-9]*$ ]] || { echo "kill_missions: --time-limit needs whole seconds, got '${2:-}'" >&2; exit 2; }
                  time_limit=$2; shift 2 ;;
    --clean-shm) clean_shm=true; shift ;;
    --out) out=$2; shift 2 ;;
    *) echo "kill_missions: unknown option $1" >&2; exit 2 ;;
  esac
done
for s in $services; do
  case "$s" in mapping|planning|navigation|perception|manipulation|bt) ;;
    *) echo "kill_missions: '$s' is not a robot service or the tree (bt), which compose restarts" >&2; exit 2 ;; esac
done
mkdir -p "$out"
export TIAGO_DOMAIN_ID=${TIAGO_DOMAIN_ID:-93}
# A moment in [5, 35) s of wall time after the start, drawn from the seed.
moment() { awk -v s="$seed" -v k="$1" 'BEGIN { srand(s * 1000 + k); printf "%.1f", 5 + 30 * rand() }'; }
shm_now() { find /dev/shm -maxdepth 1 -name '*fast*' -printf '%f\n' 2>/dev/null | sort; }

echo "| service | run | killed at (wall s) | success | jars | contacts | restarts | /dev/shm files left |"
echo "|---|---|---|---|---|---|---|---|"
k=0 failed=0
for s in $services; do
  for ((r = 1; r <= runs; r++)); do
    k=$((k + 1))
    dir=$out/$s-$r
    at=$(moment "$k")
    before=$(shm_now)
    bash "$top/deploy/compose.sh" mission "$top/services/bt/trees/three_jars.xml" --out "$dir" --time-limit "$time_limit" > "$dir.log" 2>&1 &
    compose=$!
    sleep "$at"
    if [[ $s == bt ]]; then victim=$(sed -n "s/^compose: driver .* (pid \([0-9]*\), log.*/\1/p" "$dir.log" | head -1)
    else victim=$(sed -n "s/^compose: started $s (pid \([0-9]*\).*/\1/p" "$dir.log" | head -1); fi
    [[ -n "$victim" ]] && kill -KILL "$victim" 2>/dev/null || echo "kill_missions: $s was not running at $at s" >&2
    wait "$compose" || true
    left=$(comm -13 <(echo "$before") <(shm_now) | grep -c . || true)
    read -r ok jars contacts < <(python3 - "$dir/result.json" <<'EOF' 2>/dev/null || echo "false 0 -"
import json, sys
r = json.load(open(sys.argv[1]))
print(str(r["success"]).lower(), r["jars_placed"], len(r["contacts"]))
EOF
)
    restarts=$(sed -n 's/.*"restarts": {\(.*\)}.*/\1/p' "$dir/compose.json" 2>/dev/null || true)
    [[ "$ok" == true && ( $clean_shm == false || $left -eq 0 ) ]] || failed=$((failed + 1))
    echo "| $s | $r | $at | $ok | $jars | $contacts | ${restarts:-none} | $left |"
  done
done
echo "kill_missions: $((k - failed)) of $k runs succeeded; runs in $out" >&2
(( failed == 0 ))
