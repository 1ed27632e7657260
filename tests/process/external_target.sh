#!/usr/bin/env bash
# The target from outside: a world with
# --target-from-topic and `flocktrack target` publishing the scenario's own
# motion on ft_target.
#   equal   the source starts only after every agent joined; the world waits
#           for it (no step before), and the run is bit-identical to
#           `flocktrack sim` with the built-in motion.
#   killed  the source is SIGKILLed mid-run: the world ends after
#           --target-timeout with a clear error and completed: false.
# usage: external_target.sh equal|killed DOMAIN DDS [AGENTS] [STEPS]
source "$(dirname "$0")/faults_lib.sh"
MODE=$1 DOMAIN=$2 DDS=$3 AGENTS=${4:-20} STEPS=${5:-200}
fresh_work
trap cleanup_owned EXIT

run=$WORK/run
mkdir -p "$WORK/logs"
max=$((AGENTS + 10))
timeout_s=30
[ "$MODE" = killed ] && timeout_s=3
"$BIN/flocktrack-world" --scenario "$SRC/scenarios/sine.pbtxt" --law multi --agents "$AGENTS" --steps "$STEPS" \
  --dds "$DDS" --domain "$DOMAIN" --max-participants "$max" --join-timeout 300 --out "$run" \
  --target-from-topic --target-timeout "$timeout_s" > /dev/null 2> "$WORK/logs/world.log" &
world=$!
own "$world"
agents=()
for i in $(seq 0 $((AGENTS - 1))); do
  "$BIN/flocktrack-agent" --dds "$DDS" --domain "$DOMAIN" --max-participants "$max" --join-timeout 300 \
    --log-level info > "$WORK/logs/agent-$i.log" 2>&1 &
  agents+=($!)
  own $!
done
start_target() {
  "$BIN/flocktrack" target --scenario "$SRC/scenarios/sine.pbtxt" --steps "$STEPS" --dds "$DDS" \
    --domain "$DOMAIN" --max-participants "$max" > "$WORK/logs/target.log" 2>&1 &
  source_pid=$!
  own "$source_pid"
}

if [ "$MODE" = equal ]; then
  sim_reference "$WORK/sim" multi "$AGENTS" "$STEPS"
  joined() { [ "$(grep -c "world: agent pid .* is id" "$WORK/logs/world.log")" -ge "$1" ]; }
  wait_until 300 joined "$AGENTS" || fail "only $(grep -c 'is id' "$WORK/logs/world.log") agents joined"
  sleep 3
  # Without its target the world does not step.
  alive "$world" || fail "the world exited without a target source: $(tail -3 "$WORK/logs/world.log")"
  [ ! -s "$run/metrics.csv" ] || [ "$(run_steps "$run")" = 0 ] || fail "the world stepped without its target"
  start_target
  wait_exit "$world" 600
  [ "$EXIT_CODE" = 0 ] || fail "the world exited $EXIT_CODE: $(tail -5 "$WORK/logs/world.log")"
  wait_exit "$source_pid" 30
  [ "$EXIT_CODE" = 0 ] || fail "flocktrack target exited $EXIT_CODE: $(tail -3 "$WORK/logs/target.log")"
  for i in "${!agents[@]}"; do
    wait_exit "${agents[$i]}" 30
    [ "$EXIT_CODE" = 0 ] || fail "agent $i exited $EXIT_CODE: $(tail -3 "$WORK/logs/agent-$i.log")"
  done
  assert_clean_run "$run/summary.json" "$AGENTS"
  [ "$(json "$run/summary.json" "d['controls_exact']")" = $((AGENTS * STEPS)) ] ||
    fail "controls_exact = $(json "$run/summary.json" "d['controls_exact']"), not $((AGENTS * STEPS))"
  assert_identical "$WORK/sim" "$run"
  echo "PASS: $DDS, $AGENTS agents x $STEPS steps, target from flocktrack target: bit-identical to flocktrack sim"
  exit 0
fi

[ "$MODE" = killed ] || fail "mode must be equal or killed, got '$MODE'"
start_target
wait_until 300 run_reached "$run" 20 || fail "the run never reached step 20: $(tail -3 "$WORK/logs/world.log")"
kill -KILL "$source_pid"
killed_at=$(run_steps "$run")
wait_exit "$world" 60
[ "$EXIT_CODE" = 1 ] || fail "the world exited $EXIT_CODE, not 1, after its target source died"
[ "$(json "$run/summary.json" "d['completed']")" = False ] || fail "summary.json says completed"
reason=$(json "$run/summary.json" "d.get('reason', '')")
case "$reason" in
  *"no target sample for step"*"--target-timeout"*) ;;
  *) fail "unclear reason in summary.json: '$reason'" ;;
esac
grep -q "no target sample for step" "$WORK/logs/world.log" || fail "the world's log does not say why it ended"
ended=$(run_steps "$run")
[ "$ended" -lt "$STEPS" ] || fail "the run did all $STEPS steps without its source"
for i in "${!agents[@]}"; do wait_exit "${agents[$i]}" 30; done
echo "PASS: $DDS, source killed at step $killed_at; the world stopped at step $ended: $reason"
