#!/usr/bin/env bash
# Starved and paused: lock-step trades time, never correctness. A Multi-CoM
# run on a host whose cores are saturated by busy loops, with one agent
# (found by its world id in logs/pids.txt) stopped by SIGSTOP for PAUSE
# seconds mid-run (longer than the old 10 s agent deadline and 4 s
# neighbour wait) and then continued, completes bit-identical to
# `flocktrack sim` with no neighbour miss and nobody dropped.
# usage: lockstep_paused.sh DOMAIN DDS [AGENTS] [STEPS] [PAUSE_S] [VICTIM_ID]
source "$(dirname "$0")/faults_lib.sh"
DOMAIN=$1 DDS=$2 AGENTS=${3:-30} STEPS=${4:-300} PAUSE=${5:-15} VICTIM_ID=${6:-7}
fresh_work
trap cleanup_owned EXIT

sim_reference "$WORK/sim" multi "$AGENTS" "$STEPS"
# Both cores busy for the whole run (each loop ends by itself after 1400 s).
hogs=()
for _ in 1 2; do cpu_hog 1400; hogs+=("$HOG_PID"); done

run=$WORK/run
"$BIN/flocktrack" run --scenario "$SRC/scenarios/sine.pbtxt" --law multi --agents "$AGENTS" --steps "$STEPS" \
  --domain "$DOMAIN" --dds "$DDS" --out "$run" > "$WORK/launcher.txt" 2>&1 &
launcher=$!
own "$launcher"
wait_until 600 all_ids_known "$run" "$AGENTS" || fail "not all agents joined: $(tail -3 "$WORK/launcher.txt")"
own_run "$run"
from=$((STEPS / 4))
wait_until 900 run_reached "$run" "$from" || fail "the run never reached step $from: $(tail -3 "$run/logs/world.log")"

victim=$(pid_of_id "$run" "$VICTIM_ID")
[ -n "$victim" ] || fail "no agent with world id $VICTIM_ID in logs/pids.txt"
link=$(readlink "$run/logs/id-$VICTIM_ID.log") || fail "no logs/id-$VICTIM_ID.log"
[ "$(awk -v n="${link%.log}" '$1 == n {print $2}' "$run/logs/pids.txt")" = "$victim" ] ||
  fail "logs/id-$VICTIM_ID.log -> $link is not the log of pid $victim"
kill -STOP "$victim"
stopped_at=$(run_steps "$run")
[ "$stopped_at" -lt $((STEPS - 1)) ] || fail "the run was at step $stopped_at of $STEPS when the agent was stopped: not mid-run"
sleep "$PAUSE"
during=$(run_steps "$run")
alive "$victim" || fail "the paused agent (pid $victim) is gone"
[ "$(proc_state "$victim")" = T ] || fail "the agent (pid $victim) was not stopped: state $(proc_state "$victim")"
kill -CONT "$victim"
# Lock-step: the flock cannot get more than the step in flight ahead of a stopped agent.
[ $((during - stopped_at)) -le 1 ] || fail "the run went on from step $stopped_at to $during without agent $VICTIM_ID"

wait_exit "$launcher" 1200
[ "$EXIT_CODE" = 0 ] || fail "flocktrack run exited $EXIT_CODE: $(tail -5 "$run/logs/world.log")"
for p in "${hogs[@]}"; do kill "$p" 2> /dev/null || true; done
# The world said whom the long step waited for, the paused agent among them.
grep -qE "waits for [0-9]+ agent\(s\) after [0-9]+ s: ([0-9]+, )*$VICTIM_ID(,|$)" "$run/logs/world.log" ||
  fail "the world never reported waiting for agent $VICTIM_ID: $(grep -m3 'waits for' "$run/logs/world.log")"
# ... and the launcher said so too, where the user looks.
grep -qE "^flocktrack run: step [0-9]+ waits for [0-9]+ agent\(s\) after [0-9]+ s" "$WORK/launcher.txt" ||
  fail "the launcher never said the run was waiting: $(tail -3 "$WORK/launcher.txt")"
assert_clean_run "$run/summary.json" "$AGENTS"
assert_identical "$WORK/sim" "$run"
bad=$(awk -F, 'NR > 1 && $3 != 0 {print $1 "=" $3}' "$run/logs/processes.csv" | paste -sd' ')
[ -z "$bad" ] || fail "processes exited non-zero: $bad"
echo "PASS: $DDS, $AGENTS agents x $STEPS steps on 2 busy cores, agent $VICTIM_ID (pid $victim) stopped" \
  "$PAUSE s at step $stopped_at: bit-identical to flocktrack sim, 0 misses, none dropped," \
  "body_resends $(json "$run/summary.json" "d['body_resends']"), $(json "$run/summary.json" "round(d['stepping_s'])") s stepping"
