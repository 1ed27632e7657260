#!/usr/bin/env bash
# bench/load/netns_run.sh: one distributed flocktrack run with the world and
# every agent in its own network namespace ("host"), and the bytes that
# crossed each host's interface, DDS overhead included (docs/wire-bytes.md).
#
# The harness creates everything it uses and removes it on exit:
#   <p>-br       a namespace holding the Linux bridge br0 and one veth end per host
#   <p>-w        the world's host, <p>-a<i> agent i's host (i = 0..N-1)
# where <p> = ftw<pid of this script>. Each host has `lo` and `ft0` (its end
# of the veth pair), IPv6 off, one address from 10.231.0.0/16. No interface of
# the root namespace is touched: nothing can reach eth0.
#
# Each process runs with FLOCKTRACK_DDS_INTERFACE=<its host's address>, so DDS
# binds only there, and discovers by unicast (no multicast):
#   fastdds, --discovery peers (default): FLOCKTRACK_DDS_PEERS = every host's
#       address:port of participant index 0 (each host claims index 0 from its
#       own lock folder);
#   fastdds, --discovery server: /usr/bin/fast-discovery-server in the world's
#       host (UDPv4 on the world's address only, the XML of
#       transport/fastdds/src/discovery_server.cpp), clients through
#       FLOCKTRACK_FASTDDS_DISCOVERY_SERVER;
#   cyclonedds: FLOCKTRACK_DDS_PEERS = every host's address.
#
# Before and after the run it reads rx/tx bytes and packets of ft0 inside each
# host (/sys/class/net/ft0/statistics), and once more from the bridge side
# during the stepping (the "steady" window, without discovery and join), and
# writes DIR/wire.json next to the world's DIR/summary.json. Logs: DIR/logs.
set -uo pipefail

PROG=netns_run.sh
HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
REPO=$(cd "$HERE/../.." && pwd)

usage() {
  cat <<EOF
usage: bench/load/netns_run.sh --agents N --law L --steps K --dds VENDOR --out DIR
                              [--build build] [--scenario scenarios/sine.pbtxt]
                              [--domain D] [--discovery peers|server] [--timeout S]
                              [--join-timeout S] [--stagger-ms MS]

Runs flocktrack-world and N flocktrack-agent processes, each in a network
namespace of its own joined by a bridge in another namespace (addresses from
10.231.0.0/16, inside those namespaces only), and writes DIR/wire.json: bytes
and packets in and out of every host's interface, and per agent per step.
Must run as root. Tears every namespace and process down on exit.

  --agents N          number of agent processes (hosts), 1..2000
  --law L             nocom, single, multi or consensus
  --steps K           steps of the run
  --dds VENDOR        fastdds or cyclonedds (world and agents)
  --out DIR           output folder (the world's outputs, wire.json, logs/)
  --build DIR         build folder with bin/flocktrack-world and bin/flocktrack-agent (default: build)
  --scenario FILE     scenario (default: scenarios/sine.pbtxt)
  --domain D          DDS domain id, 0..82 (default: 0; every run has its own network)
  --discovery MODE    fastdds only: peers (unicast peer list, default) or server
                      (fast-discovery-server in the world's host)
  --timeout S         give up on the world after S seconds (default: 900)
  --join-timeout S    the world's and agents' join timeout (default: 120)
  --stagger-ms MS     pause between agent starts (default: 10)
  --help              show this help
EOF
}

die() { echo "$PROG: $*" >&2; exit 2; }
log() { echo "$PROG: $*" >&2; }

AGENTS="" LAW="" STEPS="" DDS="" OUT="" BUILD=build SCENARIO=scenarios/sine.pbtxt DOMAIN=0
DISCOVERY=peers TIMEOUT=900 JOIN_TIMEOUT=120 STAGGER_MS=10
while [ $# -gt 0 ]; do
  case "$1" in
    --help|-h) usage; exit 0 ;;
    --agents|--law|--steps|--dds|--out|--build|--scenario|--domain|--discovery|--timeout|--join-timeout|--stagger-ms)
      [ $# -ge 2 ] || die "$1 needs a value (see --help)"
      v=$2
      case "$1" in
        --agents) AGENTS=$v ;; --law) LAW=$v ;; --steps) STEPS=$v ;; --dds) DDS=$v ;; --out) OUT=$v ;;
        --build) BUILD=$v ;; --scenario) SCENARIO=$v ;; --domain) DOMAIN=$v ;; --discovery) DISCOVERY=$v ;;
        --timeout) TIMEOUT=$v ;; --join-timeout) JOIN_TIMEOUT=$v ;; --stagger-ms) STAGGER_MS=$v ;;
      esac
      shift 2 ;;
    *) die "unknown argument '$1' (see --help)" ;;
  esac
