#!/usr/bin/env bash
# Ten forged JoinRequests (random tokens, pid 0, host "rogue": no local
# flocktrack-agent process); they used to take join slots unnoticed.
#   after:  sent once every real agent has joined: the world refuses and
#           counts all ten (join_requests_refused = 10) and the run equals
#           flocktrack sim.
#   before: sent before the run starts, so forged joins may take slots.
#           Honest outcome: every request beyond the n slots is refused and
#           counted (10 in all); each forged id is dropped at step 0 as a
#           silent remote agent (listed in dropped_agents, agents_final = n
#           minus them); every real agent left without a slot exits non-zero.
source "$(dirname "$0")/lib.sh"
source "$(dirname "$0")/rogue_lib.sh"
DOMAIN=$1 DDS=$2 WHEN=${3:-after}
fresh_work
if [ "$WHEN" = after ]; then
  STEPS=4250  # the whole sine run: seconds of stepping while the rogue's joins arrive
  flock_sim single
  (flock_run single; echo "$RUN_RC" > "$WORK/run.rc") &
  launcher=$!
  for _ in $(seq 600); do
    grep -q "all $AGENTS agents joined" "$WORK/run/logs/world.log" 2>/dev/null && break
    sleep 0.1
  done
  grep -q "all $AGENTS agents joined" "$WORK/run/logs/world.log" || fail "the agents did not join"
  start_rogue --mode forged-joins --count 10
  wait $launcher || true
  RUN_RC=$(cat "$WORK/run.rc")
  stop_rogue
  expect_unharmed
  [ "$(summary join_requests_refused)" = 10 ] ||
    fail "join_requests_refused $(summary join_requests_refused), expected the 10 forged ones"
  echo "PASS: after: the 10 forged joins were refused and counted; trajectories unchanged"
  exit 0
fi
start_rogue --mode forged-joins --count 10
sleep 1
flock_run single
stop_rogue
forged=$(grep -o "agent pid 0 on rogue is id [0-9]*" "$WORK/run/logs/world.log" | awk '{print $NF}' | sort -n || true)
nforged=$(echo $forged | wc -w)
[ "$(summary join_requests_refused)" = 10 ] ||
  fail "join_requests_refused $(summary join_requests_refused), expected 10 (16 requests, $AGENTS slots; $nforged forged admitted)"
for id in $forged; do
  grep -q "agent $id dropped at step 0: no control within the deadline (remote agent)" "$WORK/run/logs/world.log" ||
    fail "forged id $id was not dropped as a silent remote agent"
done
[ "$(summary agents_final)" = $((AGENTS - nforged)) ] ||
  fail "agents_final $(summary agents_final), expected $AGENTS - $nforged forged"
unassigned=$(awk '$1 ~ /^agent-/ && $3 == "-" {print $2}' "$WORK/run/logs/pids.txt")
for pid in $unassigned; do
  code=$(awk -F, -v p="$pid" '$2 == p {print $3}' "$WORK/run/logs/processes.csv")
  [ "$code" != 0 ] || fail "real agent pid $pid got no slot and exited 0 as if it had taken part"
done
echo "PASS: before: $nforged forged id(s) took slots and were dropped at step 0, $(echo $unassigned | wc -w)" \
  "real agent(s) refused and failed; all 10 extra requests counted"
