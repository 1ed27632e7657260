#!/usr/bin/env bash
# The launcher's --join K@T in lock-step: K new agent processes
# start when the world reaches the first step at or after T; that step waits
# for them, the world gives them the next ids and places them at the flock's
# rear, exactly as `flocktrack sim --join K@T` does. So the run is
# bit-identical to sim with the joins, with 0 misses and every control exact;
# the joiners are in summary.json (`joined_late`), in the roster (their
# neighbours take their states: no sample rejected), and in final_state.csv.
# PLACEMENT front runs the sine scenario with `join_placement: "front"`.
# usage: lockstep_join.sh DOMAIN DDS [LAW] [AGENTS] [STEPS] [K] [T] [PLACEMENT]
source "$(dirname "$0")/faults_lib.sh"
DOMAIN=$1 DDS=$2 LAW=${3:-multi} AGENTS=${4:-20} STEPS=${5:-300} K=${6:-3} T=${7:-0.3} PLACEMENT=${8:-rear}
fresh_work
trap cleanup_owned EXIT

scenario=$SRC/scenarios/sine.pbtxt
if [ "$PLACEMENT" != rear ]; then
  scenario=$WORK/sine-$PLACEMENT.pbtxt
  { cat "$SRC/scenarios/sine.pbtxt"; echo "join_placement: \"$PLACEMENT\""; } > "$scenario"
fi
timeout 300 "$BIN/flocktrack" sim --scenario "$scenario" --law "$LAW" --agents "$AGENTS" \
  --steps "$STEPS" --join "$K@$T" --out "$WORK/sim" > /dev/null || fail "flocktrack sim --join failed"
run=$WORK/run
SCENARIO=$scenario launch_and_wait "$run" "$AGENTS" --law "$LAW" --steps "$STEPS" --domain "$DOMAIN" --dds "$DDS" --join "$K@$T"
for pid in $(run_pids "$run"); do
  ! kill -0 "$pid" 2> /dev/null || fail "pid $pid of the run outlived the launcher"
done
want=$(seq -s ', ' "$AGENTS" $((AGENTS + K - 1)))
assert_clean_run "$S" $((AGENTS + K))
[ "$(json "$S" "d['joined_late']")" = "[$want]" ] || fail "joined_late = $(json "$S" "d['joined_late']"), wanted [$want]"
[ "$(json "$WORK/sim/summary.json" "d['joined_late']")" = "[$want]" ] || fail "sim's joined_late differs"
assert_identical "$WORK/sim" "$run"
[ "$(json "$S" "d['rejected_samples']")" = 0 ] || fail "rejected_samples = $(json "$S" "d['rejected_samples']")"
exact=$(json "$S" "d['controls_exact']")
step=$(grep -oE "starting $K joining agents at step [0-9]+" "$WORK/launcher.txt" | grep -oE "[0-9]+$") ||
  fail "the launcher did not start the joiners: $(tail -3 "$WORK/launcher.txt")"
[ "$exact" = $((AGENTS * step + (AGENTS + K) * (STEPS - step))) ] ||
  fail "controls_exact = $exact, wanted $AGENTS x $step + $((AGENTS + K)) x $((STEPS - step))"
for id in $(seq "$AGENTS" $((AGENTS + K - 1))); do
  grep -q "world: agent $id joined at step $step at the flock's $PLACEMENT" "$run/logs/world.log" ||
    fail "no join line for id $id at step $step: $(grep -m3 'joined at step' "$run/logs/world.log")"
done
echo "PASS: $DDS lock-step $LAW, $AGENTS agents + $K joined at step $step at the $PLACEMENT (t >= $T s; ids $want):" \
  "bit-identical to flocktrack sim --join, 0 misses, $exact controls exact, no sample rejected"
