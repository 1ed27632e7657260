# Shared by the DDS Security tests; sourced after tests/process/lib.sh
# ($BIN, $SRC, $WORK, fail, json, fresh_work).

# make_store AGENTS: a key store in $WORK/keys ($KEYS). PKI_BIN overrides the
# folder of the flocktrack that makes it (to run these tests against an older
# build without DDS Security: the tests must then fail).
make_store() {
  KEYS="$WORK/keys"
  "${PKI_BIN:-$BIN}/flocktrack" pki init "$KEYS" --agents "$1" > "$WORK/pki.txt" 2>&1 || fail "pki init: $(cat "$WORK/pki.txt")"
}

# secure_sim LAW AGENTS STEPS: the oracle in $WORK/sim.
secure_sim() {
  timeout 300 "$BIN/flocktrack" sim --scenario "$SRC/scenarios/sine.pbtxt" --law "$1" --agents "$2" --steps "$3" \
    --out "$WORK/sim" > /dev/null || fail "flocktrack sim failed"
}

# secure_run LAW AGENTS STEPS DOMAIN DDS OUT [ARGS...]: a run whose world and
# agents inherit FLOCKTRACK_DDS_SECURITY=$KEYS (the world takes identity
# "world", each agent the lowest free agent_i); SECURITY=off: the same run
# without it (the baseline of docs/security.md). Sets RUN_RC; bounded.
secure_run() {
  local law=$1 agents=$2 steps=$3 domain=$4 dds=$5 out=$6
  shift 6
  set +e
  local keys=$KEYS
  [ "${SECURITY:-on}" = off ] && keys=
  FLOCKTRACK_DDS_SECURITY="$keys" FLOCKTRACK_FASTDDS_DISCOVERY=peers timeout -s INT 900 "$BIN/flocktrack" run \
    --scenario "$SRC/scenarios/sine.pbtxt" --law "$law" --agents "$agents" --steps "$steps" --domain "$domain" \
    --dds "$dds" --join-timeout 120 --out "$out" "$@" > "$out.launcher.txt" 2>&1
  RUN_RC=$?
  set -e
}

# expect_equal_to_sim OUT: completed, no misses, bit-identical to $WORK/sim.
expect_equal_to_sim() {
  local out=$1
  [ "$RUN_RC" = 0 ] || fail "secured run exited $RUN_RC: $(tail -3 "$out.launcher.txt"); world: $(tail -3 "$out/logs/world.log" 2>/dev/null)"
  [ "$(json "$out/summary.json" "d['completed']")" = True ] || fail "secured run not completed"
  [ "$(json "$out/summary.json" "d['neighbour_misses']")" = 0 ] || fail "neighbour misses in the secured run"
  cmp "$WORK/sim/final_state.csv" "$out/final_state.csv" || fail "final_state.csv differs from flocktrack sim"
  cmp "$WORK/sim/metrics.csv" "$out/metrics.csv" || fail "metrics.csv differs from flocktrack sim"
}
