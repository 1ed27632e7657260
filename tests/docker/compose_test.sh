#!/usr/bin/env bash
# End-to-end docker test: a private dockerd, a locally built debian:bookworm
# base, the project image from docker/Dockerfile as it is, and a
# docker-compose run of one world and N agents over the compose bridge.
#
#   tests/docker/compose_test.sh [WORK_DIR]
#
# Needs root and the packages of scripts/setup-docker.sh (docker.io,
# docker-compose, debootstrap); installs nothing. Without them it prints SKIP
# and exits 77.
#
# WORK_DIR (default build/docker-test) keeps the engine's data root, so the
# image layers and build cache survive between runs. The base image tarball
# is cached in FLOCKTRACK_DOCKER_CACHE (default ~/.cache/flocktrack), so
# debootstrap runs once per machine.
#
# Checks: the world's exit code, no packet off the bridge, summary.json
# (neighbour_misses 0), load.csv, final_state.csv and metrics.csv
# bit-identical to `flocktrack sim` run in the same image (lock-step), and,
# with tcpdump, what the bridge carried: IDL type names in plaintext (the
# endpoint announcements) without security.
#
# FT_TEST_SECURE=1: the same run with docker/compose.secure.yml. The key store
# is made on the host by $BIN/flocktrack pki init (BIN: the host build's bin
# folder, default $SRC/build/bin) and given to the image's user. Also checked:
# every container's entrypoint says security is on, the agents' shared lock
# volume holds exactly the identities agent_0..agent_{N-1} (one claim each:
# the binaries log no identity), and not one datagram on the bridge shows an
# IDL type name (needs tcpdump: discovery and data are encrypted).
#
# Knobs: FT_TEST_AGENTS (10), FT_TEST_STEPS (200), FT_TEST_SCENARIO (sine),
# FT_TEST_LAW (multi), FT_TEST_DDS (fastdds), FT_TEST_KEEP=1 keeps the
# results folder, FLOCKTRACK_DOCKER_CLEAN=1 deletes the data root at the end,
# FT_TEST_CONTEXT=DIR builds from another context (with docker/Dockerfile of
# this repo; for checking the docker files against stand-in sources).
# Time limits (seconds): FT_TEST_DEBOOTSTRAP_TIMEOUT (900),
# FT_TEST_BUILD_TIMEOUT (3000), FT_TEST_RUN_TIMEOUT (900).
set -euo pipefail

HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
SRC=$(cd "$HERE/../.." && pwd)
WORK=$(realpath -m "${1:-$SRC/build/docker-test}")
CACHE=${FLOCKTRACK_DOCKER_CACHE:-${HOME:-/root}/.cache/flocktrack}

AGENTS=${FT_TEST_AGENTS:-10}
STEPS=${FT_TEST_STEPS:-200}
SCENARIO=${FT_TEST_SCENARIO:-sine}
LAW=${FT_TEST_LAW:-multi}
VENDOR=${FT_TEST_DDS:-fastdds}
T_DEBOOTSTRAP=${FT_TEST_DEBOOTSTRAP_TIMEOUT:-900}
T_BUILD=${FT_TEST_BUILD_TIMEOUT:-3000}
T_RUN=${FT_TEST_RUN_TIMEOUT:-900}
IMAGE=flocktrack:test
BASE=debian:bookworm
BASE_TAR=$CACHE/debian-bookworm-minbase.tar
PROJECT=flocktracktest
MIRROR=http://deb.debian.org/debian
CONTEXT=${FT_TEST_CONTEXT:-$SRC}
SECURE=${FT_TEST_SECURE:-0}
HOST_BIN=${BIN:-$SRC/build/bin}
COMPOSE_FILES=(-f "$SRC/docker/compose.yml")
[ "$SECURE" = 1 ] && COMPOSE_FILES+=(-f "$SRC/docker/compose.secure.yml")
LOCK_VOLUME=${PROJECT}_locks

skip() { echo "SKIP: $*"; exit 77; }

