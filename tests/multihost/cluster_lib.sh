# shellcheck shell=bash
# A small "cluster" on this machine: three network namespaces as hosts,
# joined by a bridge, addresses from 198.18.0.0/15 (RFC 2544's range for
# network tests) inside those namespaces only.
#
#   host w  198.18.0.1  world (+ the Fast DDS discovery server)
#   host a  198.18.0.2  agents
#   host b  198.18.0.3  agents
#
# The bridge lives in a fourth namespace of its own (the "switch"), so the
# root namespace gets no interface, address, route or iptables rule at all
# (and br_netfilter / dockerd's FORWARD policy never see these frames). Each
# host has lo and one veth (eth0, MTU 1500), one link route and no default
# route; IPv6 is off so nothing but the run's IPv4 crosses the bridge.
# Processes started with mh_spawn also get the host's own host name.
#
# Source this file, then:
#   mh_cluster_up                 creates it (root needed)
#   mh_in HOST CMD...             runs CMD in host w|a|b (exec: same PID)
#   mh_spawn NAME HOST LOG CMD... starts CMD in HOST in the background; its PID
#                                 is MH_LAST_PID, kept for mh_cluster_down and
#                                 listed in MH_PID_LOG (if set)
#   mh_check_isolation            fails unless the root namespace holds no
#                                 198.18/15 address or route and each host
#                                 routes only to the cluster's subnet
#   mh_wire_counters FILE         appends "host,rx_bytes,tx_bytes,rx_packets,tx_packets"
#   mh_cluster_down               stops every spawned process by PID, deletes
#                                 the namespaces (and with them the veths and
#                                 the bridge); idempotent, safe in a trap
# Globals: MH_NS_<host> (namespace names), MH_ADDR_<host>, MH_PIDS.

MH_PREFIX=${MH_PREFIX:-ftmh$$}
MH_NS_w=${MH_PREFIX}w MH_NS_a=${MH_PREFIX}a MH_NS_b=${MH_PREFIX}b MH_NS_s=${MH_PREFIX}s
MH_ADDR_w=198.18.0.1 MH_ADDR_a=198.18.0.2 MH_ADDR_b=198.18.0.3
MH_SUBNET=198.18.0.0/24
MH_HOSTS="w a b"
MH_PIDS=()
MH_MADE=()

mh_ns() { local v=MH_NS_$1; printf '%s\n' "${!v}"; }
mh_addr() { local v=MH_ADDR_$1; printf '%s\n' "${!v}"; }

mh_cluster_up() {
  local h ns
  for ns in "$MH_NS_s" "$MH_NS_w" "$MH_NS_a" "$MH_NS_b"; do
    ip netns add "$ns" || return 1
    MH_MADE+=("$ns")
    ip -n "$ns" link set lo up || return 1
    ip netns exec "$ns" sysctl -qw net.ipv6.conf.all.disable_ipv6=1 net.ipv6.conf.default.disable_ipv6=1 || return 1
  done
  ip -n "$MH_NS_s" link add br0 type bridge || return 1
  ip -n "$MH_NS_s" link set br0 up || return 1
  for h in $MH_HOSTS; do
    ns=$(mh_ns "$h")
    # Both ends are created inside their namespaces: no veth ever appears
    # in the root namespace.
    ip -n "$MH_NS_s" link add "p$h" type veth peer name eth0 netns "$ns" || return 1
    ip -n "$MH_NS_s" link set "p$h" master br0 up || return 1
    ip -n "$ns" addr add "$(mh_addr "$h")/24" dev eth0 || return 1
    ip -n "$ns" link set eth0 up || return 1
  done
  # The hosts reach each other: host w hears a datagram from a and from b
  # (no ping in a minimal Debian; a UDP probe on the cluster's own port).
  ip netns exec "$MH_NS_w" /usr/bin/python3 -c '
import socket, sys
s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
s.bind((sys.argv[1], 5999)); s.settimeout(10)
seen = set()
while len(seen) < 2:
    seen.add(s.recvfrom(64)[1][0])
' "$MH_ADDR_w" &
  local listener=$! tries=0
  sleep 0.3
  while kill -0 "$listener" 2>/dev/null && [ "$tries" -lt 20 ]; do
    for h in a b; do
      ip netns exec "$(mh_ns "$h")" /usr/bin/python3 -c '
import socket, sys
socket.socket(socket.AF_INET, socket.SOCK_DGRAM).sendto(b"probe", (sys.argv[1], 5999))' "$MH_ADDR_w" 2>/dev/null || true
    done
    tries=$((tries + 1))
    sleep 0.3
  done
  wait "$listener" || { echo "mh_cluster_up: hosts a and b do not reach host w over the bridge" >&2; return 1; }
}

