#!/usr/bin/env bash
# Real-time mode, a world and its agents started by hand (no launcher, so no
# parent-death signal): the world is SIGKILLed mid-run and every agent exits
# by itself (1) within --world-timeout (5 s) plus slack, checked by PID,
# saying that the world is gone; the run folder keeps what was written.
# usage: realtime_world_killed.sh DOMAIN DDS [AGENTS]
source "$(dirname "$0")/faults_lib.sh"
DOMAIN=$1 DDS=$2 AGENTS=${3:-4}
WORLD_TIMEOUT=5 SLACK=3
fresh_work
trap cleanup_owned EXIT
run=$WORK/run
mkdir -p "$WORK/logs"
max=$((AGENTS + 10))
"$BIN/flocktrack-world" --scenario "$SRC/scenarios/sine.pbtxt" --law multi --agents "$AGENTS" --steps 4000 \
  --dds "$DDS" --domain "$DOMAIN" --max-participants "$max" --join-timeout 120 --out "$run" "${RT[@]}" \
  > /dev/null 2> "$WORK/logs/world.log" &
world=$!
own "$world"
agents=()
for i in $(seq 0 $((AGENTS - 1))); do
  "$BIN/flocktrack-agent" --dds "$DDS" --domain "$DOMAIN" --max-participants "$max" --join-timeout 120 \
    --world-timeout "$WORLD_TIMEOUT" --log-level info "${RT[@]}" > "$WORK/logs/agent-$i.log" 2>&1 &
  agents+=($!)
  own $!
done
wait_until 120 run_reached "$run" 100 || fail "the world never reached step 100: $(tail -3 "$WORK/logs/world.log")"
for i in "${!agents[@]}"; do alive "${agents[$i]}" || fail "agent $i exited early: $(tail -3 "$WORK/logs/agent-$i.log")"; done

at_kill=$(run_steps "$run")
killed_at=$(now)
kill -KILL "$world"
wait_exit "$world" 10
times=()
for i in "${!agents[@]}"; do
  wait_exit "${agents[$i]}" $((WORLD_TIMEOUT + SLACK + 1))
  took=$(elapsed_since "$killed_at")
  [ "$EXIT_CODE" = 1 ] || fail "agent $i exited $EXIT_CODE after the world's death: $(tail -3 "$WORK/logs/agent-$i.log")"
  awk -v t="$took" -v l=$((WORLD_TIMEOUT + SLACK)) 'BEGIN { exit !(t <= l) }' ||
    fail "agent $i took $took s to leave (limit $WORLD_TIMEOUT s + $SLACK s)"
  grep -qE "no sign of the world for ${WORLD_TIMEOUT}000 ms: it is gone" "$WORK/logs/agent-$i.log" ||
    fail "agent $i did not say the world is gone: $(tail -3 "$WORK/logs/agent-$i.log")"
  times+=("$took")
done
[ "$(run_steps "$run")" -ge "$at_kill" ] || fail "metrics.csv lost steps after the kill"
echo "PASS: $DDS real-time: world killed at step $at_kill; its $AGENTS agents left by themselves after" \
  "${times[*]} s, naming the silent world; metrics.csv keeps $(run_steps "$run") steps"