done

is_int() { [[ "$1" =~ ^[0-9]+$ ]]; }
[ -n "$AGENTS" ] || die "--agents N is required (see --help)"
[ -n "$LAW" ] || die "--law L is required (see --help)"
[ -n "$STEPS" ] || die "--steps K is required (see --help)"
[ -n "$DDS" ] || die "--dds VENDOR is required (see --help)"
[ -n "$OUT" ] || die "--out DIR is required (see --help)"
is_int "$AGENTS" && [ "$AGENTS" -ge 1 ] && [ "$AGENTS" -le 2000 ] || die "--agents must be 1..2000, got '$AGENTS'"
is_int "$STEPS" && [ "$STEPS" -ge 1 ] || die "--steps must be a positive integer, got '$STEPS'"
# The project's port plan (domain_ports.hpp): domains 0..82 keep every port below 65536.
is_int "$DOMAIN" && [ "$DOMAIN" -le 82 ] || die "--domain must be 0..82, got '$DOMAIN'"
is_int "$TIMEOUT" && [ "$TIMEOUT" -ge 1 ] || die "--timeout must be a positive number of seconds, got '$TIMEOUT'"
is_int "$JOIN_TIMEOUT" && [ "$JOIN_TIMEOUT" -ge 1 ] || die "--join-timeout must be a positive integer, got '$JOIN_TIMEOUT'"
is_int "$STAGGER_MS" || die "--stagger-ms must be a non-negative integer, got '$STAGGER_MS'"
case "$LAW" in nocom|single|multi|consensus) ;; *) die "--law must be nocom, single, multi or consensus, got '$LAW'" ;; esac
case "$DDS" in fastdds|cyclonedds) ;; *) die "--dds must be fastdds or cyclonedds, got '$DDS'" ;; esac
case "$DISCOVERY" in
  peers) ;;
  server) [ "$DDS" = fastdds ] || die "--discovery server is Fast DDS only (Cyclone uses the peer list)" ;;
  *) die "--discovery must be peers or server, got '$DISCOVERY'" ;;
esac