# ------------------------------------------------------------ prerequisites
[ "$(id -u)" -eq 0 ] || skip "needs root to start its own dockerd"
command -v dockerd >/dev/null || skip "dockerd not installed (run scripts/setup-docker.sh)"
command -v docker-compose >/dev/null || skip "docker-compose not installed (run scripts/setup-docker.sh)"
# Debian's client matches Debian's engine; a newer docker CLI elsewhere on
# PATH may want buildx.
if [ -x /usr/bin/docker ]; then DOCKER=/usr/bin/docker; else DOCKER=$(command -v docker || true); fi
[ -n "$DOCKER" ] || skip "docker client not installed (run scripts/setup-docker.sh)"
command -v ip >/dev/null || skip "ip (iproute2) not installed"
command -v python3 >/dev/null || skip "python3 not installed"
if [ "$SECURE" = 1 ]; then
  [ -x "$HOST_BIN/flocktrack" ] || skip "no host build at $HOST_BIN (set BIN) to make the key store"
  command -v tcpdump >/dev/null || skip "tcpdump not installed (the secured run's wire check)"
fi
export DOCKER DOCKER_BUILDKIT=0 COMPOSE_DOCKER_CLI_BUILD=0

# shellcheck source=engine.sh
source "$HERE/engine.sh"

mkdir -p "$WORK" "$CACHE"
exec 9>"$WORK/lock"
flock -w 600 9 || { echo "FAIL: another docker test holds $WORK/lock"; exit 1; }

RESULTS=
SIM=
KEYS=
CAPTURE_PID=
COMPOSE_UP=0
declare -A TIMES=()
step_start=0
begin() { step_start=$SECONDS; ft_log "== $1"; }
end_step() { TIMES[$1]=$((SECONDS - step_start)); ft_log "   $1 took ${TIMES[$1]}s"; }

compose() {
  docker-compose "${COMPOSE_FILES[@]}" -p "$PROJECT" "$@"
}

teardown() {
  local rc=$?
  set +e
  trap - EXIT INT TERM
  if [ -n "$CAPTURE_PID" ]; then kill "$CAPTURE_PID" 2>/dev/null; wait "$CAPTURE_PID" 2>/dev/null; fi
  if [ "$COMPOSE_UP" = 1 ]; then
    ft_log "teardown: compose down"
    timeout 180 env FT_RESULTS="${RESULTS:-/tmp}" FT_IMAGE=$IMAGE FT_KEYS="${KEYS:-/nonexistent}" \
      docker-compose "${COMPOSE_FILES[@]}" -p "$PROJECT" down --volumes --remove-orphans -t 20 \
      >"$WORK/compose-down.log" 2>&1
  fi
  FT_ENGINE_LOG_COPY=$WORK/dockerd.log ft_engine_stop
  # The key store holds private keys: never left behind.
  [ -n "$KEYS" ] && rm -rf "$(dirname "$KEYS")"
  if [ "${FT_TEST_KEEP:-0}" != 1 ] && [ "$rc" -eq 0 ]; then
    [ -n "$RESULTS" ] && rm -rf "$RESULTS"
    [ -n "$SIM" ] && rm -rf "$SIM"
    rm -f "$WORK/wire.pcap"
  fi
  if [ "${FLOCKTRACK_DOCKER_CLEAN:-0}" = 1 ]; then rm -rf "$WORK/engine"; fi
  if [ "${#TIMES[@]}" -gt 0 ]; then
    echo "timings (s):"; for k in "${!TIMES[@]}"; do printf '  %-12s %s\n' "$k" "${TIMES[$k]}"; done
  fi
  exit "$rc"
}
trap teardown EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

