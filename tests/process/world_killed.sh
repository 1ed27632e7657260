#!/usr/bin/env bash
# A world and its agents started by hand (no launcher, so no parent-death
# signal). First the world's progress pipe is closed under it: it goes on
# stepping (it ignores SIGPIPE). Then the world is killed with SIGKILL: every
# agent exits by itself (1) once the world has been silent for
# --world-timeout (5 s, the default), saying that the world is gone.
# usage: world_killed.sh DOMAIN DDS [AGENTS]
source "$(dirname "$0")/faults_lib.sh"
DOMAIN=$1 DDS=$2 AGENTS=${3:-4}
WORLD_TIMEOUT=5 SLACK=3
fresh_work
trap cleanup_owned EXIT
run=$WORK/run
mkdir -p "$WORK/logs"
max=$((AGENTS + 10))
# The world's stdout is a FIFO whose reader leaves after the first line.
mkfifo "$WORK/progress.fifo"
head -n 1 < "$WORK/progress.fifo" > "$WORK/progress-first.txt" &
reader=$!
own "$reader"
"$BIN/flocktrack-world" --scenario "$SRC/scenarios/sine.pbtxt" --law multi --agents "$AGENTS" --steps 4000 \
  --dds "$DDS" --domain "$DOMAIN" --max-participants "$max" --join-timeout 120 --out "$run" --progress \
  > "$WORK/progress.fifo" 2> "$WORK/logs/world.log" &
world=$!
own "$world"
agents=()
for i in $(seq 0 $((AGENTS - 1))); do
  "$BIN/flocktrack-agent" --dds "$DDS" --domain "$DOMAIN" --max-participants "$max" --join-timeout 120 \
    --world-timeout "$WORLD_TIMEOUT" --log-level info > "$WORK/logs/agent-$i.log" 2>&1 &
  agents+=($!)
  own $!
done

# SIGPIPE: the reader is gone, and the world steps on, writing progress lines.
wait_exit "$reader" 180
[ -s "$WORK/progress-first.txt" ] || fail "the world printed no progress line"
wait_until 120 run_reached "$run" 1 || fail "the world never stepped: $(tail -3 "$WORK/logs/world.log")"
after_close=$(run_steps "$run")
wait_until 120 run_reached "$run" $((after_close + 20)) ||
  fail "the world stopped stepping once its stdout closed (at step $(run_steps "$run")): $(tail -3 "$WORK/logs/world.log")"
alive "$world" || fail "the world is gone after its stdout closed"
for i in "${!agents[@]}"; do alive "${agents[$i]}" || fail "agent $i exited early: $(tail -3 "$WORK/logs/agent-$i.log")"; done

# The world killed: the agents notice its silence and leave.
at_kill=$(run_steps "$run")
[ "$at_kill" -lt 3900 ] || fail "the run was nearly over ($at_kill steps) before the world was killed"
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
  grep -qE "no sign of the world for ${WORLD_TIMEOUT}000 ms while waiting for .*: it is gone" "$WORK/logs/agent-$i.log" ||
    fail "agent $i did not say the world is gone: $(tail -3 "$WORK/logs/agent-$i.log")"
  times+=("$took")
done
echo "PASS: $DDS: the world stepped on after its stdout closed (steps $after_close -> $at_kill);" \
  "killed, its $AGENTS agents left by themselves after ${times[*]} s, naming the silent world"