# Relative paths: from the current folder, else from the repository.
resolve() { if [ -e "$1" ] || [[ "$1" = /* ]]; then echo "$1"; else echo "$REPO/$1"; fi; }
BUILD=$(resolve "$BUILD")
SCENARIO=$(resolve "$SCENARIO")
WORLD_EXE=$BUILD/bin/flocktrack-world
AGENT_EXE=$BUILD/bin/flocktrack-agent
[ -x "$WORLD_EXE" ] || die "$WORLD_EXE not found (build first, or pass --build DIR)"
[ -x "$AGENT_EXE" ] || die "$AGENT_EXE not found (build first, or pass --build DIR)"
[ -f "$SCENARIO" ] || die "scenario $SCENARIO not found"
"$AGENT_EXE" --help 2>/dev/null | grep -q "$DDS" ||
  die "$AGENT_EXE is not built with $DDS (its --help lists: $("$AGENT_EXE" --help 2>/dev/null | sed -n 's/.*DDS backend: \([^(]*\).*/\1/p'))"
[ "$(id -u)" = 0 ] || die "must run as root (it creates network namespaces)"
command -v ip > /dev/null || die "ip (iproute2) not found"
command -v python3 > /dev/null || die "python3 not found"
if [ "$DISCOVERY" = server ]; then
  [ -x /usr/bin/fast-discovery-server ] || die "/usr/bin/fast-discovery-server not found (apt install fastdds-tools)"
fi
mkdir -p "$OUT/logs" || die "cannot create $OUT/logs"
OUT=$(cd "$OUT" && pwd)
LOGS=$OUT/logs
rm -f "$OUT/wire.json" "$OUT/summary.json"

# ---- teardown (always) -------------------------------------------------------
P=ftw$$
BR=$P-br
NAMESPACES=()  # every namespace this run created, bridge last
PIDS=()        # every process this run started
TMPD=$(mktemp -d /tmp/flocktrack-netns.XXXXXX)

stop_pids() {  # SIGTERM, up to 3 s, SIGKILL; only our own PIDs
  local pid alive t
  [ ${#PIDS[@]} -gt 0 ] || return 0
  for pid in "${PIDS[@]}"; do kill -TERM "$pid" 2> /dev/null; done
  for t in $(seq 30); do
    alive=0
    for pid in "${PIDS[@]}"; do kill -0 "$pid" 2> /dev/null && alive=1; done
    [ $alive = 0 ] && break
    sleep 0.1
  done
  for pid in "${PIDS[@]}"; do kill -KILL "$pid" 2> /dev/null; done
  for pid in "${PIDS[@]}"; do wait "$pid" 2> /dev/null; done
  return 0
}

cleanup() {
  local rc=$? ns pid
  trap - EXIT INT TERM HUP
  stop_pids
  # Anything else still inside our namespaces (a child of a child): by PID too.
  for ns in "${NAMESPACES[@]}"; do
    for pid in $(ip netns pids "$ns" 2> /dev/null); do kill -KILL "$pid" 2> /dev/null; done
  done
  for ns in "${NAMESPACES[@]}"; do ip netns delete "$ns" 2> /dev/null; done
  for ns in "${NAMESPACES[@]}"; do
    [ -e "/run/netns/$ns" ] && log "WARNING: could not delete namespace $ns"
  done
  rm -rf "$TMPD"
  exit $rc
}
trap cleanup EXIT
trap 'log "interrupted"; exit 130' INT
trap 'log "terminated"; exit 143' TERM HUP

# ---- the network -------------------------------------------------------------
# Host h: 0 = world, 1..N = agent h-1. Addresses 10.231.x.y, y in 1..250.
H=$((AGENTS + 1))
addr() { echo "10.231.$(($1 / 250)).$(($1 % 250 + 1))"; }
host_ns() { if [ "$1" = 0 ]; then echo "$P-w"; else echo "$P-a$(($1 - 1))"; fi; }
host_name() { if [ "$1" = 0 ]; then echo world; else echo "agent-$(($1 - 1))"; fi; }
bridge_port() { if [ "$1" = 0 ]; then echo vw; else echo "va$(($1 - 1))"; fi; }
IFACE=ft0

setup_started=$(date +%s)
# Three batches and one exec per host (ip is slow to start on a loaded machine).
for ((h = 0; h < H; h++)); do
  [ -e "/run/netns/$(host_ns $h)" ] && die "namespace $(host_ns $h) already exists (a stale run of this PID?); delete it first"
done
ip netns add "$BR" || die "cannot create namespace $BR"
NAMESPACES+=("$BR")
for ((h = 0; h < H; h++)); do echo "netns add $(host_ns $h)"; done > "$TMPD/netns.batch"
ip -force -batch "$TMPD/netns.batch" > "$TMPD/netns.err" 2>&1
for ((h = 0; h < H; h++)); do  # none existed before: whatever exists now is ours
  [ -e "/run/netns/$(host_ns $h)" ] && NAMESPACES=("$(host_ns $h)" "${NAMESPACES[@]}")
done
[ ${#NAMESPACES[@]} = $((H + 1)) ] || die "cannot create the host namespaces: $(head -3 "$TMPD/netns.err")"
{
  echo "link add br0 type bridge"
  echo "link set br0 up"
  echo "link set lo up"
  for ((h = 0; h < H; h++)); do
    echo "link add $(bridge_port $h) type veth peer name $IFACE netns $(host_ns $h)"
    echo "link set $(bridge_port $h) master br0 up"
  done
} > "$TMPD/bridge.batch"
ip netns exec "$BR" sh -c 'echo 1 > /proc/sys/net/ipv6/conf/all/disable_ipv6; echo 1 > /proc/sys/net/ipv6/conf/default/disable_ipv6' 2> /dev/null
ip -n "$BR" -batch "$TMPD/bridge.batch" > "$TMPD/bridge.err" 2>&1 ||
  die "cannot build the bridge and veth pairs in $BR: $(head -3 "$TMPD/bridge.err")"
for ((h = 0; h < H; h++)); do
  # IPv6 off on ft0 before it is up: no router solicitations or DAD on the counters.
  ip netns exec "$(host_ns $h)" sh -c "
    echo 1 > /proc/sys/net/ipv6/conf/$IFACE/disable_ipv6 2> /dev/null
    ip addr add $(addr $h)/16 dev $IFACE && ip link set $IFACE up && ip link set lo up" ||
    die "cannot configure $IFACE in $(host_ns $h)"
done
# Hygiene: the root namespace has none of our addresses, and a host sees only lo and ft0.
ip -o -4 addr show | grep -q ' 10\.231\.' && die "an address of 10.231.0.0/16 is on a root-namespace interface; refusing to run"
[ "$(ip -n "$(host_ns 0)" -o link show | awk -F': ' '{print $2}' | sed 's/@.*//' | sort | tr '\n' ' ')" = "ft0 lo " ] ||
  die "host $(host_ns 0) has unexpected interfaces"
log "$H hosts in namespaces $P-{w,a0..a$((AGENTS - 1))}, bridge in $BR (set up in $(($(date +%s) - setup_started)) s)"

# ---- discovery ---------------------------------------------------------------
# Fast DDS: every participant claims index 0 in a lock folder of its host, so
# its metatraffic port is 7400 + 700 d + 10 (domain_ports.hpp: 7400 + 700 d
# + offset 10 + 2 index).
META_PORT=$((7410 + 700 * DOMAIN))
PEERS=""
for ((h = 0; h < H; h++)); do
  if [ "$DDS" = fastdds ]; then p="$(addr $h):$META_PORT"; else p="$(addr $h)"; fi
  PEERS="${PEERS:+$PEERS,}$p"
done
DS_ENV=()
if [ "$DISCOVERY" = server ]; then
  a=$(addr 0) xml=$LOGS/discovery-server.xml
  # Replicates server_xml() of transport/fastdds/src/discovery_server.cpp: UDPv4 only, no SHM.
  cat > "$xml" <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>flocktrack_udp</transport_id>
        <type>UDPv4</type>
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
        <interfaceWhiteList><address>$a</address></interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="flocktrack_discovery_server" is_default_profile="true">
      <rtps>
        <userTransports><transport_id>flocktrack_udp</transport_id></userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <defaultUnicastLocatorList>
          <locator><udpv4><address>$a</address><port>11812</port></udpv4></locator>
        </defaultUnicastLocatorList>
        <builtin>
          <discovery_config><discoveryProtocol>SERVER</discoveryProtocol></discovery_config>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>$a</address><port>11811</port></udpv4></locator>
          </metatrafficUnicastLocatorList>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
EOF
  nice -n -10 ip netns exec "$(host_ns 0)" /usr/bin/fast-discovery-server -i 0 -l "$a" -p 11811 -x "$xml" \
    < /dev/null > "$LOGS/discovery-server.log" 2>&1 &
  PIDS+=($!)
  echo "discovery-server $!" > "$LOGS/pids.txt"
  sleep 0.3
  kill -0 "${PIDS[0]}" 2> /dev/null || die "fast-discovery-server exited at start; see $LOGS/discovery-server.log"
  DS_ENV=("FLOCKTRACK_FASTDDS_DISCOVERY_SERVER=$a:11811")
else
  : > "$LOGS/pids.txt"
fi

host_env() {  # the environment of host h's process
  local h=$1 ids="$TMPD/ids/$(host_name "$1")" tuning
  mkdir -p "$ids"
  tuning="id_dir=$ids"
  [ -n "${FLOCKTRACK_FASTDDS_TUNING:-}" ] && tuning="$FLOCKTRACK_FASTDDS_TUNING,$tuning"
  echo "FLOCKTRACK_DDS_INTERFACE=$(addr "$h")"
  echo "FLOCKTRACK_DDS_MULTICAST=0"
  echo "FLOCKTRACK_FASTDDS_TUNING=$tuning"
  [ "$DISCOVERY" = server ] && echo "${DS_ENV[0]}"
  [ "$DISCOVERY" = peers ] && echo "FLOCKTRACK_DDS_PEERS=$PEERS"
  return 0
}

# ---- counters ----------------------------------------------------------------
read_hosts() {  # read_hosts FILE: "name ns address rx_bytes tx_bytes rx_packets tx_packets", read inside each host
  local h ns s
  : > "$1"
  for ((h = 0; h < H; h++)); do
    ns=$(host_ns $h)
    s=/sys/class/net/$IFACE/statistics
    echo "$(host_name $h) $ns $(addr $h) $(ip netns exec "$ns" cat $s/rx_bytes $s/tx_bytes $s/rx_packets $s/tx_packets | tr '\n' ' ')" >> "$1"
  done
}
# The steady window: a sampler in the bridge namespace reads every bridge
# port's counters every 50 ms with the world's last progress step (its tx is
# the host's rx), one process for the whole run: logs/wire-series.txt.
cat > "$TMPD/sampler.py" <<'PY'
import os, sys, time
world_out, out_path = sys.argv[1], sys.argv[2]
ports = sorted(p for p in os.listdir("/sys/class/net") if p.startswith("v"))
names = ("tx_bytes", "rx_bytes", "tx_packets", "rx_packets")  # bridge side: tx = into the host
fds = [[os.open(f"/sys/class/net/{p}/statistics/{n}", os.O_RDONLY) for n in names] for p in ports]

def step():
    try:
        with open(world_out, "rb") as f:
            f.seek(0, 2)
            f.seek(max(0, f.tell() - 256))
            lines = f.read().split(b"\n")[:-1]  # the last piece is empty or incomplete
    except OSError:
        return -1
    for line in reversed(lines):
        w = line.split()
        if len(w) >= 4 and w[0] == b"progress":
            return int(w[1])
    return -1

with open(out_path, "w") as out:
    out.write("# time step " + " ".join(f"{p}:{n}" for p in ports for n in names) + "\n")
    while True:
        s1 = step()
        vals = [os.pread(fd, 32, 0).strip().decode() for row in fds for fd in row]
        if step() == s1:
            out.write(f"{time.monotonic():.3f} {s1} {' '.join(vals)}\n")
            out.flush()
        time.sleep(0.05)
PY
last_step() { tail -n 1 "$LOGS/world.out" 2> /dev/null | awk '$1 == "progress" {print $2}'; }

# ---- the run -----------------------------------------------------------------
read_hosts "$TMPD/before.txt"
: > "$LOGS/world.out"
ip netns exec "$BR" python3 "$TMPD/sampler.py" "$LOGS/world.out" "$LOGS/wire-series.txt" < /dev/null 2> "$LOGS/sampler.log" &
PIDS+=($!)
echo "sampler $!" >> "$LOGS/pids.txt"
started=$(date +%s)
log "$AGENTS agents, $LAW, $DDS ($DISCOVERY discovery) on domain $DOMAIN, $STEPS steps, logs in $LOGS"
env $(host_env 0) ip netns exec "$(host_ns 0)" "$WORLD_EXE" --scenario "$SCENARIO" --law "$LAW" --agents "$AGENTS" \
  --steps "$STEPS" --out "$OUT" --dds "$DDS" --domain "$DOMAIN" --max-participants $((AGENTS + 10)) \
  --join-timeout "$JOIN_TIMEOUT" --progress < /dev/null > "$LOGS/world.out" 2> "$LOGS/world.log" &
WORLD_PID=$!
PIDS+=($WORLD_PID)
AGENT_PIDS=()
STAGGER_S=$(awk -v ms="$STAGGER_MS" 'BEGIN { printf "%.3f", ms / 1000 }')
echo "world $WORLD_PID" >> "$LOGS/pids.txt"
for ((i = 0; i < AGENTS; i++)); do
  h=$((i + 1))
  env $(host_env $h) ip netns exec "$(host_ns $h)" "$AGENT_EXE" --dds "$DDS" --domain "$DOMAIN" \
    --max-participants $((AGENTS + 10)) --join-timeout "$JOIN_TIMEOUT" < /dev/null > "$LOGS/agent-$i.log" 2>&1 &
  PIDS+=($!)
  AGENT_PIDS+=($!)
  echo "agent-$i $!" >> "$LOGS/pids.txt"
  [ "$STAGGER_MS" -gt 0 ] && sleep "$STAGGER_S"
done

# Wait for the world (bounded by --timeout).
last_report=$started timed_out=0
while kill -0 "$WORLD_PID" 2> /dev/null; do
  now=$(date +%s)
  if [ $((now - started)) -ge "$TIMEOUT" ]; then timed_out=1; break; fi
  if [ $((now - last_report)) -ge 15 ]; then
    log "$((now - started)) s: step $(last_step)/$STEPS"
    last_report=$now
  fi
  sleep 0.2
done
WORLD_RC=0
if [ $timed_out = 1 ]; then
  log "the world did not finish within --timeout $TIMEOUT s (at step $(last_step)); stopping everything"
  WORLD_RC=124
else
  wait "$WORLD_PID"
  WORLD_RC=$?
fi
# Agents leave on the world's last status: give them 5 s, then stop the rest by PID.
for t in $(seq 50); do
  alive=0
  for pid in "${AGENT_PIDS[@]}"; do kill -0 "$pid" 2> /dev/null && alive=1; done
  [ $alive = 0 ] && break
  sleep 0.1
done
stop_pids
PIDS=()
wall=$(($(date +%s) - started))
read_hosts "$TMPD/after.txt"

# ---- wire.json ---------------------------------------------------------------
python3 - "$TMPD" "$OUT" "$AGENTS" "$LAW" "$STEPS" "$DDS" "$DISCOVERY" "$DOMAIN" "$WORLD_RC" "$wall" \
  "$LOGS/wire-series.txt" "$IFACE" <<'PY'
import json, os, sys
tmp, out, n, law, steps, dds, discovery, domain, world_rc, wall, series, iface = sys.argv[1:]
n, steps, domain, world_rc, wall = int(n), int(steps), int(domain), int(world_rc), int(wall)
KEYS = ("rx_bytes", "tx_bytes", "rx_packets", "tx_packets")

def hosts(path):
    rows = {}
    for line in open(path):
        f = line.split()
        rows[f[0]] = {"netns": f[1], "address": f[2], **{k: int(v) for k, v in zip(KEYS, f[3:7])}}
    return rows

before, after = hosts(os.path.join(tmp, "before.txt")), hosts(os.path.join(tmp, "after.txt"))
per_host = []
for name, b in before.items():
    a = after[name]
    per_host.append({"name": name, "netns": b["netns"], "address": b["address"], "interface": iface,
                     **{k: a[k] - b[k] for k in KEYS}})
summary_path = os.path.join(out, "summary.json")
summary = json.load(open(summary_path)) if os.path.exists(summary_path) else None
done_steps = int(summary["steps"]) if summary and "steps" in summary else steps
agents = [h for h in per_host if h["name"] != "world"]
world = next(h for h in per_host if h["name"] == "world")

def mean(xs):
    return sum(xs) / len(xs) if xs else float("nan")

def per_agent_step(key, rows, k):
    return mean([r[key] for r in rows]) / k if k > 0 else float("nan")

w = {
    "agents": n, "law": law, "steps": done_steps, "steps_requested": steps, "dds": dds,
    "discovery": discovery if dds == "fastdds" else "peers", "domain": domain,
    "world_exit_code": world_rc, "wall_s": wall, "interface": iface,
    "note": "bytes are Ethernet frames on each host's veth (UDP/IP/Ethernet headers, RTPS, discovery, "
            "heartbeats/acks, ARP) from before the first process started to after the last one stopped; "
            "rx = into the host",
    "wire_bytes_rx_per_agent_step": per_agent_step("rx_bytes", agents, done_steps),
    "wire_bytes_tx_per_agent_step": per_agent_step("tx_bytes", agents, done_steps),
    "wire_packets_rx_per_agent_step": per_agent_step("rx_packets", agents, done_steps),
    "wire_packets_tx_per_agent_step": per_agent_step("tx_packets", agents, done_steps),
    "world": {k: world[k] for k in KEYS},
    "agents_total": {k: sum(a[k] for a in agents) for k in KEYS},
    "hosts": per_host,
}
# Steady window: bridge-side samples between two steps of the stepping phase
# (no discovery, join or teardown): the first sample at step >= K/10 and the
# last one before step K.
samples = []
if os.path.exists(series):
    with open(series) as f:
        cols = f.readline().split()[3:]
        for line in f:
            v = line.split()
            if len(v) == len(cols) + 2:
                samples.append((int(v[1]), dict(zip(cols, map(int, v[2:])))))
lo = max(1, steps // 10)
first = next((s for s in samples if lo <= s[0] < steps), None)
last = next((s for s in reversed(samples) if s[0] < steps), None)
if first and last and last[0] > first[0]:
    k = last[0] - first[0]
    ports = sorted({c.split(":")[0] for c in cols})
    def delta(p, key):
        return last[1][f"{p}:{key}"] - first[1][f"{p}:{key}"]
    bridge_keys = {"rx_bytes": "tx_bytes", "tx_bytes": "rx_bytes", "rx_packets": "tx_packets", "tx_packets": "rx_packets"}
    ag = [{key: delta(p, bridge_keys[key]) for key in KEYS} for p in ports if p.startswith("va")]
    wd = {key: delta("vw", bridge_keys[key]) for key in KEYS}
    w["steady"] = {"from_step": first[0], "to_step": last[0],
                   "wire_bytes_rx_per_agent_step": per_agent_step("rx_bytes", ag, k),
                   "wire_bytes_tx_per_agent_step": per_agent_step("tx_bytes", ag, k),
                   "wire_packets_rx_per_agent_step": per_agent_step("rx_packets", ag, k),
                   "wire_packets_tx_per_agent_step": per_agent_step("tx_packets", ag, k),
                   "world_bytes_rx_per_step": wd["rx_bytes"] / k, "world_bytes_tx_per_step": wd["tx_bytes"] / k}
if summary:
    head = ("steps", "neighbour_misses", "bytes_rx_per_agent_step", "bytes_tx_per_agent_step",
            "samples_tx_per_agent_step", "neighbour_samples_rx_per_agent_step", "neighbour_samples_used_per_agent_step",
            "true_neighbours_per_agent_step", "discovery_events", "rejected_samples", "completed", "agents_final",
            "dropped_agents", "join_s", "stepping_s", "steps_per_s", "wall_s")
    w["summary"] = {k: summary[k] for k in head if k in summary}
    p = summary.get("bytes_rx_per_agent_step")
    if p:
        w["payload_bytes_rx_per_agent_step"] = p
        w["wire_over_payload_rx"] = w["wire_bytes_rx_per_agent_step"] / p
        if "steady" in w:
            w["steady"]["wire_over_payload_rx"] = w["steady"]["wire_bytes_rx_per_agent_step"] / p
    p = summary.get("bytes_tx_per_agent_step")
    if p:
        w["payload_bytes_tx_per_agent_step"] = p
else:
    w["summary"] = None
with open(os.path.join(out, "wire.json"), "w") as f:
    json.dump(w, f, indent=2)
    f.write("\n")
fmt = lambda x: f"{x:.0f}" if x == x else "nan"
line = (f"wire rx {fmt(w['wire_bytes_rx_per_agent_step'])} B, tx {fmt(w['wire_bytes_tx_per_agent_step'])} B "
        f"per agent per step")
if "payload_bytes_rx_per_agent_step" in w:
    line += f"; payload rx {fmt(w['payload_bytes_rx_per_agent_step'])} B (x{w['wire_over_payload_rx']:.1f})"
if "steady" in w:
    line += (f"; steady (steps {w['steady']['from_step']}-{w['steady']['to_step']}) "
             f"rx {fmt(w['steady']['wire_bytes_rx_per_agent_step'])} B")
print(f"netns_run.sh: {line}", file=sys.stderr)
PY
py_rc=$?
[ $py_rc = 0 ] || { log "could not write $OUT/wire.json"; exit 1; }
if [ "$WORLD_RC" != 0 ]; then
  log "the world failed (exit $WORLD_RC); see $LOGS/world.log"
  exit 1
fi
[ -f "$OUT/summary.json" ] || { log "the world wrote no summary.json"; exit 1; }
log "completed in $wall s -> $OUT/wire.json"
exit 0
