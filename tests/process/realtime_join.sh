#!/usr/bin/env bash
# The launcher's --join K@T in real-time mode: K new agent processes start at
# simulated time T; the world gives them the next ids (AGENTS..AGENTS+K-1),
# places them at the flock's rear (logged with the step, at or after T),
# takes their controls, and the run completes with AGENTS + K agents;
# summary.json lists them in `joined` (launcher) and `joined_late` (world),
# final_state.csv has AGENTS + K rows. (Lock-step joins: lockstep_join.sh.)
# usage: realtime_join.sh DOMAIN DDS [AGENTS] [STEPS] [K] [T]
source "$(dirname "$0")/faults_lib.sh"
DOMAIN=$1 DDS=$2 AGENTS=${3:-20} STEPS=${4:-600} K=${5:-2} T=${6:-0.2}
fresh_work
trap cleanup_owned EXIT

run=$WORK/run
launch_and_wait "$run" "$AGENTS" --law multi --steps "$STEPS" --domain "$DOMAIN" --dds "$DDS" "${RT[@]}" --join "$K@$T"
want=$(seq -s ', ' "$AGENTS" $((AGENTS + K - 1)))
[ "$(json "$S" "d['joined']")" = "[$want]" ] || fail "joined = $(json "$S" "d['joined']"), wanted [$want]"
[ "$(json "$S" "d['joined_late']")" = "[$want]" ] || fail "joined_late = $(json "$S" "d['joined_late']")"
[ "$(json "$S" "d['agents_final']")" = $((AGENTS + K)) ] || fail "agents_final = $(json "$S" "d['agents_final']")"
rows=$(($(wc -l < "$run/final_state.csv") - 1))
[ "$rows" = $((AGENTS + K)) ] || fail "final_state.csv has $rows agents"
join_step=$(awk -v t="$T" -v dt=0.002 'BEGIN { printf "%d", t / dt }')
for id in $(seq "$AGENTS" $((AGENTS + K - 1))); do
  line=$(grep -E "world: agent $id joined late at step [0-9]+, placed at the flock's rear" "$run/logs/world.log") ||
    fail "no late-join line for id $id: $(grep -m3 'joined late' "$run/logs/world.log")"
  at=$(sed -E 's/.*joined late at step ([0-9]+).*/\1/' <<< "$line")
  [ "$at" -ge "$join_step" ] || fail "id $id joined at step $at, before T = $T s (step $join_step)"
  grep -qE "world: late agent $id sent its first control at step [0-9]+" "$run/logs/world.log" ||
    fail "late agent $id sent no control: $(tail -3 "$run/logs/id-$id.log")"
done
grep -q "starting $K joining agents at step" "$WORK/launcher.txt" || fail "launcher: $(tail -3 "$WORK/launcher.txt")"
echo "PASS: $DDS real-time, $AGENTS agents, $K joined at t = $T s (ids $want; $(grep -c 'joined late' "$run/logs/world.log")" \
  "placed at the rear, each sent controls), run completed with $(json "$S" "d['agents_final']") agents"
