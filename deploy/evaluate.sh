#!/usr/bin/env bash
# Batch evaluation: the mission on seeded kitchen variants, a run folder per
# seed, and the batch's figures (success rate with its Wilson interval, the
# failure histogram, the times).
# Usage: deploy/evaluate.sh --level L --seeds A-B [--jobs J] [--tree TREE] [--out DIR] [--min-success R]
#   --level L        the variants' level: 1, 2 or 3 (see tiago_variants --help)
#   --seeds A-B      the seeds, A <= B (or one seed N)
#   --jobs J         runs at once (default 1); each on DDS domain TIAGO_EVAL_DOMAIN_BASE (default 150)
#                    + its job slot, all below 230
#   --tree TREE      the mission tree (default services/bt/trees/three_jars.xml)
#   --out DIR        the batch folder (default runs/eval-L<level>-<time>); a seed's folder is made afresh
#   --min-success R  exit 0 only if the success rate is at least R, 0 to 1 (default 0: report only)
# For each seed N: tiago_variants --level L --seed N --out DIR/worlds/seed-N.yaml, then
# deploy/compose.sh mission TREE --world DIR/worlds/seed-N.yaml --out DIR/runs/seed-N --time-limit T
# with the time limit T = max(300, 10 x B) s of simulated time, B the judge's a-priori lower bound on
# the mission's time in that world (tiago_evaluate --print-lower-bound), rounded up to a whole second.
# A run that crashes, hangs (compose's wall-clock timeout) or passes T is a failure with its reason;
# none is left out. One line per finished run; at the end DIR/summary.json and DIR/summary.md
# (tiago_batch_summary) and the headline.
# Exit code: 0 if the success rate is at least R, 1 if not, 2 on bad arguments, 130 on Ctrl-C (every
# run is stopped cleanly; the summary then holds the runs that had finished).
set -euo pipefail
usage() { sed -n '2,21p' "$0" | sed 's/^# \{0,1\}//'; }
top=$(cd "$(dirname "$0")/.." && pwd)
build=${TIAGO_BUILD_DIR:-$top/build}
bad() { echo "evaluate: $*" >&2; echo "evaluate: see deploy/evaluate.sh --help" >&2; exit 2; }
is_number() { [[ "$1" =~ ^[0-9]+([.][0-9]+)?([eE][-+]?[0-9]+)?$ ]]; }

level='' seeds='' jobs=1 out='' min_success=0
tree=$top/services/bt/trees/three_jars.xml
while [[ $# -gt 0 ]]; do
  case "$1" in
    -h|--help) usage; exit 0 ;;
    --level|--seeds|--jobs|--tree|--out|--min-success)
      [[ $# -ge 2 && -n "$2" ]] || bad "$1 needs a value"
      case "$1" in
        --level) level=$2 ;; --seeds) seeds=$2 ;; --jobs) jobs=$2 ;;
        --tree) tree=$2 ;; --out) out=$2 ;; --min-success) min_success=$2 ;;
      esac
      shift 2 ;;
    *) bad "unknown argument '$1'" ;;
  esac
