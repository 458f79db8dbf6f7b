#!/usr/bin/env bash
# The stock mission on two hosts: the simulator in one network namespace,
# the robot services, the tree and the judge in another, joined by a veth
# pair, with Fast DDS over UDP alone. Each configuration is one mission:
#   udp                    the udp profile, multicast discovery
#   discovery_client       discovery through a Fast DDS discovery server
#                          on the simulator's host, data peer to peer
#   udp+loss, discovery_client+loss
#                          the same with --loss % of the DDS datagrams that
#                          each host receives dropped (nftables on its input
#                          hook: this kernel has no netem)
# Prints a Markdown table (configuration, success, jars, contacts, simulated
# and wall time, datagrams dropped) and exits 0 only if every run placed
# every jar. Needs root (ip netns; exits 77, skipped, without) and nftables;
# about a minute a run without loss, and 4-6 with it.
# Usage: tests/e2e/multihost.sh [--configs "udp discovery_client udp+loss discovery_client+loss"]
#                               [--loss PERCENT] [--out DIR]
set -euo pipefail
top=$(cd "$(dirname "$0")/../.." && pwd)
build=${TIAGO_BUILD_DIR:-$top/build}
configs="udp discovery_client udp+loss discovery_client+loss"
loss=10
out=$top/runs/multihost-$(date +%Y%m%d-%H%M%S)
while [[ $# -gt 0 ]]; do
  case "$1" in
    -h|--help) sed -n '2,17p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    --configs) configs=$2; shift 2 ;;
    --loss) [[ "${2:-}" =~ ^[0-9]+$ && "$2" -le 90 ]] ||
              { echo "multihost: --loss needs a percentage 0-90, got '${2:-}'" >&2; exit 2; }
            loss=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    *) echo "multihost: unknown option $1 (see --help)" >&2; exit 2 ;;
  esac
done
for c in $configs; do
  case "$c" in udp|discovery_client|udp+loss|discovery_client+loss) ;;
    *) echo "multihost: unknown configuration '$c' (see --help)" >&2; exit 2 ;; esac
done
# 77: skipped, for ctest (SKIP_RETURN_CODE).
[[ $(id -u) -eq 0 ]] || { echo "multihost: skipped: network namespaces need root" >&2; exit 77; }
command -v nft > /dev/null || { echo "multihost: nft is missing: run deploy/install-deps.sh" >&2; exit 1; }
for exe in simulator/tiago_sim services/bt/tiago_bt; do
  [[ -x "$build/$exe" ]] || { echo "multihost: $build/$exe is missing: run deploy/build.sh first" >&2; exit 1; }
done
mkdir -p "$out"

domain=${TIAGO_DOMAIN_ID:-97}
# Fast DDS's ports for the domain (its RTPS port mapping), and the server's.
first_port=$((7400 + 250 * domain)) last_port=$((7400 + 250 * domain + 249)) server_port=11811
sim_host=tiago_sim_$$ robot_host=tiago_robot_$$
sim_ip=10.231.0.1 robot_ip=10.231.0.2

teardown() {
  local ns
  for ns in "$sim_host" "$robot_host"; do
    ip netns pids "$ns" 2>/dev/null | xargs -r kill -TERM 2>/dev/null || true
  done
  for _ in $(seq 20); do
    [[ -z "$(ip netns pids "$sim_host" 2>/dev/null)$(ip netns pids "$robot_host" 2>/dev/null)" ]] && break
    sleep 0.1
  done
  for ns in "$sim_host" "$robot_host"; do
    ip netns pids "$ns" 2>/dev/null | xargs -r kill -KILL 2>/dev/null || true
    ip netns del "$ns" 2>/dev/null || true
  done
  wait 2>/dev/null || true
}
trap teardown EXIT

# The two hosts and the link between them.
setup() {
  teardown
  ip netns add "$sim_host"
  ip netns add "$robot_host"
  ip link add "vsim$$" type veth peer name "vrob$$"
  ip link set "vsim$$" netns "$sim_host"
  ip link set "vrob$$" netns "$robot_host"
  local ns dev ip
  for ns in "$sim_host" "$robot_host"; do
    if [[ $ns == "$sim_host" ]]; then dev=vsim$$ ip=$sim_ip; else dev=vrob$$ ip=$robot_ip; fi
    ip -n "$ns" link set lo up
    ip -n "$ns" addr add "$ip/24" dev "$dev"
    ip -n "$ns" link set "$dev" up
    # Multicast discovery (the udp profile) leaves through the link.
    ip -n "$ns" route add 224.0.0.0/4 dev "$dev"
  done
}

