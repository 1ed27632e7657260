#!/usr/bin/env bash
# Real-time mode with the launcher's --pause: K agents SIGSTOPped at
# simulated time T for D wall seconds, longer than --agent-timeout. The rule
# (docs/realtime.md): their last control is held until --agent-timeout
# passes without a new one, then they are dropped and the world's roster
# gives their ids to no one; on SIGCONT each reads that and exits 1 saying so.
# usage: realtime_paused.sh DOMAIN DDS [AGENTS] [STEPS] [K] [T] [D] [AGENT_TIMEOUT]
source "$(dirname "$0")/faults_lib.sh"
DOMAIN=$1 DDS=$2 AGENTS=${3:-20} STEPS=${4:-600} K=${5:-2} T=${6:-0.3} D=${7:-4} AGENT_TIMEOUT=${8:-2}
fresh_work
trap cleanup_owned EXIT

run=$WORK/run
launch_and_wait "$run" "$AGENTS" --law multi --steps "$STEPS" --domain "$DOMAIN" --dds "$DDS" "${RT[@]}" \
  --agent-timeout "$AGENT_TIMEOUT" --pause "$K@$T,$D"
s=$S
paused=$(json "$s" "' '.join(map(str, sorted(d['paused'])))")
[ "$(json "$s" "len(d['paused'])")" = "$K" ] || fail "paused = $(json "$s" "d['paused']"), wanted $K"
[ "$(json "$s" "sorted(d['dropped_agents']) == sorted(d['paused']) and d['killed'] == []")" = True ] ||
  fail "dropped $(json "$s" "d['dropped_agents']"), paused $(json "$s" "d['paused']")"
for id in $paused; do
  grep -qE "world: agent $id dropped at step [0-9]+: no new control for [0-9]+ ms" "$run/logs/world.log" ||
    fail "no drop line for paused id $id: $(grep -m3 dropped "$run/logs/world.log")"
  log=$run/logs/id-$id.log
  grep -q "the world dropped this agent" "$log" || fail "paused id $id did not learn it was dropped: $(tail -3 "$log")"
  pid=$(pid_of_id "$run" "$id")
  code=$(awk -F, -v p="$pid" '$2 == p {print $3}' "$run/logs/processes.csv")
  [ "$code" = 1 ] || fail "paused id $id (pid $pid) exited $code, wanted 1"
done
echo "PASS: $DDS real-time, $AGENTS agents, $K paused at t = $T s for $D s (ids $paused), --agent-timeout" \
  "$AGENT_TIMEOUT s: held, then dropped; on resuming each exited 1 saying so; run completed with" \
  "$(json "$s" "d['agents_final']") agents"
