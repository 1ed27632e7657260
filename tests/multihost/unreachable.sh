#!/usr/bin/env bash
# A host that cannot be reached makes the processes that wait for it fail
# with a clear error within their timeout, never hang. On the namespace
# cluster (cluster_lib.sh), network set as in lockstep_cluster.sh:
#   1. agents-down: host b's link is down from the start; the world waits for
#      4 agents, 2 on host a (reachable), 2 on host b. The world must exit
#      non-zero within --join-timeout (+ slack), saying how many joined; b's
#      agents must exit non-zero within theirs.
#   2. world-down: the world host's link is down; an agent on host a must exit
#      non-zero within --join-timeout (+ slack), saying it found no world.
#   3. lost-mid-run: all 4 agents join, then host b's link goes down. The
#      world must drop b's agents (remote: --agent-timeout) and go on with
#      the others, or end; b's agents must give up on the silent world
#      (--world-timeout); nothing may still run after the bound.
#
#   unreachable.sh VENDOR DOMAIN
# Writes $WORK/unreachable.txt: case, process, exit code, seconds, last error.
# Env: BIN, SRC, WORK; MH_JOIN_TIMEOUT (10), MH_SLACK (20).
set -euo pipefail
trap 'echo "FAIL: line $LINENO: $BASH_COMMAND exited $?" >&2' ERR
HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
VENDOR=$1 DOMAIN=$2
: "${BIN:?}" "${SRC:?}" "${WORK:?}"
JOIN=${MH_JOIN_TIMEOUT:-10}
SLACK=${MH_SLACK:-20}
AGENT_TIMEOUT=${MH_AGENT_TIMEOUT:-5}
SCENARIO=$SRC/scenarios/sine.pbtxt

skip() { echo "SKIP: $*"; exit 77; }
fail() { echo "FAIL: $*" >&2; exit 1; }
[ "$(id -u)" -eq 0 ] || skip "needs root (ip netns)"
command -v ip >/dev/null || skip "iproute2 not installed"
[ "$VENDOR" != fastdds ] || [ -x /usr/bin/fast-discovery-server ] || skip "fast-discovery-server not installed"
# shellcheck source=cluster_lib.sh
source "$HERE/cluster_lib.sh"

rm -rf "$WORK"
mkdir -p "$WORK"
trap 'rc=$?; set +e; trap - EXIT; mh_cluster_down; exit $rc' EXIT
trap 'exit 130' INT
trap 'exit 143' TERM
DS_PORT=$((7400 + 700 * DOMAIN + 698))
peers="$MH_ADDR_w,$MH_ADDR_a,$MH_ADDR_b"

net_env() {  # HOST
  local h=$1
  printf '%s\n' "FLOCKTRACK_DDS_INTERFACE=$(mh_addr "$h")" "FLOCKTRACK_DDS_MULTICAST=0"
  if [ "$VENDOR" = fastdds ]; then
    mkdir -p "$CASE_DIR/locks-$h"
    printf '%s\n' "FLOCKTRACK_FASTDDS_DISCOVERY_SERVER=$MH_ADDR_w:$DS_PORT" "FLOCKTRACK_FASTDDS_TUNING=id_dir=$CASE_DIR/locks-$h"
  else
    printf '%s\n' "FLOCKTRACK_DDS_PEERS=$peers"
  fi
}

start_server() {
  [ "$VENDOR" = fastdds ] || return 0
  cat >"$CASE_DIR/ds.xml" <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles"><profiles>
  <transport_descriptors><transport_descriptor><transport_id>udp</transport_id><type>UDPv4</type>
    <interfaceWhiteList><address>$MH_ADDR_w</address></interfaceWhiteList></transport_descriptor></transport_descriptors>
  <participant profile_name="server" is_default_profile="true"><rtps>
    <userTransports><transport_id>udp</transport_id></userTransports><useBuiltinTransports>false</useBuiltinTransports>
    <defaultUnicastLocatorList><locator><udpv4><address>$MH_ADDR_w</address><port>$((DS_PORT + 1))</port></udpv4></locator></defaultUnicastLocatorList>
    <builtin><discovery_config><discoveryProtocol>SERVER</discoveryProtocol></discovery_config>
      <metatrafficUnicastLocatorList><locator><udpv4><address>$MH_ADDR_w</address><port>$DS_PORT</port></udpv4></locator></metatrafficUnicastLocatorList></builtin>
  </rtps></participant></profiles></dds>
EOF
  mh_spawn discovery-server w "$CASE_DIR/discovery-server.log" \
    /usr/bin/fast-discovery-server -i 0 -l "$MH_ADDR_w" -p "$DS_PORT" -x "$CASE_DIR/ds.xml"
  sleep 1
}

