#!/usr/bin/env bash
# A lock-step distributed run gives exactly the trajectories of `flocktrack sim`.
# CELLS: passed as --cells; "=SCHEME": not passed, but the launcher must say
# that the run uses SCHEME (its default for these vendors).
# usage: lockstep_equal.sh LAW DOMAIN [AGENTS] [STEPS] [DDS] [AGENT_DDS] [CELLS]
source "$(dirname "$0")/lib.sh"
LAW=$1 DOMAIN=$2 AGENTS=${3:-30} STEPS=${4:-300} DDS=${5:-fastdds} AGENT_DDS=${6:-$DDS} CELLS=${7:-}
cells=()
case "$CELLS" in
  "") ;;
  =*) CELLS=${CELLS#=} ;;
  *) cells=(--cells "$CELLS") ;;
esac
fresh_work
timeout 300 "$BIN/flocktrack" sim --scenario "$SRC/scenarios/sine.pbtxt" --law "$LAW" --agents "$AGENTS" \
  --steps "$STEPS" --out "$WORK/sim" >/dev/null
timeout 1500 "$BIN/flocktrack" run --scenario "$SRC/scenarios/sine.pbtxt" --law "$LAW" --agents "$AGENTS" \
  --steps "$STEPS" --domain "$DOMAIN" --dds "$DDS" --agent-dds "$AGENT_DDS" "${cells[@]}" --out "$WORK/run" \
  2> "$WORK/launcher.txt" || fail "flocktrack run failed: $(tail -3 "$WORK/launcher.txt"); world log: $(tail -5 "$WORK/run/logs/world.log")"
if [ -n "$CELLS" ]; then
  line=$(grep -m1 '^flocktrack run: [0-9]* agents, ' "$WORK/launcher.txt")
  [[ "$line" == *", cells $CELLS,"* ]] || fail "the run did not use cells $CELLS: $line"
fi
[ "$(json "$WORK/run/summary.json" "d['completed']")" = True ] || fail "run not completed"
misses=$(json "$WORK/run/summary.json" "d['neighbour_misses']")
[ "$misses" = 0 ] || fail "neighbour_misses = $misses"
cmp "$WORK/sim/final_state.csv" "$WORK/run/final_state.csv" || fail "final_state.csv differs from flocktrack sim"
cmp "$WORK/sim/metrics.csv" "$WORK/run/metrics.csv" || fail "metrics.csv differs from flocktrack sim"
# Every process's memory was sampled: 0 < private <= PSS <= RSS (KiB).
awk -F, 'NR > 1 && !($8 > 0 && $8 <= $7 && $7 <= $6) { bad = bad " " $1 } END { if (bad) { print bad; exit 1 } }' \
  "$WORK/run/logs/processes.csv" > "$WORK/memory_bad.txt" || fail "processes.csv memory columns off for:$(cat "$WORK/memory_bad.txt")"
echo "PASS: $LAW, $AGENTS agents x $STEPS steps ($DDS world, $AGENT_DDS agents${CELLS:+, cells $CELLS}): bit-identical to flocktrack sim," \
  "steps/s $(json "$WORK/run/summary.json" "round(d['steps_per_s'],1)")"
