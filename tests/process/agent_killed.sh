#!/usr/bin/env bash
# An agent killed with SIGKILL mid-run is dropped; the run completes with a
# complete record. The world learns of the death from the kernel (the agent
# runs on this host), so the drop comes promptly: within 3 s of the kill,
# although --agent-timeout (the deadline for remote agents) is 30 s.
# usage: agent_killed.sh DOMAIN [DDS] [VICTIM_ID]
source "$(dirname "$0")/faults_lib.sh"
DOMAIN=$1 DDS=${2:-fastdds} VICTIM_ID=${3:-3} STEPS=3000
fresh_work
trap cleanup_owned EXIT
run=$WORK/run
"$BIN/flocktrack" run --scenario "$SRC/scenarios/sine.pbtxt" --law multi --agents 8 --steps "$STEPS" \
  --domain "$DOMAIN" --dds "$DDS" --agent-timeout 30 --out "$run" > "$WORK/launcher.txt" 2>&1 &
launcher=$!
own "$launcher"
# Wait (bounded) until the run is stepping, then kill one agent.
wait_until 300 all_ids_known "$run" 8 || fail "not all agents joined: $(tail -3 "$WORK/launcher.txt")"
own_run "$run"
victim=$(pid_of_id "$run" "$VICTIM_ID")
[ -n "$victim" ] || fail "no agent with world id $VICTIM_ID in logs/pids.txt"
# 8 agents step ~1,500 steps/s here, faster than this script polls: stop the
# victim once the run steps (lock-step then waits for it), so the kill is
# mid-run however fast the machine, and kill it stopped.
wait_until 300 run_reached "$run" 1 || fail "the run never stepped"
kill -STOP "$victim"
sleep 0.5
at=$(run_steps "$run")
[ "$at" -lt $((STEPS - 1)) ] || fail "the run was at step $at of $STEPS when the victim was stopped: not mid-run"
killed_at=$(now)
kill -9 "$victim"
wait_exit "$launcher" 600
[ "$EXIT_CODE" = 0 ] || fail "launcher failed (exit $EXIT_CODE): $(cat "$WORK/launcher.txt")"
s="$run/summary.json"
[ "$(json "$s" "d['completed']")" = True ] || fail "run not completed"
[ "$(json "$s" "len(d['dropped_agents'])")" = 1 ] || fail "dropped: $(json "$s" "d['dropped_agents']")"
[ "$(json "$s" "d['dropped_agents']")" = "[$VICTIM_ID]" ] || fail "dropped $(json "$s" "d['dropped_agents']"), killed id $VICTIM_ID"
[ "$(json "$s" "d['agents_final']")" = 7 ] || fail "agents_final"
[ "$(json "$s" "d['steps']")" = "$STEPS" ] || fail "steps"
frames=$(record_frames "$run/record.pb")
# header + the steps + 1 drop + end
[ "$frames" = "frames=$((STEPS + 3)) end=1" ] || fail "record: $frames"
kill -0 "$victim" 2>/dev/null && fail "victim still alive"

# Dropped because its process is gone, promptly.
drop_line="world: agent $VICTIM_ID dropped at step [0-9]+: its process \\(pid $victim\\) is gone"
grep -qE "$drop_line" "$run/logs/world.log" || fail "no drop line for agent $VICTIM_ID: $(grep -m3 dropped "$run/logs/world.log")"
dropped_at=$(log_time "$run/logs/world.log" "$drop_line")
delay=$(awk -v a="$killed_at" -v b="$dropped_at" 'BEGIN { printf "%.2f", b - a }')
awk -v d="$delay" 'BEGIN { exit !(d >= -0.01 && d < 3) }' || fail "the drop came $delay s after the kill (limit 3 s)"
# The record says so too.
set +e; "$BIN/flocktrack" record "$run" > "$WORK/record.txt" 2>&1; rc=$?; set -e
[ "$rc" = 0 ] || fail "flocktrack record: exit $rc: $(cat "$WORK/record.txt")"
grep -q "1 dropped, end" "$WORK/record.txt" || fail "record: $(cat "$WORK/record.txt")"
grep -q "7 alive at step $STEPS; dropped: $VICTIM_ID\$" "$WORK/record.txt" || fail "record: $(cat "$WORK/record.txt")"
echo "PASS: $DDS: killed agent $VICTIM_ID (pid $victim) at step $at, dropped $delay s after SIGKILL," \
  "run completed with $(json "$s" "d['agents_final']") agents, record $frames"
