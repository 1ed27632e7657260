#!/usr/bin/env bash
# A lock-step run spread over three "hosts" (network namespaces, see
# cluster_lib.sh) gives exactly the trajectories of `flocktrack sim`, with 0
# neighbour misses, and not one packet of it is seen outside the cluster.
#
#   lockstep_cluster.sh VENDOR LAW DOMAIN [AGENTS] [STEPS]
#
# The world runs on host w, the agents alternate between hosts a and b; each
# process is flocktrack-world / flocktrack-agent started directly, with the
# network set as on real hosts:
#   FLOCKTRACK_DDS_INTERFACE  the host's own address
#   fastdds:    FLOCKTRACK_FASTDDS_DISCOVERY_SERVER=198.18.0.1:<port> (a
#               fast-discovery-server on host w, port 7400 + 700 d + 698) and
#               a participant-index lock folder per host (id_dir), as on
#               separate machines
#   cyclonedds: FLOCKTRACK_DDS_PEERS=198.18.0.1,198.18.0.2,198.18.0.3
# Leaves in $WORK: sim/, run/ (the world's results, logs/), wire.csv (eth0
# counters of each host before and after), measure.txt (one line with the
# headline numbers). MH_FASTDDS_DISCOVERY=peers: Fast DDS with
# FLOCKTRACK_DDS_PEERS instead of the server (docs/multihost.md §1: it
# reaches only the first 4 participant indices of a remote host).
# Needs root (ip netns) and tcpdump; exits 77 without.
# Env: BIN, SRC, WORK (set by CTest).
set -euo pipefail
trap 'echo "FAIL: line $LINENO: $BASH_COMMAND exited $?" >&2' ERR
HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
VENDOR=$1 LAW=$2 DOMAIN=$3 AGENTS=${4:-20} STEPS=${5:-200}
: "${BIN:?}" "${SRC:?}" "${WORK:?}"
SCENARIO=${MH_SCENARIO:-$SRC/scenarios/sine.pbtxt}
JOIN_TIMEOUT=${MH_JOIN_TIMEOUT:-120}
RUN_TIMEOUT=${MH_RUN_TIMEOUT:-900}
FASTDDS_DISCOVERY=${MH_FASTDDS_DISCOVERY:-server}

skip() { echo "SKIP: $*"; exit 77; }
fail() { echo "FAIL: $*" >&2; exit 1; }
[ "$(id -u)" -eq 0 ] || skip "needs root (ip netns)"
command -v ip >/dev/null || skip "iproute2 not installed"
command -v tcpdump >/dev/null || skip "tcpdump not installed (scripts/setup.sh)"
[ "$VENDOR" != fastdds ] || [ -x /usr/bin/fast-discovery-server ] || skip "fast-discovery-server not installed"

