#!/usr/bin/env bash
# Runs on different DDS domains never see each other: a
# world on domain D and an agent on D, with agents of each vendor on D - 1
# and D + 1 sized like hand-started ones (--max-participants 130, the
# agent's default; the world too). The world must hand out its one id to the
# agent on D only, and the agents on D - 1 and D + 1 must time out waiting
# for a run configuration. With the spec's port mapping (7400 + 250 d + 10 +
# 2 i) the 138 participant indices probed from D - 1 reached D's first
# indices and such an agent joined. Also: a domain id outside the plan is
# refused with exit 2, naming it.
source "$(dirname "$0")/lib.sh"
DOMAIN=$1 WORLD_DDS=$2 AGENT_VENDORS=${3:-fastdds,cyclonedds}
fresh_work
pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2> /dev/null || true; done; }
trap cleanup EXIT

"$BIN/flocktrack-world" --scenario "$SRC/scenarios/sine.pbtxt" --law multi --agents 1 --steps 30 --dds "$WORLD_DDS" \
  --domain "$DOMAIN" --max-participants 130 --join-timeout 30 --out "$WORK/world" > "$WORK/world.log" 2>&1 &
world=$!
pids+=("$world")
declare -A neighbour_pid
for dds in ${AGENT_VENDORS//,/ }; do
  for d in $((DOMAIN - 1)) $((DOMAIN + 1)); do
    "$BIN/flocktrack-agent" --dds "$dds" --domain "$d" --join-timeout 10 --log-level info \
      > "$WORK/agent-$dds-$d.log" 2>&1 &
    neighbour_pid[$dds-$d]=$!
    pids+=($!)
  done
done
"$BIN/flocktrack-agent" --dds "$WORLD_DDS" --domain "$DOMAIN" --join-timeout 30 > "$WORK/agent-here.log" 2>&1 &
here=$!
pids+=("$here")

wait "$world" || fail "the world on domain $DOMAIN failed: $(tail -3 "$WORK/world.log")"
wait "$here" || fail "the agent on domain $DOMAIN failed: $(tail -3 "$WORK/agent-here.log")"
joined=$(grep -oE "agent pid [0-9]+" "$WORK/world.log" | awk '{print $3}' | sort -u | paste -sd' ')
[ "$joined" = "$here" ] || fail "the world on domain $DOMAIN gave ids to pids '$joined', expected only $here"
for key in "${!neighbour_pid[@]}"; do
  pid=${neighbour_pid[$key]}
  set +e; wait "$pid"; rc=$?; set -e
  log="$WORK/agent-$key.log"
  [ "$rc" != 0 ] || fail "agent $key (domain ${key#*-}) ended well: it saw the world of domain $DOMAIN"
  grep -q "run configuration" "$log" || fail "agent $key did not time out waiting for a run configuration: $(tail -3 "$log")"
done
trap - EXIT

# Out of the plan: refused before any DDS traffic, naming the value.
for dds in ${AGENT_VENDORS//,/ }; do
  set +e; "$BIN/flocktrack-agent" --dds "$dds" --domain 83 --join-timeout 1 > "$WORK/bad-$dds.log" 2>&1; rc=$?; set -e
  [ "$rc" = 2 ] || fail "$dds agent on domain 83: exit $rc, expected 2"
  grep -q "83" "$WORK/bad-$dds.log" || fail "$dds agent on domain 83: the error does not name it: $(cat "$WORK/bad-$dds.log")"
done
echo "PASS: world ($WORLD_DDS) on domain $DOMAIN met only its own agent; agents of both vendors on $((DOMAIN - 1)) and $((DOMAIN + 1)) saw nothing"