done
[[ -n "$level" ]] || bad "--level is needed (1, 2 or 3)"
[[ "$level" =~ ^[123]$ ]] || bad "--level must be 1, 2 or 3, not '$level'"
[[ -n "$seeds" ]] || bad "--seeds is needed (A-B, e.g. 1-50)"
[[ "$seeds" =~ ^([0-9]{1,9})(-([0-9]{1,9}))?$ ]] || bad "--seeds must be A-B or N with whole numbers, not '$seeds'"
first=$((10#${BASH_REMATCH[1]}))
last=$((10#${BASH_REMATCH[3]:-${BASH_REMATCH[1]}}))
(( first <= last )) || bad "--seeds $seeds: $first comes after $last"
seeds="$first-$last"
[[ "$jobs" =~ ^[1-9][0-9]{0,2}$ ]] || bad "--jobs must be a whole number from 1, not '$jobs'"
domain_base=${TIAGO_EVAL_DOMAIN_BASE:-150}
[[ "$domain_base" =~ ^[0-9]{1,3}$ ]] || bad "TIAGO_EVAL_DOMAIN_BASE must be a whole number, not '$domain_base'"
(( domain_base + jobs - 1 < 230 )) ||
  bad "--jobs $jobs from domain $domain_base needs DDS domains up to $((domain_base + jobs - 1)); they must stay below 230"
[[ -f "$tree" ]] || bad "no tree file '$tree'"
tree=$(readlink -f "$tree")
{ is_number "$min_success" && awk -v r="$min_success" 'BEGIN { exit !(r >= 0 && r <= 1) }'; } ||
  bad "--min-success must be a number from 0 to 1, not '$min_success'"
[[ -n "$out" ]] || out=$top/runs/eval-L$level-$(date +%Y%m%d-%H%M%S)

variants=$build/tests/eval/tiago_variants
judge=$build/tests/eval/tiago_evaluate
summary=$build/tests/eval/tiago_batch_summary
for p in "$variants" "$judge" "$summary" "$build/services/bt/tiago_bt" "$build/simulator/tiago_sim"; do
  [[ -x "$p" ]] || { echo "evaluate: $p is missing: run deploy/build.sh first" >&2; exit 1; }
done
mkdir -p "$out/worlds" "$out/runs"
out=$(readlink -f "$out")
tree_shown=$tree
[[ "$tree" == "$top/"* ]] && tree_shown=${tree#"$top/"}

# A JSON string of $1.
json_str() {
  local s=$1
  s=${s//\\/\\\\}; s=${s//\"/\\\"}; s=${s//$'\n'/\\n}; s=${s//$'\t'/\\t}; s=${s//$'\r'/\\r}
  s=$(printf '%s' "$s" | tr -d '\000-\037')
  printf '"%s"' "$s"
}
# compose.json for a run that compose did not end itself: RUN REASON SERVICE CODE DETAIL.
write_compose_json() {
  printf '{\n  "exit": %d,\n  "reason": %s,\n  "service": %s,\n  "service_exit": %d,\n  "detail": %s,\n  "written_by": "evaluate.sh"\n}\n' \
    "$4" "$(json_str "$2")" "$(json_str "$3")" "$4" "$(json_str "$5")" > "$1/compose.json"
}

# One seed, in a subshell of its own: the world, the time limit, then it
# becomes compose (so that a SIGTERM from here reaches compose itself).
run_seed() {
  local seed=$1 slot=$2 world=$out/worlds/seed-$1.yaml run=$out/runs/seed-$1 rc=0 bound limit
  {
    echo "evaluate: seed $seed, job slot $slot, DDS domain $((domain_base + slot))"
    "$variants" --level "$level" --seed "$seed" --out "$world" || rc=$?
  } > "$run/evaluate.log" 2>&1
  if (( rc != 0 )); then
    write_compose_json "$run" crash tiago_variants "$rc" "tiago_variants --level $level --seed $seed failed with code $rc (log evaluate.log)"
    exit 1
  fi
  bound=$("$judge" --print-lower-bound --world "$world" 2>> "$run/evaluate.log" | grep -E '^[0-9.eE+-]+$' | tail -n 1) || rc=$?
  if (( rc != 0 )) || ! is_number "$bound"; then
    write_compose_json "$run" crash tiago_evaluate "${rc:-1}" "tiago_evaluate --print-lower-bound gave no bound (code $rc, log evaluate.log)"
    exit 1
  fi
  limit=$(awk -v b="$bound" 'BEGIN { t = 10 * b; if (t < 300) t = 300; c = int(t); if (c < t) c++; print c }')
  echo "evaluate: the judge's lower bound is $bound s: time limit $limit s of simulated time" >> "$run/evaluate.log"
  export TIAGO_DOMAIN_ID=$((domain_base + slot))
  # compose has its own wall-clock timeout (from the time limit); this one
  # is the last resort against a compose that cannot stop. --foreground: a
  # signal goes to compose alone, which stops its processes in order.
  exec timeout --foreground --kill-after=30 "$((8 * limit + 600))" "$top/deploy/compose.sh" mission "$tree" --world "$world" \
    --out "$run" --time-limit "$limit" > "$run/compose.log" 2>&1 < /dev/null
}

total=$((last - first + 1))
echo "evaluate: level $level, seeds $seeds ($total runs), $jobs job(s) on DDS domains $domain_base-$((domain_base + jobs - 1)), tree $tree_shown"
echo "evaluate: time limit per run max(300, 10 x the judge's lower bound) s of simulated time; runs in $out/runs"
declare -A job_seed=() job_slot=()
free_slots=()
for ((s = 0; s < jobs; s++)); do free_slots+=("$s"); done
finished=()
done_count=0
interrupted=
# shellcheck disable=SC2317  # called by the trap
on_signal() {
  if [[ -z "$interrupted" ]]; then echo "evaluate: interrupted: stopping every run" >&2; fi
  interrupted=1
  local p
  for p in "${!job_seed[@]}"; do kill -TERM "$p" 2>/dev/null || true; done
}
trap on_signal INT TERM

# Waits for one job to end and reports it.
reap_one() {
  local p='' rc=0
  wait -n -p p "${!job_seed[@]}" || rc=$?
  [[ -n "${p:-}" ]] || return 0  # a signal came first (wait unsets p)
  local seed=${job_seed[$p]} slot=${job_slot[$p]} run
  unset "job_seed[$p]" "job_slot[$p]"
  free_slots+=("$slot")
  run=$out/runs/seed-$seed
  if [[ -n "$interrupted" ]] && { [[ ! -f "$run/compose.json" ]] || grep -q '"reason": "interrupted"' "$run/compose.json"; }; then
    echo "evaluate: seed $seed: interrupted, left out of the summary"
    return 0
  fi
  if [[ ! -f "$run/compose.json" ]]; then
    if (( rc == 124 || rc == 137 )); then
      write_compose_json "$run" wall_timeout compose "$rc" "compose did not end in time and was killed (log compose.log)"
    else
      write_compose_json "$run" crash compose "$rc" "compose.sh ended with code $rc without compose.json (log compose.log)"
    fi
  fi
  done_count=$((done_count + 1))
  finished+=("$seed")
  echo "evaluate: $("$summary" --dir "$out" --progress "$seed") [$done_count/$total]"
}

start_ns=$(date +%s%N)
for ((seed = first; seed <= last; seed++)); do
  while [[ -z "$interrupted" ]] && (( ${#job_seed[@]} >= jobs )); do reap_one; done
  [[ -z "$interrupted" ]] || break
  slot=${free_slots[0]}
  free_slots=("${free_slots[@]:1}")
  rm -rf "$out/runs/seed-$seed"
  mkdir -p "$out/runs/seed-$seed"
  run_seed "$seed" "$slot" &
  job_seed[$!]=$seed
  job_slot[$!]=$slot
done
while (( ${#job_seed[@]} > 0 )); do reap_one; done
wall=$(awk -v a="$start_ns" -v b="$(date +%s%N)" 'BEGIN { printf "%.1f", (b - a) / 1e9 }')

if [[ -n "$interrupted" ]]; then
  if (( ${#finished[@]} == 0 )); then
    echo "evaluate: interrupted before any run finished; no summary" >&2
    exit 130
  fi
  seeds=$(IFS=,; echo "${finished[*]}")
fi
rc=0
"$summary" --dir "$out" --level "$level" --seeds "$seeds" --tree "$tree_shown" --jobs "$jobs" --wall-time "$wall" \
  --min-success "$min_success" || rc=$?
if [[ -n "$interrupted" ]]; then
  echo "evaluate: interrupted: the summary holds the ${#finished[@]} runs that finished" >&2
  exit 130
fi
(( rc <= 1 )) || { echo "evaluate: tiago_batch_summary failed with code $rc" >&2; exit 1; }
(( rc == 0 )) || echo "evaluate: the success rate is below --min-success $min_success" >&2
exit "$rc"