# ------------------------------------------------------------ engine
begin engine
ft_engine_start "$WORK/engine"
end_step engine
# Guard (hygiene rule): no packet from a compose network may leave through
# anything but a compose bridge; counted and dropped, checked after the run.
POOL=${FT_ADDRESS_POOL#base=}; POOL=${POOL%%,*}
iptables -I DOCKER-USER -s "$POOL" ! -o br-+ -j DROP
guard_packets() {
  iptables -L DOCKER-USER -n -v -x 2>/dev/null | awk -v p="$POOL" '$3 == "DROP" && $8 == p {print $1; exit}'
}

# ------------------------------------------------------------ base image
if "$DOCKER" image inspect "$BASE" >/dev/null 2>&1; then
  ft_log "base: $BASE already in the engine"
else
  if [ ! -s "$BASE_TAR" ]; then
    command -v debootstrap >/dev/null || skip "debootstrap not installed and no cached $BASE_TAR"
    begin debootstrap
    rootfs=$WORK/rootfs
    rm -rf "$rootfs"
    timeout "$T_DEBOOTSTRAP" debootstrap --variant=minbase bookworm "$rootfs" "$MIRROR" \
      >"$WORK/debootstrap.log" 2>&1 || { tail -n 20 "$WORK/debootstrap.log"; echo "FAIL: debootstrap"; exit 1; }
    # Like the official image: updates and security suites, no package cache.
    printf 'deb %s bookworm main\ndeb %s bookworm-updates main\ndeb %s-security bookworm-security main\n' \
      "$MIRROR" "$MIRROR" "$MIRROR" >"$rootfs/etc/apt/sources.list"
    rm -rf "$rootfs"/var/cache/apt/archives/*.deb "$rootfs"/var/lib/apt/lists/*
    tar -C "$rootfs" --numeric-owner -cf "$BASE_TAR.tmp" .
    mv "$BASE_TAR.tmp" "$BASE_TAR"
    rm -rf "$rootfs"
    end_step debootstrap
  else
    ft_log "base: using cached $BASE_TAR"
  fi
  begin import
  timeout 300 "$DOCKER" import --change 'CMD ["bash"]' "$BASE_TAR" "$BASE" >/dev/null
  end_step import
fi

# ------------------------------------------------------------ project image
: >"$WORK/image-build.log"
begin image
# Three passes over the same Dockerfile, each stage tagged, so that pruning
# the dangling images of earlier builds keeps this build's cache (the ~5 min
# package layer and the compiled tree).
for stage in deps build runtime; do
  tag=$IMAGE-$stage; [ "$stage" = runtime ] && tag=$IMAGE
  if ! timeout "$T_BUILD" "$DOCKER" build -f "$SRC/docker/Dockerfile" --target "$stage" -t "$tag" "$CONTEXT" \
       >>"$WORK/image-build.log" 2>&1; then
    tail -n 40 "$WORK/image-build.log"
    echo "FAIL: image build, stage $stage (log: $WORK/image-build.log)"
    exit 1
  fi
  ft_log "   stage $stage built ($((SECONDS - step_start))s so far)"
done
end_step image
"$DOCKER" image ls "$IMAGE" --format 'image {{.Repository}}:{{.Tag}} {{.Size}}'
"$DOCKER" image prune -f >/dev/null 2>&1 || true

# ------------------------------------------------------------ oracle
# The same scenario, law, agents and steps in-process, with the image's own
# flocktrack: a lock-step run must match it bit for bit.
SIM=$(mktemp -d "$WORK/sim.XXXXXX")
chown 10001:10001 "$SIM"
begin sim
timeout 300 "$DOCKER" run --rm --network none -v "$SIM:/sim" "$IMAGE" flocktrack sim \
  --scenario "/opt/flocktrack/scenarios/$SCENARIO.pbtxt" --law "$LAW" --agents "$AGENTS" --steps "$STEPS" \
  --out /sim >"$WORK/sim.log" 2>&1 || { tail -n 20 "$WORK/sim.log"; echo "FAIL: flocktrack sim in the image"; exit 1; }
end_step sim

# ------------------------------------------------------------ key store
if [ "$SECURE" = 1 ]; then
  KEYS=$(mktemp -d "$WORK/keys.XXXXXX")/store
  "$HOST_BIN/flocktrack" pki init "$KEYS" --agents "$AGENTS" >"$WORK/pki.log" 2>&1 \
    || { cat "$WORK/pki.log"; echo "FAIL: flocktrack pki init"; exit 1; }
  # The private keys are 0600: the store's owner must be the containers'
  # user (compose's default FT_UID/FT_GID, the image's user).
  chown -R 10001:10001 "$KEYS"
  ft_log "key store: $KEYS ($AGENTS agent identities)"
  # A volume left by an aborted run would hold its lock files.
  "$DOCKER" volume rm -f "$LOCK_VOLUME" >/dev/null 2>&1 || true
fi

# ------------------------------------------------------------ compose run
RESULTS=$(mktemp -d "$WORK/results.XXXXXX")
chown 10001:10001 "$RESULTS"   # the image's user (compose default FT_UID/FT_GID)
export FT_RESULTS=$RESULTS FT_IMAGE=$IMAGE FT_AGENTS=$AGENTS FT_STEPS=$STEPS \
       FT_SCENARIO=$SCENARIO FT_LAW=$LAW FT_DDS=$VENDOR
[ "$SECURE" = 1 ] && export FT_KEYS=$KEYS
begin compose
COMPOSE_UP=1
# Create the network and containers first, so that the capture on the
# bridge sees the very first discovery datagram.
timeout 300 docker-compose "${COMPOSE_FILES[@]}" -p "$PROJECT" up --no-build --no-start --scale agent="$AGENTS" \
  >"$WORK/compose-create.log" 2>&1 || { tail -n 30 "$WORK/compose-create.log"; echo "FAIL: compose up --no-start"; exit 1; }
if command -v tcpdump >/dev/null; then
  net=$("$DOCKER" network inspect -f '{{.Id}}' "${PROJECT}_flock")
  # No -p: a bridge in promiscuous mode hands tcpdump the frames it forwards
  # between containers, not only those for the host.
  tcpdump -i "br-${net:0:12}" -n -U -w "$WORK/wire.pcap" udp 2>"$WORK/tcpdump.err" &
  CAPTURE_PID=$!
  for _ in $(seq 50); do grep -q 'listening on' "$WORK/tcpdump.err" 2>/dev/null && break; sleep 0.1; done
fi
compose_rc=0
timeout "$T_RUN" docker-compose "${COMPOSE_FILES[@]}" -p "$PROJECT" \
  up --no-build --no-color --scale agent="$AGENTS" --abort-on-container-exit --exit-code-from world \
  >"$WORK/compose-up.log" 2>&1 || compose_rc=$?
end_step compose
if [ -n "$CAPTURE_PID" ]; then kill "$CAPTURE_PID" 2>/dev/null || true; wait "$CAPTURE_PID" 2>/dev/null || true; CAPTURE_PID=; fi
if [ "$compose_rc" -ne 0 ]; then
  tail -n 60 "$WORK/compose-up.log"
  echo "FAIL: compose up exited $compose_rc (124 = timeout; log: $WORK/compose-up.log)"
  exit 1
fi

# ------------------------------------------------------------ checks
leaked=$(guard_packets)
if [ "${leaked:-0}" != 0 ]; then
  echo "FAIL: $leaked packets from the compose network tried to leave the bridge"
  iptables -L DOCKER-USER -n -v -x 2>/dev/null
  exit 1
fi
echo "network: no packet left the compose bridge"
ls -l "$RESULTS"
[ -s "$RESULTS/load.csv" ] || { echo "FAIL: no load.csv"; exit 1; }
[ "$(wc -l <"$RESULTS/load.csv")" -ge 2 ] || { echo "FAIL: load.csv has no data rows"; exit 1; }
python3 - "$RESULTS/summary.json" <<'EOF'
import json, sys
with open(sys.argv[1]) as f:
    summary = json.load(f)
found = []
def walk(x):
    if isinstance(x, dict):
        for k, v in x.items():
            if k == "neighbour_misses":
                found.append(v)
            walk(v)
    elif isinstance(x, list):
        for v in x:
            walk(v)
walk(summary)
if not found:
    sys.exit("FAIL: summary.json has no neighbour_misses")
if any(v != 0 for v in found):
    sys.exit(f"FAIL: neighbour_misses {found}")
print("summary.json ok: neighbour_misses", found)
EOF
cmp "$SIM/final_state.csv" "$RESULTS/final_state.csv" || { echo "FAIL: final_state.csv differs from flocktrack sim"; exit 1; }
cmp "$SIM/metrics.csv" "$RESULTS/metrics.csv" || { echo "FAIL: metrics.csv differs from flocktrack sim"; exit 1; }
echo "results: final_state.csv and metrics.csv bit-identical to flocktrack sim"

# What the bridge carried. Endpoint announcements name their types
# (flocktrack_idl::...) in plaintext unless DDS Security encrypts discovery.
if [ -s "$WORK/wire.pcap" ]; then
  datagrams=$(tcpdump -r "$WORK/wire.pcap" -n 2>/dev/null | wc -l)
  plain=$(tcpdump -r "$WORK/wire.pcap" -n -A 2>/dev/null | grep -c 'flocktrack_idl::' || true)
  echo "wire: $datagrams UDP datagrams on the bridge, $plain with an IDL type name in plaintext"
  [ "$datagrams" -gt 1000 ] || { echo "FAIL: only $datagrams datagrams captured ($(cat "$WORK/tcpdump.err"))"; exit 1; }
  if [ "$SECURE" = 1 ]; then
    [ "$plain" = 0 ] || { echo "FAIL: $plain datagrams show IDL type names in plaintext: discovery not encrypted"; exit 1; }
  else
    # The secured check's own control: without security the names are there.
    [ "$plain" -gt 0 ] || { echo "FAIL: unsecured, yet no datagram shows an IDL type name"; exit 1; }
  fi
elif [ "$SECURE" = 1 ]; then
  echo "FAIL: no capture of the bridge ($(cat "$WORK/tcpdump.err" 2>/dev/null))"; exit 1
fi

# Security as each container saw it: its entrypoint's line ("DDS security
# on: ..."), one per container, and the identities the agents claimed.
secured=$(sed -n 's/^\([A-Za-z0-9_.-]*\) *| flocktrack-entrypoint: DDS security on.*/\1/p' "$WORK/compose-up.log" | sort -u)
n_secured=$(printf '%s\n' "$secured" | grep -c . || true)
if [ "$SECURE" = 1 ]; then
  [ "$n_secured" = $((AGENTS + 1)) ] \
    || { echo "FAIL: $n_secured of $((AGENTS + 1)) containers say DDS security is on:" $secured; exit 1; }
  grep -q '^world_1 *| flocktrack-entrypoint: DDS security on: .*identity world' "$WORK/compose-up.log" \
    || { echo "FAIL: the world does not say it runs as identity world"; exit 1; }
  # The agents' identity lock files: the kernel drops an agent's lock when
  # it exits, the file stays in the shared volume.
  "$DOCKER" run --rm --network none -v "$LOCK_VOLUME:/locks:ro" "$IMAGE" \
    sh -c 'stat -c "lock volume: mode %a, owner %u:%g" /locks; ls -1 /locks' >"$WORK/locks.txt" 2>&1 \
    || { cat "$WORK/locks.txt"; echo "FAIL: cannot list the lock volume"; exit 1; }
  head -n 1 "$WORK/locks.txt"
  python3 - "$WORK/locks.txt" "$AGENTS" <<'EOF'
import re, sys
names = [l for l in open(sys.argv[1]).read().split("\n")[1:] if l]
n = int(sys.argv[2])
pattern = re.compile(r"flocktrack-security-d\d+-agent_(\d+)\.lock")
claims = sorted((int(m.group(1)) for m in map(pattern.fullmatch, names) if m))
others = [l for l in names if not pattern.fullmatch(l)]
if claims != list(range(n)) or others:
    sys.exit(f"FAIL: lock volume holds claims {claims} and {others}, want agent_0..agent_{n - 1} once each")
print(f"identities: the {n} agent containers claimed agent_0..agent_{n - 1}, one each")
EOF
else
  [ "$n_secured" = 0 ] || { echo "FAIL: unsecured run, yet containers say DDS security is on:" $secured; exit 1; }
fi
mode=plain; [ "$SECURE" = 1 ] && mode=secured
echo "PASS: $mode compose run with $AGENTS agents ($VENDOR, $SCENARIO, $LAW, $STEPS steps)," \
  "bit-identical to flocktrack sim"
