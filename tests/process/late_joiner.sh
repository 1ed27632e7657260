#!/usr/bin/env bash
# Late joiner: a world and agents started by hand, the last agent LATE_S
# seconds after the others (the others, joined, wait for it). The run is
# still bit-identical to `flocktrack sim`, with no neighbour miss.
# usage: late_joiner.sh DOMAIN DDS [AGENTS] [STEPS] [LATE_S]
source "$(dirname "$0")/faults_lib.sh"
DOMAIN=$1 DDS=$2 AGENTS=${3:-20} STEPS=${4:-200} LATE_S=${5:-8}
fresh_work
trap cleanup_owned EXIT

sim_reference "$WORK/sim" multi "$AGENTS" "$STEPS"
run=$WORK/run
mkdir -p "$WORK/logs"
max=$((AGENTS + 10))
"$BIN/flocktrack-world" --scenario "$SRC/scenarios/sine.pbtxt" --law multi --agents "$AGENTS" --steps "$STEPS" \
  --dds "$DDS" --domain "$DOMAIN" --max-participants "$max" --join-timeout 300 --out "$run" \
  > /dev/null 2> "$WORK/logs/world.log" &
world=$!
own "$world"
agents=()
start_agent() {
  "$BIN/flocktrack-agent" --dds "$DDS" --domain "$DOMAIN" --max-participants "$max" --join-timeout 300 \
    --log-level info > "$WORK/logs/agent-$1.log" 2>&1 &
  agents+=($!)
  own $!
}
for i in $(seq 0 $((AGENTS - 2))); do start_agent "$i"; done
joined() { [ "$(grep -c "world: agent pid .* is id" "$WORK/logs/world.log")" -ge "$1" ]; }
wait_until 300 joined $((AGENTS - 1)) || fail "only $(grep -c 'is id' "$WORK/logs/world.log") agents joined"
early_done=$(now)
sleep "$LATE_S"
# The world is still waiting for its last agent.
alive "$world" || fail "the world exited before the last agent started: $(tail -3 "$WORK/logs/world.log")"
[ "$(grep -c "world: agent pid .* is id" "$WORK/logs/world.log")" = $((AGENTS - 1)) ] || fail "too many joined"
[ ! -s "$run/metrics.csv" ] || [ "$(run_steps "$run")" = 0 ] || fail "the world stepped without its last agent"
start_agent $((AGENTS - 1))
late=${agents[-1]}

wait_exit "$world" 900
[ "$EXIT_CODE" = 0 ] || fail "the world exited $EXIT_CODE: $(tail -5 "$WORK/logs/world.log")"
for i in "${!agents[@]}"; do
  wait_exit "${agents[$i]}" 30
  [ "$EXIT_CODE" = 0 ] || fail "agent $i (pid ${agents[$i]}) exited $EXIT_CODE: $(tail -3 "$WORK/logs/agent-$i.log")"
done
joined_at=$(log_time "$WORK/logs/world.log" "world: agent pid $late .* is id")
[ -n "$joined_at" ] || fail "no join line for the late agent (pid $late)"
gap=$(awk -v a="$early_done" -v b="$joined_at" 'BEGIN { printf "%.1f", b - a }')
awk -v g="$gap" -v l="$LATE_S" 'BEGIN { exit !(g >= l) }' || fail "the last agent joined only $gap s after the others"
assert_clean_run "$run/summary.json" "$AGENTS"
assert_identical "$WORK/sim" "$run"
echo "PASS: $DDS, $AGENTS agents x $STEPS steps, the last one joined $gap s after the others:" \
  "bit-identical to flocktrack sim, 0 misses, join_s $(json "$run/summary.json" "round(d['join_s'],1)")"