# shellcheck source=cluster_lib.sh
source "$HERE/cluster_lib.sh"
json() { /usr/bin/python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print($2)" "$1"; }

rm -rf "$WORK"
mkdir -p "$WORK/run/logs"
LOGS=$WORK/run/logs
MH_PID_LOG=$LOGS/pids.txt
CAPTURE_PID=

teardown() {
  local rc=$?
  set +e
  trap - EXIT INT TERM
  [ -n "$CAPTURE_PID" ] && { kill -TERM "$CAPTURE_PID" 2>/dev/null; wait "$CAPTURE_PID" 2>/dev/null; }
  mh_cluster_down
  exit "$rc"
}
trap teardown EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

timeout 300 "$BIN/flocktrack" sim --scenario "$SCENARIO" --law "$LAW" --agents "$AGENTS" --steps "$STEPS" \
  --out "$WORK/sim" >/dev/null

mh_cluster_up || fail "cannot build the namespace cluster"
mh_check_isolation || fail "cluster not isolated"

# Everything the root namespace sees of the cluster's addresses (it should
# see nothing: the hosts have no route out and the bridge is not here).
tcpdump -i any -n -p -l "net 198.18.0.0/15" >"$WORK/root-capture.txt" 2>"$WORK/root-capture.err" &
CAPTURE_PID=$!
# And every frame through the switch's ports (a capture on br0 itself would
# see only flooded frames, not the ones it forwards port to port), to check
# that it is the run's UDP between cluster addresses, or ARP.
ip netns exec "$MH_NS_s" tcpdump -i any -n -p -l >"$WORK/bridge-capture.txt" 2>"$WORK/bridge-capture.err" &
MH_PIDS+=("$!")
BRIDGE_CAPTURE_PID=$!
sleep 1

peers="$MH_ADDR_w,$MH_ADDR_a,$MH_ADDR_b"
net_env() {  # HOST: the environment of a process on that host
  local h=$1
  printf '%s\n' "FLOCKTRACK_DDS_INTERFACE=$(mh_addr "$h")" "FLOCKTRACK_DDS_MULTICAST=0"
  if [ "$VENDOR" = fastdds ] && [ "$FASTDDS_DISCOVERY" = peers ]; then
    mkdir -p "$WORK/locks-$h"
    printf '%s\n' "FLOCKTRACK_DDS_PEERS=$peers" "FLOCKTRACK_FASTDDS_TUNING=id_dir=$WORK/locks-$h"
  elif [ "$VENDOR" = fastdds ]; then
    mkdir -p "$WORK/locks-$h"
    printf '%s\n' "FLOCKTRACK_FASTDDS_DISCOVERY_SERVER=$MH_ADDR_w:$DS_PORT" \
      "FLOCKTRACK_FASTDDS_TUNING=id_dir=$WORK/locks-$h"
  else
    printf '%s\n' "FLOCKTRACK_DDS_PEERS=$peers"
  fi
}
DS_PORT=$((7400 + 700 * DOMAIN + 698))

: >"$WORK/wire.csv"
mh_wire_counters "$WORK/wire.csv" before

if [ "$VENDOR" = fastdds ] && [ "$FASTDDS_DISCOVERY" = server ]; then
  # The world host's discovery server: UDPv4 on its address only, no SHM.
  cat >"$WORK/ds.xml" <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors><transport_descriptor>
      <transport_id>udp</transport_id><type>UDPv4</type>
      <interfaceWhiteList><address>$MH_ADDR_w</address></interfaceWhiteList>
    </transport_descriptor></transport_descriptors>
    <participant profile_name="server" is_default_profile="true"><rtps>
      <userTransports><transport_id>udp</transport_id></userTransports>
      <useBuiltinTransports>false</useBuiltinTransports>
      <defaultUnicastLocatorList><locator><udpv4><address>$MH_ADDR_w</address><port>$((DS_PORT + 1))</port></udpv4></locator></defaultUnicastLocatorList>
      <builtin>
        <discovery_config><discoveryProtocol>SERVER</discoveryProtocol></discovery_config>
        <metatrafficUnicastLocatorList><locator><udpv4><address>$MH_ADDR_w</address><port>$DS_PORT</port></udpv4></locator></metatrafficUnicastLocatorList>
      </builtin>
    </rtps></participant>
  </profiles>
</dds>
EOF
  mh_spawn discovery-server w "$LOGS/discovery-server.log" \
    /usr/bin/fast-discovery-server -i 0 -l "$MH_ADDR_w" -p "$DS_PORT" -x "$WORK/ds.xml"
  for _ in $(seq 50); do
    mh_in w ss -uan | grep -q "$MH_ADDR_w:$DS_PORT " && break
    sleep 0.2
  done
  mh_in w ss -uan | grep -q "$MH_ADDR_w:$DS_PORT " || fail "discovery server not listening on $MH_ADDR_w:$DS_PORT"
fi

mapfile -t world_env < <(net_env w)
mh_spawn world w "$LOGS/world.log" env "${world_env[@]}" "$BIN/flocktrack-world" \
  --scenario "$SCENARIO" --law "$LAW" --agents "$AGENTS" --steps "$STEPS" --out "$WORK/run" \
  --dds "$VENDOR" --domain "$DOMAIN" --max-participants $((AGENTS + 10)) --join-timeout "$JOIN_TIMEOUT" --progress
WORLD_PID=$MH_LAST_PID
AGENT_PIDS=()
start=$SECONDS
for i in $(seq 0 $((AGENTS - 1))); do
  if [ $((i % 2)) -eq 0 ]; then h=a; else h=b; fi
  mapfile -t agent_env < <(net_env "$h")
  mh_spawn "agent-$i" "$h" "$LOGS/agent-$i.log" env "${agent_env[@]}" "$BIN/flocktrack-agent" \
    --dds "$VENDOR" --domain "$DOMAIN" --max-participants $((AGENTS + 10)) --join-timeout "$JOIN_TIMEOUT"
  AGENT_PIDS+=("$MH_LAST_PID")
  sleep 0.01
done

# The world ends the run; bounded wait (count and time).
world_rc=0
end=$((SECONDS + RUN_TIMEOUT))
mid_step=
while kill -0 "$WORLD_PID" 2>/dev/null && [ "$SECONDS" -lt "$end" ]; do
  # Counters once half the steps are done: the steady state, without discovery.
  if [ -z "$mid_step" ]; then
    step=$(grep '^progress ' "$LOGS/world.log" | tail -n 1 | awk '{print $2}' || true)
    if [ -n "$step" ] && [ "$step" -ge $((STEPS / 2)) ]; then
      mid_step=$step
      mh_wire_counters "$WORK/wire.csv" "mid"
    fi
  fi
  sleep 0.2
done
if kill -0 "$WORLD_PID" 2>/dev/null; then
  tail -5 "$LOGS/world.log" >&2
  fail "world still running after ${RUN_TIMEOUT}s"
fi
wait "$WORLD_PID" || world_rc=$?
wall=$((SECONDS - start))
for pid in "${AGENT_PIDS[@]}"; do
  end=$((SECONDS + 30))
  while kill -0 "$pid" 2>/dev/null && [ "$SECONDS" -lt "$end" ]; do sleep 0.2; done
done
bad_agents=0
for pid in "${AGENT_PIDS[@]}"; do
  if kill -0 "$pid" 2>/dev/null; then bad_agents=$((bad_agents + 1)); continue; fi
  wait "$pid" || bad_agents=$((bad_agents + 1))
done
mh_wire_counters "$WORK/wire.csv" after
[ -n "$mid_step" ] || mh_wire_counters "$WORK/wire.csv" "mid"
echo "mid_step=${mid_step:-$STEPS}" >"$WORK/mid_step.txt"
sleep 1
kill -TERM "$CAPTURE_PID" 2>/dev/null || true
wait "$CAPTURE_PID" 2>/dev/null || true
CAPTURE_PID=
kill -TERM "$BRIDGE_CAPTURE_PID" 2>/dev/null || true
wait "$BRIDGE_CAPTURE_PID" 2>/dev/null || true

[ "$world_rc" -eq 0 ] || fail "world exited $world_rc: $(tail -5 "$LOGS/world.log")"
[ "$bad_agents" -eq 0 ] || fail "$bad_agents agents did not exit 0 (logs in $LOGS)"
[ "$(json "$WORK/run/summary.json" "d['completed']")" = True ] || fail "run not completed"
misses=$(json "$WORK/run/summary.json" "d['neighbour_misses']")
[ "$misses" = 0 ] || fail "neighbour_misses = $misses"
cmp "$WORK/sim/final_state.csv" "$WORK/run/final_state.csv" || fail "final_state.csv differs from flocktrack sim"
cmp "$WORK/sim/metrics.csv" "$WORK/run/metrics.csv" || fail "metrics.csv differs from flocktrack sim"

# Isolation after the run: still nothing in the root namespace, and the root
# namespace's capture saw no packet of the cluster.
mh_check_isolation || fail "cluster not isolated after the run"
root_seen=$(grep -c . "$WORK/root-capture.txt" || true)
[ "$root_seen" = 0 ] || fail "the root namespace saw $root_seen packets of 198.18.0.0/15: $(head -3 "$WORK/root-capture.txt")"
grep -q "listening on" "$WORK/root-capture.err" || fail "root capture did not start: $(cat "$WORK/root-capture.err")"
# Every frame through the switch: UDP between cluster hosts (or fragments of
# large datagrams, which carry no ports), ICMP between them (port
# unreachable: a datagram to a process that has just exited), ARP, or the
# IGMP report the unaddressed bridge device itself sends when it comes up
# (source 0.0.0.0).
allowed='( ARP, | IP 198\.18\.0\.[123](\.[0-9]+)? > 198\.18\.0\.[123](\.[0-9]+)?: (UDP|udp|ip-proto-17|ICMP)| IP 0\.0\.0\.0 > 224\.0\.0\.22: igmp)'
frames=$(grep -c . "$WORK/bridge-capture.txt" || true)
[ "$frames" -gt 100 ] || fail "only $frames frames crossed the switch: the capture did not see the run"
foreign=$(grep . "$WORK/bridge-capture.txt" | grep -vcE "$allowed" || true)
[ "$foreign" = 0 ] || fail "$foreign frames through the switch are not the cluster's UDP/ARP: $(grep . "$WORK/bridge-capture.txt" | grep -vE "$allowed" | head -3)"

# Measurements: bytes each host put on / took off the bridge during the run.
# Whole run (discovery included) and the second half (from the step the
# "mid" counters were read at to the end, per step).
measure=$(/usr/bin/python3 - "$WORK/wire.csv" "$WORK/run/load.csv" "$WORK/run/summary.json" "$STEPS" \
  "${mid_step:-$STEPS}" <<'PY'
import csv, json, sys
rows = {}
for label, host, rx, tx, rxp, txp in csv.reader(open(sys.argv[1])):
    rows[(label, host)] = (int(rx), int(tx), int(rxp), int(txp))
steps, mid = int(sys.argv[4]), int(sys.argv[5])
parts = []
for h in "wab":
    b, m, a = rows[("before", h)], rows[("mid", h)], rows[("after", h)]
    rx, tx = a[0] - b[0], a[1] - b[1]
    left = max(steps - mid, 1)
    parts.append(f"{h}: tx {tx/1e6:.2f} MB rx {rx/1e6:.2f} MB, 2nd half {(a[1]-m[1])/left/1e3:.1f}/{(a[0]-m[0])/left/1e3:.1f} kB/step")
load = list(csv.DictReader(open(sys.argv[2])))
steady = load[len(load)//2:]
def mean(k): return sum(float(r[k]) for r in steady) / len(steady)
s = json.load(open(sys.argv[3]))
print("; ".join(parts) + f"; load.csv 2nd half: agent tx_bytes {mean('tx_bytes_mean'):.0f} B/step, "
      f"state_rx {mean('state_rx_mean'):.2f}/step, world tx {mean('world_tx_bytes'):.0f} B/step; "
      f"steps/s {s.get('steps_per_s', 0):.1f}")
PY
)
echo "$VENDOR $LAW $AGENTS x $STEPS: $measure" | tee "$WORK/measure.txt"
echo "PASS: $VENDOR, $LAW, $AGENTS agents x $STEPS steps over 3 namespace hosts (world on w, agents on a/b)," \
  "bit-identical to flocktrack sim, 0 misses, no packet outside the cluster; wall ${wall}s"