mh_in() { local ns; ns=$(mh_ns "$1"); shift; ip netns exec "$ns" "$@"; }

mh_spawn() {  # NAME HOST LOG CMD...
  local name=$1 host=$2 log=$3 ns
  shift 3
  ns=$(mh_ns "$host")
  # A UTS namespace too, so that each host has its own host name (the world
  # tells local agents from remote ones by it). Every step execs: $! is CMD.
  ip netns exec "$ns" unshare --uts -- /bin/bash -c 'hostname "$0" && exec "$@"' "$MH_PREFIX-$host" "$@" \
    >"$log" 2>&1 </dev/null &
  MH_PIDS+=("$!")
  MH_LAST_PID=$!
  echo "$name $host $!" >>"${MH_PID_LOG:-/dev/null}"
}

mh_check_isolation() {
  local bad h routes
  bad=$(ip -4 -o addr show | awk '{print $2, $4}' | grep -E ' 198\.(18|19)\.' || true)
  [ -z "$bad" ] || { echo "isolation: root namespace holds a 198.18.0.0/15 address: $bad" >&2; return 1; }
  bad=$(ip -4 route show table all | grep -E '(^| )198\.(18|19)\.' || true)
  [ -z "$bad" ] || { echo "isolation: root namespace routes to 198.18.0.0/15: $bad" >&2; return 1; }
  for h in $MH_HOSTS; do
    # Main table: the subnet's link route only (no default, no gateway).
    routes=$(ip -n "$(mh_ns "$h")" -4 route show table main)
    [ "$routes" = "$MH_SUBNET dev eth0 proto kernel scope link src $(mh_addr "$h") " ] ||
      [ "$routes" = "$MH_SUBNET dev eth0 proto kernel scope link src $(mh_addr "$h")" ] ||
      { echo "isolation: host $h has routes other than $MH_SUBNET on eth0: $routes" >&2; return 1; }
    bad=$(ip -n "$(mh_ns "$h")" -o link show | awk -F': ' '{print $2}' | sed 's/@.*//' | grep -vxE 'lo|eth0' || true)
    [ -z "$bad" ] || { echo "isolation: host $h has other interfaces: $bad" >&2; return 1; }
  done
}

# One line per host: its eth0 counters (what crossed the bridge from/to it).
mh_wire_counters() {  # FILE LABEL
  local h
  for h in $MH_HOSTS; do
    ip -n "$(mh_ns "$h")" -s -j link show eth0 | /usr/bin/python3 -c '
import json, sys
s = json.load(sys.stdin)[0]["stats64"]
rx, tx = s["rx"], s["tx"]
print(",".join(map(str, [sys.argv[1], sys.argv[2], rx["bytes"], tx["bytes"], rx["packets"], tx["packets"]])))
' "$2" "$h" >>"$1"
  done
}

mh_cluster_down() {
  local pid ns end
  for pid in "${MH_PIDS[@]}"; do kill -TERM "$pid" 2>/dev/null || true; done
  end=$((SECONDS + 10))
  for pid in "${MH_PIDS[@]}"; do
    while kill -0 "$pid" 2>/dev/null && [ "$SECONDS" -lt "$end" ]; do sleep 0.2; done
    kill -KILL "$pid" 2>/dev/null || true
    wait "$pid" 2>/dev/null || true
  done
  MH_PIDS=()
  for ns in "${MH_MADE[@]}"; do ip netns del "$ns" 2>/dev/null || true; done
  MH_MADE=()
}
