#!/usr/bin/env bash
# Wire bytes: one run with the world and each of 3 agents in a network
# namespace of its own (bench/load/netns_run.sh), Multi-CoM, 50 steps. The
# run completes without neighbour misses, the bytes received on each agent's
# interface per agent per step are at least the payload bytes the transport
# layer counted (RTPS, UDP, IP and Ethernet headers and discovery only add to
# them), and no namespace is left behind.
# Needs root (network namespaces); exits 77 (skipped) otherwise.
# usage: wire_bytes.sh DOMAIN [DDS]
source "$(dirname "$0")/lib.sh"
DOMAIN=$1 DDS=${2:-fastdds}
AGENTS=3 STEPS=50
if [ "$(id -u)" != 0 ]; then echo "SKIP: needs root for network namespaces"; exit 77; fi
fresh_work
rc=0
timeout 800 "$SRC/bench/load/netns_run.sh" --agents $AGENTS --law multi --steps $STEPS --dds "$DDS" \
  --domain "$DOMAIN" --build "$BIN/.." --scenario "$SRC/scenarios/sine.pbtxt" --out "$WORK/run" --timeout 600 \
  > "$WORK/netns_run.txt" 2>&1 || rc=$?
cat "$WORK/netns_run.txt"
w="$WORK/run/wire.json" s="$WORK/run/summary.json"
# Nothing left behind, whatever the outcome: no namespace of the run's prefix
# (ftw<pid>-, named in its log; other runs on this machine may have their own).
prefix=$(grep -o 'bridge in ftw[0-9]*-br' "$WORK/netns_run.txt" | head -1 | sed 's/bridge in //; s/-br$//' || true)
if [ -n "$prefix" ]; then
  left=$(ip netns list 2> /dev/null | awk '{print $1}' | grep "^$prefix-" || true)
  [ -z "$left" ] || fail "namespaces left behind: $(echo $left)"
fi
if [ -f "$w" ]; then
  for ns in $(json "$w" "' '.join(h['netns'] for h in d['hosts'])"); do
    [ ! -e "/run/netns/$ns" ] || fail "namespace $ns left behind"
    [ ! -e "/run/netns/${ns%-*}-br" ] || fail "bridge namespace ${ns%-*}-br left behind"
  done
  for pid in $(awk '{print $2}' "$WORK/run/logs/pids.txt"); do
    ! kill -0 "$pid" 2> /dev/null || fail "process $pid of the run is still alive"
  done
fi
ip -o -4 addr show | grep ' 10\.231\.' && fail "a 10.231.0.0/16 address is on a root-namespace interface"
[ $rc = 0 ] || fail "netns_run.sh failed (exit $rc)"
[ -f "$w" ] && [ -f "$s" ] || fail "no wire.json or summary.json in $WORK/run"

[ "$(json "$s" "d['completed']")" = True ] || fail "the run did not complete"
[ "$(json "$s" "d['steps']")" = $STEPS ] || fail "steps = $(json "$s" "d['steps']"), expected $STEPS"
[ "$(json "$s" "d['agents_final']")" = $AGENTS ] || fail "agents_final = $(json "$s" "d['agents_final']")"
[ "$(json "$s" "d['neighbour_misses']")" = 0 ] || fail "neighbour_misses = $(json "$s" "d['neighbour_misses']")"
[ "$(json "$w" "len(d['hosts'])")" = $((AGENTS + 1)) ] || fail "wire.json has $(json "$w" "len(d['hosts'])") hosts"
# Every host sent and received something on its interface.
[ "$(json "$w" "all(h[k] > 0 for h in d['hosts'] for k in ('rx_bytes', 'tx_bytes', 'rx_packets', 'tx_packets'))")" = True ] ||
  fail "a host with no traffic: $(json "$w" "[(h['name'], h['rx_bytes'], h['tx_bytes']) for h in d['hosts']]")"
wire=$(json "$w" "d['wire_bytes_rx_per_agent_step']")
payload=$(json "$s" "d['bytes_rx_per_agent_step']")
[ "$(json "$w" "d['wire_bytes_rx_per_agent_step'] >= $payload > 0")" = True ] ||
  fail "wire bytes received per agent per step $wire < payload $payload"
wire_tx=$(json "$w" "d['wire_bytes_tx_per_agent_step']")
payload_tx=$(json "$s" "d['bytes_tx_per_agent_step']")
[ "$(json "$w" "d['wire_bytes_tx_per_agent_step'] >= $payload_tx > 0")" = True ] ||
  fail "wire bytes sent per agent per step $wire_tx < payload $payload_tx"
echo "PASS: $AGENTS agents in namespaces, $STEPS steps, 0 misses; per agent per step received $wire wire bytes" \
  ">= $payload payload bytes, sent $wire_tx >= $payload_tx ($DDS); no namespace left"