declare -A PID_OF=() START_OF=()
start_world() {  # AGENTS
  local -a env
  mapfile -t env < <(net_env w)
  mh_spawn world w "$CASE_DIR/world.log" env "${env[@]}" "$BIN/flocktrack-world" --scenario "$SCENARIO" \
    --law multi --agents "$1" --steps 300 --out "$CASE_DIR/run" --dds "$VENDOR" --domain "$DOMAIN" \
    --max-participants $(($1 + 10)) --join-timeout "$JOIN" --agent-timeout "$AGENT_TIMEOUT" --progress
  PID_OF[world]=$MH_LAST_PID START_OF[world]=$SECONDS
}
start_agent() {  # NAME HOST
  local -a env
  mapfile -t env < <(net_env "$2")
  mh_spawn "$1" "$2" "$CASE_DIR/$1.log" env "${env[@]}" "$BIN/flocktrack-agent" --dds "$VENDOR" \
    --domain "$DOMAIN" --max-participants 14 --join-timeout "$JOIN"
  PID_OF[$1]=$MH_LAST_PID START_OF[$1]=$SECONDS
}

# Waits (bounded) for the named processes together, so that each one's exit
# time is when it really ended (0.2 s resolution); records code and seconds.
# expect: "fail" (must exit non-zero) or "any".
finish() {  # CASE BOUND_SECONDS EXPECT NAME...
  local case=$1 bound=$2 expect=$3 name pid rc line end left
  shift 3
  declare -A took=()
  end=$((SECONDS + bound))
  while :; do
    left=0
    for name in "$@"; do
      [ -n "${took[$name]:-}" ] && continue
      if kill -0 "${PID_OF[$name]}" 2>/dev/null; then left=$((left + 1)); else took[$name]=$((SECONDS - START_OF[$name])); fi
    done
    [ "$left" -gt 0 ] && [ "$SECONDS" -lt "$end" ] || break
    sleep 0.2
  done
  for name in "$@"; do
    pid=${PID_OF[$name]}
    if [ -z "${took[$name]:-}" ]; then
      echo "$case $name still-running >${bound}s $(tail -n 1 "$CASE_DIR/$name.log")" | tee -a "$WORK/unreachable.txt"
      HUNG+=("$case/$name")
      continue
    fi
    rc=0; wait "$pid" || rc=$?
    # The process's own error lines (spdlog's [error], the vendors' start-up
    # complaints, the binaries' "flocktrack-...:" messages), else the end.
    line=$(grep -E '\[error\]|does not match|^flocktrack-(agent|world):|completed [0-9]+ steps' "$CASE_DIR/$name.log" |
      sed -E 's/^\[[^]]*\] \[flocktrack\] //' | tail -n 2 | tr '\n' ' ' || true)
    echo "$case $name exit=$rc ${took[$name]}s | $line" | tee -a "$WORK/unreachable.txt"
    if [ "$expect" = fail ] && [ "$rc" -eq 0 ]; then WRONG+=("$case/$name exited 0"); fi
  done
}

HUNG=() WRONG=()
: >"$WORK/unreachable.txt"

# ---- 1. agents-down
CASE_DIR=$WORK/agents-down; mkdir -p "$CASE_DIR"
mh_cluster_up || fail "cannot build the cluster"
ip -n "$MH_NS_b" link set eth0 down
start_server
start_world 4
for i in 0 1; do start_agent "a$i" a; done
for i in 0 1; do start_agent "b$i" b; done
finish agents-down $((JOIN + SLACK)) fail world b0 b1
finish agents-down "$SLACK" any a0 a1
mh_cluster_down

# ---- 2. world-down
CASE_DIR=$WORK/world-down; mkdir -p "$CASE_DIR"
mh_cluster_up || fail "cannot build the cluster"
start_server
start_world 1
ip -n "$MH_NS_w" link set eth0 down
start_agent a0 a
finish world-down $((JOIN + SLACK)) fail a0 world
mh_cluster_down

# ---- 3. lost-mid-run
CASE_DIR=$WORK/lost-mid-run; mkdir -p "$CASE_DIR"
mh_cluster_up || fail "cannot build the cluster"
start_server
start_world 4
for i in 0 1; do start_agent "a$i" a; done
for i in 0 1; do start_agent "b$i" b; done
end=$((SECONDS + JOIN + SLACK))
until grep -q '^progress 20 ' "$CASE_DIR/world.log" 2>/dev/null || [ "$SECONDS" -ge "$end" ]; do sleep 0.1; done
grep -q '^progress 20 ' "$CASE_DIR/world.log" || fail "lost-mid-run: the run did not reach step 20 ($(tail -n 2 "$CASE_DIR/world.log"))"
ip -n "$MH_NS_b" link set eth0 down
down_at=$SECONDS
START_OF[world]=$down_at START_OF[b0]=$down_at START_OF[b1]=$down_at START_OF[a0]=$down_at START_OF[a1]=$down_at
finish lost-mid-run $((AGENT_TIMEOUT + SLACK + 30)) any world b0 b1 a0 a1
mid_line=$(grep 'dropped at step' "$CASE_DIR/world.log" | sed 's/^.*world: //' | tr '\n' ';' || true)
echo "lost-mid-run world: ${mid_line:-no drop line}" | tee -a "$WORK/unreachable.txt"
mh_cluster_down

[ "${#HUNG[@]}" -eq 0 ] || fail "still running past the bound: ${HUNG[*]}"
[ "${#WRONG[@]}" -eq 0 ] || fail "${WRONG[*]}"
echo "PASS: $VENDOR: every process facing an unreachable host ended within its timeout + ${SLACK}s (see $WORK/unreachable.txt)"
