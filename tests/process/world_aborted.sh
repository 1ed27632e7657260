#!/usr/bin/env bash
# A run the world abandons is no success for its agents either: a world that
# waits for 2 agents and gets 1 aborts the run after its join timeout, and
# the agent that did join exits 1 saying the world aborted the run (it used
# to exit 0, as if the run had completed).
# usage: world_aborted.sh DOMAIN DDS
source "$(dirname "$0")/faults_lib.sh"
DOMAIN=$1 DDS=$2
fresh_work
trap cleanup_owned EXIT
mkdir -p "$WORK/logs"

"$BIN/flocktrack-world" --scenario "$SRC/scenarios/sine.pbtxt" --law multi --agents 2 --steps 100 --dds "$DDS" \
  --domain "$DOMAIN" --join-timeout 8 --out "$WORK/run" > /dev/null 2> "$WORK/logs/world.log" &
world=$!
own "$world"
"$BIN/flocktrack-agent" --dds "$DDS" --domain "$DOMAIN" --max-participants 4 --join-timeout 60 \
  > /dev/null 2> "$WORK/logs/agent.log" &
agent=$!
own "$agent"

wait_exit "$world" 60
[ "$EXIT_CODE" != 0 ] || fail "the world exited 0 with 1 of 2 agents: $(tail -3 "$WORK/logs/world.log")"
wait_exit "$agent" 30
[ "$EXIT_CODE" = 1 ] || fail "the agent exited $EXIT_CODE after the world aborted: $(tail -3 "$WORK/logs/agent.log")"
grep -q "the world aborted the run" "$WORK/logs/agent.log" ||
  fail "the agent did not say the world aborted the run: $(tail -3 "$WORK/logs/agent.log")"
echo "PASS: world exit != 0, agent exit 1: $(grep -o 'the world aborted the run.*' "$WORK/logs/agent.log" | head -1)"
