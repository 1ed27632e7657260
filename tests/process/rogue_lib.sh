# Shared by the rogue_*.sh tests (forged controls, states, statuses, joins):
# a flock of real agent processes on one DDS domain with flocktrack-rogue
# attacking it from outside.
# Sourced after lib.sh. $ROGUE overrides the rogue binary (to point these
# tests at an older build's binaries: BIN=<old>/bin ROGUE=<old rogue>).
ROGUE=${ROGUE:-$BIN/flocktrack-rogue}
AGENTS=6 STEPS=${STEPS:-300}

# flock_sim LAW: the in-process oracle's run in $WORK/sim.
flock_sim() {
  timeout 300 "$BIN/flocktrack" sim --scenario "$SRC/scenarios/sine.pbtxt" --law "$1" --agents $AGENTS --steps $STEPS \
    --out "$WORK/sim" > /dev/null || fail "flocktrack sim failed"
}

# start_rogue ARGS...: the rogue on $DOMAIN/$DDS in the background ($ROGUE_PID).
start_rogue() {
  "$ROGUE" --domain "$DOMAIN" --dds "$DDS" --agents $AGENTS --seconds 300 "$@" > "$WORK/rogue.txt" 2>&1 &
  ROGUE_PID=$!
  trap 'kill $ROGUE_PID 2>/dev/null || true' EXIT
}
stop_rogue() {
  kill "$ROGUE_PID" 2>/dev/null || true
  wait "$ROGUE_PID" 2>/dev/null || true
  trap - EXIT
}

# flock_run LAW [flocktrack run ARGS...]: sets RUN_RC; output in $WORK/run.
# Bounded: a run that hangs is stopped after 240 s (and fails the caller's checks).
flock_run() {
  local law=$1
  shift
  set +e
  timeout -s INT 240 "$BIN/flocktrack" run --scenario "$SRC/scenarios/sine.pbtxt" --law "$law" --agents $AGENTS \
    --steps $STEPS --domain "$DOMAIN" --dds "$DDS" --join-timeout 60 --agent-timeout 5 --out "$WORK/run" "$@" \
    > "$WORK/launcher.txt" 2>&1
  RUN_RC=$?
  set -e
}

# summary KEY: a field of the run's summary.json ("missing" when absent, as in older builds).
summary() {
  [ -f "$WORK/run/summary.json" ] || fail "no summary.json (launcher: $(tail -2 "$WORK/launcher.txt"))"
  json "$WORK/run/summary.json" "d.get('$1', 'missing')"
}

# The run finished every step with every agent, exit 0, as the oracle did.
expect_unharmed() {
  [ "$RUN_RC" = 0 ] || fail "the run exited $RUN_RC: $(tail -2 "$WORK/launcher.txt")"
  [ "$(summary completed)" = True ] || fail "the run did not complete: $(summary reason)"
  [ "$(summary agents_final)" = $AGENTS ] || fail "agents_final $(summary agents_final), expected $AGENTS"
  [ "$(summary dropped_agents)" = "[]" ] || fail "agents dropped: $(summary dropped_agents)"
  [ "$(summary neighbour_misses)" = 0 ] || fail "neighbour misses: $(summary neighbour_misses)"
  cmp "$WORK/sim/final_state.csv" "$WORK/run/final_state.csv" || fail "the attack changed the trajectories"
  cmp "$WORK/sim/metrics.csv" "$WORK/run/metrics.csv" || fail "the attack changed the metrics"
}

# expect_positive KEY: a counter of summary.json is > 0.
expect_positive() {
  local v
  v=$(summary "$1")
  [[ "$v" =~ ^[0-9]+$ ]] && [ "$v" -gt 0 ] || fail "$1 is $v, expected > 0 (rogue: $(cat "$WORK/rogue.txt"))"
}
