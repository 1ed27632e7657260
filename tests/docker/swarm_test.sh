#!/usr/bin/env bash
# Docker swarm mode end-to-end test: a private dockerd (engine.sh), a
# single-node swarm initialised on it, docker/stack.yml deployed as it is,
# 10 agents; the world's results (on its node: a folder of this host) must be
# bit-identical to `flocktrack sim` run in the same image, 0 neighbour misses.
#
#   tests/docker/swarm_test.sh [WORK_DIR]
#
# WORK_DIR is the compose test's (default ~/.cache/flocktrack/docker-test:
# the same engine data root, so the same cached images; the same lock, so
# the two never run at once). The images are built exactly as the compose
# test builds them (three passes over docker/Dockerfile; cache hits when it
# has just run); the `deps` stage has fast-discovery-server (fastdds-tools),
# which the runtime image lacks, so it serves as FT_DS_IMAGE.
# Needs root and scripts/setup-docker.sh; SKIP (77) otherwise.
# Knobs: FT_TEST_AGENTS (10), FT_TEST_STEPS (200), FT_TEST_LAW (multi),
# FT_TEST_DDS (fastdds; cyclonedds lists the overlay's first addresses as
# FLOCKTRACK_DDS_PEERS unless FT_DDS_PEERS is set), FT_TEST_DOMAIN (44), FT_TEST_RUN_TIMEOUT (600),
# FT_TEST_BUILD_TIMEOUT (3000), FT_TEST_NO_BUILD=1 uses the images as they
# are (for working on this script), FT_TEST_KEEP=1 keeps the results.
set -euo pipefail
trap 'echo "FAIL: line $LINENO: $BASH_COMMAND exited $?" >&2' ERR

HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
SRC=$(cd "$HERE/../.." && pwd)
WORK=$(realpath -m "${1:-${HOME:-/root}/.cache/flocktrack/docker-test}")
AGENTS=${FT_TEST_AGENTS:-10}
STEPS=${FT_TEST_STEPS:-200}
LAW=${FT_TEST_LAW:-multi}
VENDOR=${FT_TEST_DDS:-fastdds}
DOMAIN=${FT_TEST_DOMAIN:-44}
T_RUN=${FT_TEST_RUN_TIMEOUT:-600}
T_BUILD=${FT_TEST_BUILD_TIMEOUT:-3000}
IMAGE=flocktrack:test
STACK=ftswarmtest
SCENARIO=sine
SUBNET=10.214.7.0/24
SWARM_POOL=10.214.0.0/16

skip() { echo "SKIP: $*"; exit 77; }
fail() { echo "FAIL: $*" >&2; exit 1; }
[ "$(id -u)" -eq 0 ] || skip "needs root to start its own dockerd"
command -v dockerd >/dev/null || skip "dockerd not installed (run scripts/setup-docker.sh)"
if [ -x /usr/bin/docker ]; then DOCKER=/usr/bin/docker; else DOCKER=$(command -v docker || true); fi
[ -n "$DOCKER" ] || skip "docker client not installed (run scripts/setup-docker.sh)"
command -v ip >/dev/null || skip "ip (iproute2) not installed"
export DOCKER DOCKER_BUILDKIT=0

# shellcheck source=engine.sh
source "$HERE/engine.sh"
ft_log "swarm: work dir $WORK"
mkdir -p "$WORK"
exec 9>"$WORK/lock"
flock -w 600 9 || fail "another docker test holds $WORK/lock"

RESULTS= SIM= SWARM=0 DEPLOYED=0 GUARD=0
teardown() {
  local rc=$?
  set +e
  trap - EXIT INT TERM ERR
  if [ "$DEPLOYED" = 1 ]; then
    "$DOCKER" stack ps "$STACK" --no-trunc >"$WORK/swarm-ps.log" 2>&1
    for s in world agent discovery; do "$DOCKER" service logs --raw "${STACK}_$s" >"$WORK/swarm-$s.log" 2>&1; done
    timeout 120 "$DOCKER" stack rm "$STACK" >/dev/null 2>&1
    # The stack's network goes once its tasks are gone.
    for _ in $(seq 60); do "$DOCKER" network ls -q --filter "name=${STACK}_" | grep -q . || break; sleep 1; done
  fi
  [ "$SWARM" = 1 ] && timeout 60 "$DOCKER" swarm leave --force >/dev/null 2>&1
  FT_ENGINE_LOG_COPY=$WORK/dockerd-swarm.log ft_engine_stop
  # `swarm init` made the gateway bridge in the root namespace; leaving the
  # swarm keeps it.
  [ "$GWBRIDGE_BEFORE" = 0 ] && ip link del docker_gwbridge 2>/dev/null
  if [ "${FT_TEST_KEEP:-0}" != 1 ] && [ "$rc" -eq 0 ]; then rm -rf "$RESULTS" "$SIM"; fi
  exit "$rc"
}
trap teardown EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