# lose NS PERCENT: drops PERCENT % of the DDS datagrams NS receives, and
# counts them all.
lose() {
  ip netns exec "$1" nft -f - <<EOF
table inet tiago_loss {
  chain input {
    type filter hook input priority 0; policy accept;
    udp dport { $first_port-$last_port, $server_port } counter
    udp dport { $first_port-$last_port, $server_port } numgen random mod 100 < $2 counter drop
  }
}
EOF
}
# dropped NS: "dropped/received" datagrams by NS's loss rules.
dropped() {
  ip netns exec "$1" nft list table inet tiago_loss 2>/dev/null |
    awk '/counter packets/ { for (i = 1; i <= NF; i++) if ($i == "packets") n[++k] = $(i + 1) }
         END { if (k == 2) printf "%d/%d", n[2], n[1]; else printf "-" }'
}

echo "| configuration | success | jars | contacts | simulated time (s) | wall time (s) | datagrams dropped (sim host, robot host) |"
echo "|---|---|---|---|---|---|---|"
failed=0
for c in $configs; do
  run=$out/$c
  rm -rf "$run"
  mkdir -p "$run"
  setup
  profile=${c%+loss}
  env=(TIAGO_DOMAIN_ID="$domain" TIAGO_DDS_PROFILE="$profile")
  if [[ $profile == discovery_client ]]; then
    # The shipped profile, pointed at the server on the simulator's host.
    mkdir -p "$run/dds"
    sed "s|<address>127.0.0.1</address>|<address>$sim_ip</address>|" "$top/deploy/dds/discovery_client.xml" \
      > "$run/dds/discovery_client.xml"
    env=(TIAGO_DOMAIN_ID="$domain" TIAGO_DDS_PROFILE="$run/dds/discovery_client.xml")
    ip netns exec "$sim_host" /usr/bin/fast-discovery-server -i 0 -l "$sim_ip" -p "$server_port" \
      > "$run/discovery_server.log" 2>&1 < /dev/null &
  fi
  if [[ $c == *+loss ]]; then
    lose "$sim_host" "$loss"
    lose "$robot_host" "$loss"
  fi
  start_ns=$(date +%s%N)
  ip netns exec "$sim_host" env "${env[@]}" "$build/simulator/tiago_sim" --config "$top/deploy/config/sim.yaml" \
    --wait-for 6 --stop-on-leave --snapshots "$run" > "$run/sim.log" 2>&1 < /dev/null &
  sim=$!
  code=0
  ip netns exec "$robot_host" env "${env[@]}" bash "$top/deploy/compose.sh" mission \
    "$top/services/bt/trees/three_jars.xml" --services "mapping planning navigation perception manipulation" \
    --out "$run" --timeout 1200 > "$run/compose.log" 2>&1 < /dev/null || code=$?
  # The simulator stops once the tree leaves.
  for _ in $(seq 100); do kill -0 "$sim" 2>/dev/null || break; sleep 0.1; done
  kill -0 "$sim" 2>/dev/null && { echo "multihost: $c: the simulator did not stop: killed" >&2; kill -KILL "$sim"; }
  wait "$sim" 2>/dev/null || true
  wall=$(awk -v a="$start_ns" -v b="$(date +%s%N)" 'BEGIN { printf "%.1f", (b - a) / 1e9 }')
  drops="-"
  [[ $c == *+loss ]] && drops="$(dropped "$sim_host"), $(dropped "$robot_host")"
  read -r ok jars contacts sim_s < <(python3 - "$run/result.json" <<'EOF' 2>/dev/null || echo "false 0 - -"
import json, sys
r = json.load(open(sys.argv[1]))
print(str(r["success"]).lower(), r["jars_placed"], len(r["contacts"]), r["sim_time_s"])
EOF
)
  echo "| $c | $ok | $jars | $contacts | $sim_s | $wall | $drops |"
  [[ $ok == true && $code -eq 0 ]] || { failed=$((failed + 1)); echo "multihost: $c failed (compose exit $code): $run" >&2; }
  teardown
done
echo
echo "multihost: $failed of $(wc -w <<< "$configs") configuration(s) failed; runs in $out"
((failed == 0))
