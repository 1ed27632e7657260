#!/usr/bin/env bash
# Real-time mode with the launcher's --kill: 10 % of the agents SIGKILLed at
# simulated time T. The run completes; each killed id is logged by the
# launcher and dropped by the world (its log names id and pid), written to
# the record, and listed in summary.json's killed and dropped_agents.
# usage: realtime_killed.sh DOMAIN DDS [AGENTS] [STEPS] [T]
source "$(dirname "$0")/faults_lib.sh"
DOMAIN=$1 DDS=$2 AGENTS=${3:-30} STEPS=${4:-300} T=${5:-0.3}
K=$((AGENTS / 10))
fresh_work
trap cleanup_owned EXIT

run=$WORK/run
launch_and_wait "$run" "$AGENTS" --law multi --steps "$STEPS" --domain "$DOMAIN" --dds "$DDS" "${RT[@]}" --kill "$K@$T"
s=$S
killed=$(json "$s" "' '.join(map(str, sorted(d['killed'])))")
[ "$(json "$s" "len(d['killed'])")" = "$K" ] || fail "killed = $(json "$s" "d['killed']"), wanted $K"
[ "$(json "$s" "sorted(d['dropped_agents']) == sorted(d['killed'])")" = True ] ||
  fail "dropped $(json "$s" "d['dropped_agents']"), killed $(json "$s" "d['killed']")"
[ "$(json "$s" "d['agents_final']")" = $((AGENTS - K)) ] || fail "agents_final = $(json "$s" "d['agents_final']")"
kill_step=$(awk -v t="$T" -v dt=0.002 'BEGIN { printf "%d", t / dt }')
for id in $killed; do
  grep -qE "flocktrack run: killed agent id $id \(pid [0-9]+\) at step [0-9]+" "$WORK/launcher.txt" ||
    fail "the launcher did not log killing id $id: $(grep -m3 killed "$WORK/launcher.txt")"
  line=$(grep -E "world: agent $id dropped at step [0-9]+: its process \(pid [0-9]+\) is gone" "$run/logs/world.log") ||
    fail "no drop line for id $id: $(grep -m3 dropped "$run/logs/world.log")"
  at=$(sed -E 's/.*dropped at step ([0-9]+).*/\1/' <<< "$line")
  [ "$at" -ge "$kill_step" ] || fail "id $id dropped at step $at, before the kill at step $kill_step"
done
set +e; "$BIN/flocktrack" record "$run" > "$WORK/record.txt" 2>&1; rc=$?; set -e
[ "$rc" = 0 ] || fail "flocktrack record: exit $rc: $(cat "$WORK/record.txt")"
grep -q "$K dropped, end" "$WORK/record.txt" || fail "record: $(cat "$WORK/record.txt")"
echo "PASS: $DDS real-time, $AGENTS agents, killed $K at t = $T s (ids $killed): all dropped and recorded," \
  "run completed with $((AGENTS - K)) agents, recall $(json "$s" "d['neighbour_recall_mean']")"