GWBRIDGE_BEFORE=0
ip link show docker_gwbridge >/dev/null 2>&1 && GWBRIDGE_BEFORE=1
ft_engine_start "$WORK/engine"
# Guard (hygiene rule): nothing of the engine's networks may be forwarded to
# anything but its own bridges; counted and dropped, checked after the run.
# (Tasks on the internal overlay have no route out at all; this catches a
# mistake in that.)
POOL=${FT_ADDRESS_POOL#base=}; POOL=${POOL%%,*}
for net in "$POOL" "$SWARM_POOL"; do
  iptables -I DOCKER-USER -s "$net" -j DROP
  iptables -I DOCKER-USER -s "$net" -o br-+ -j RETURN
  iptables -I DOCKER-USER -s "$net" -o docker_gwbridge -j RETURN
done
GUARD=1
guard_packets() {
  iptables -L DOCKER-USER -n -v -x 2>/dev/null | awk '$3 == "DROP" {n += $1} END {print n + 0}'
}

# ------------------------------------------------------------ images
if [ "${FT_TEST_NO_BUILD:-0}" = 1 ]; then
  "$DOCKER" image inspect "$IMAGE" "$IMAGE-deps" >/dev/null 2>&1 || fail "FT_TEST_NO_BUILD=1 but $IMAGE / $IMAGE-deps are not in the engine"
  ft_log "images: using $IMAGE and $IMAGE-deps as they are"
else
  "$DOCKER" image inspect debian:bookworm >/dev/null 2>&1 ||
    skip "no debian:bookworm base in the engine: run the compose test first (ctest -L docker)"
  : >"$WORK/swarm-image-build.log"
  for stage in deps build runtime; do
    tag=$IMAGE-$stage; [ "$stage" = runtime ] && tag=$IMAGE
    timeout "$T_BUILD" "$DOCKER" build -f "$SRC/docker/Dockerfile" --target "$stage" -t "$tag" "$SRC" \
      >>"$WORK/swarm-image-build.log" 2>&1 || { tail -n 30 "$WORK/swarm-image-build.log"; fail "image build, stage $stage"; }
    ft_log "images: stage $stage built"
  done
fi

# ------------------------------------------------------------ reference
SIM=$(mktemp -d "$WORK/swarm-sim.XXXXXX")
chown 10001:10001 "$SIM"
"$DOCKER" run --rm --network none -v "$SIM:/sim" "$IMAGE" flocktrack sim --scenario "/opt/flocktrack/scenarios/$SCENARIO.pbtxt" \
  --law "$LAW" --agents "$AGENTS" --steps "$STEPS" --out /sim >/dev/null || fail "flocktrack sim in the image"

# ------------------------------------------------------------ swarm
# Advertise on the engine's own bridge: the swarm's control plane listens
# there only; overlays from a pool of their own.
addr=${FT_BRIDGE_CIDR%/*}
"$DOCKER" swarm init --advertise-addr "$addr" --listen-addr "$addr:2377" \
  --default-addr-pool "$SWARM_POOL" --default-addr-pool-mask-length 24 >/dev/null
SWARM=1
node=$("$DOCKER" node ls -q | head -n 1)
"$DOCKER" node update --label-add flocktrack.world=true "$node" >/dev/null
ft_log "swarm: single node $node, world label set"

RESULTS=$(mktemp -d "$WORK/swarm-results.XXXXXX")
chown 10001:10001 "$RESULTS"
export FT_AGENTS=$AGENTS FT_STEPS=$STEPS FT_LAW=$LAW FT_DDS=$VENDOR FT_SCENARIO=$SCENARIO FT_DOMAIN=$DOMAIN \
  FT_DS_PORT=$((7400 + 700 * DOMAIN + 698)) FT_RESULTS=$RESULTS FT_IMAGE=$IMAGE FT_DS_IMAGE=$IMAGE-deps \
  FT_SUBNET=$SUBNET FT_JOIN_TIMEOUT=120
if [ "$VENDOR" = cyclonedds ] && [ -z "${FT_DDS_PEERS:-}" ]; then
  # Cyclone DDS: peers are addresses. With endpoint_mode dnsrr the overlay
  # hands out no virtual IPs, so the tasks take the subnet's first
  # addresses (.1 is the overlay's gateway): list agents + world +
  # discovery, with a few to spare.
  FT_DDS_PEERS=$(seq -f "${SUBNET%.*}.%g" -s, 2 $((AGENTS + 8)))
  export FT_DDS_PEERS
fi
start=$SECONDS
"$DOCKER" stack deploy -c "$SRC/docker/stack.yml" "$STACK" >"$WORK/swarm-deploy.log" 2>&1 ||
  { cat "$WORK/swarm-deploy.log"; fail "docker stack deploy"; }
DEPLOYED=1

# The world's task ends the run: wait (bounded) for it to leave Running.
state=
end=$((SECONDS + T_RUN))
while [ "$SECONDS" -lt "$end" ]; do
  state=$("$DOCKER" service ps "${STACK}_world" --format '{{.CurrentState}}' 2>/dev/null | head -n 1 || true)
  case "$state" in Complete*|Failed*|Rejected*|Shutdown*) break ;; esac
  sleep 1
done
wall=$((SECONDS - start))
ft_log "swarm: world task: $state after ${wall}s"
case "$state" in
  Complete*) ;;
  *) "$DOCKER" service logs --raw "${STACK}_world" 2>&1 | tail -n 20
     "$DOCKER" service ps "${STACK}_world" --no-trunc 2>&1 | tail -n 3
     fail "world task not complete: ${state:-no state} after ${wall}s" ;;
esac
# The tasks are on the stack's internal overlay only (no gateway bridge).
for svc in world agent discovery; do
  c=$("$DOCKER" ps -aq --filter "label=com.docker.swarm.service.name=${STACK}_$svc" | head -n 1)
  [ -n "$c" ] || fail "no container of ${STACK}_$svc"
  nets=$("$DOCKER" inspect -f '{{range $k, $v := .NetworkSettings.Networks}}{{$k}} {{end}}' "$c")
  [ "$nets" = "${STACK}_flock " ] || fail "${STACK}_$svc is on networks '$nets', not only ${STACK}_flock"
done
# Each agent exits once it has seen the world's end, a moment after the
# world's task completes: wait (bounded) until no agent task is still live,
# then count. Counting at once failed a fresh-clone CI once: 9 of 10
# Complete, the other's state not recorded; it passed on a rerun.
agents_done=0 agent_states=
until_done=$((SECONDS + 30))
while :; do
  agent_states=$("$DOCKER" service ps "${STACK}_agent" --format '{{.CurrentState}}' 2>/dev/null || true)
  agents_done=$(printf '%s\n' "$agent_states" | grep -c '^Complete' || true)
  printf '%s\n' "$agent_states" | grep -qE '^(New|Allocated|Pending|Assigned|Accepted|Preparing|Ready|Starting|Running)' || break
  [ "$SECONDS" -lt "$until_done" ] || break
  sleep 1
done

# ------------------------------------------------------------ checks
leaked=$(guard_packets)
[ "${leaked:-0}" = 0 ] || { iptables -L DOCKER-USER -n -v -x; fail "$leaked packets of the engine's networks tried to leave its bridges"; }
json() { /usr/bin/python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print($2)" "$1"; }
[ -s "$RESULTS/summary.json" ] || fail "no summary.json in the world's results folder"
[ "$(json "$RESULTS/summary.json" "d['completed']")" = True ] || fail "run not completed"
misses=$(json "$RESULTS/summary.json" "d['neighbour_misses']")
[ "$misses" = 0 ] || fail "neighbour_misses = $misses"
cmp "$SIM/final_state.csv" "$RESULTS/final_state.csv" || fail "final_state.csv differs from flocktrack sim"
cmp "$SIM/metrics.csv" "$RESULTS/metrics.csv" || fail "metrics.csv differs from flocktrack sim"
[ "$agents_done" = "$AGENTS" ] ||
  fail "only $agents_done of $AGENTS agent tasks Complete: $(printf '%s\n' "$agent_states" | sort | uniq -c | tr '\n' ';')"
echo "PASS: docker swarm (single node), $AGENTS agents x $STEPS steps ($VENDOR, $LAW) bit-identical to flocktrack sim," \
  "0 misses, no packet left the engine's bridges; deploy to world done ${wall}s," \
  "steps/s $(json "$RESULTS/summary.json" "round(d['steps_per_s'],1)")"
