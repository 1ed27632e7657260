#!/usr/bin/env bash
# Issue 17 item 7: forged neighbour states of the right step for real ids.
# The rogue overhears each agent's Body(k) and writes that agent's step-k
# state --offset off (in q or p) before the agent itself can, so receivers
# that take the forgery first compute with it. The world's checksum covers
# the neighbours' values: each such use must be a counted miss and an
# inexact control, never a silent success, and never blamed on the honest
# agent (no rejected control, no drop).
# Args: DOMAIN DDS LAW FIELD [AHEAD]. LAW multi runs with --cells 1000,0,1,1
# (four cells around the target, which the rogue covers); single on "all".
source "$(dirname "$0")/lib.sh"
source "$(dirname "$0")/rogue_lib.sh"
DOMAIN=$1 DDS=$2 LAW=${3:-multi} FIELD=${4:-p} AHEAD=${5:-1}
fresh_work
flock_sim "$LAW"
cells=all run_args=()
[ "$LAW" = single ] || { cells=quadrants; run_args=(--cells 1000,0,1,1); }
start_rogue --mode forged-state --cells $cells --field "$FIELD" --offset 0.5 --ahead "$AHEAD"
flock_run "$LAW" "${run_args[@]}"
stop_rogue
[ "$RUN_RC" = 0 ] || fail "the run exited $RUN_RC: $(tail -2 "$WORK/launcher.txt") ($(summary reason))"
[ "$(summary completed)" = True ] || fail "the run did not complete: $(summary reason)"
[ "$(summary dropped_agents)" = "[]" ] || fail "honest agents were dropped: $(summary dropped_agents)"
[ "$(summary controls_rejected)" = 0 ] || fail "$(summary controls_rejected) honest controls rejected"
expect_positive neighbour_misses
expect_positive controls_inexact
other=$(grep -c "(other states)" "$WORK/run/logs/world.log" || true)
[ "$other" -gt 0 ] || fail "no miss was a same-count set with other values"
total=$(( $(summary controls_exact) + $(summary controls_inexact) ))
[ "$total" = $((AGENTS * STEPS)) ] || fail "exact + inexact controls = $total, expected $((AGENTS * STEPS))"
if cmp -s "$WORK/sim/final_state.csv" "$WORK/run/final_state.csv"; then changed="unchanged"; else changed="changed"; fi
echo "PASS: $LAW, forged $FIELD: $(summary neighbour_misses) misses ($other with other values), $(summary controls_inexact)" \
  "inexact controls counted, trajectories $changed; $(summary rejected_samples) forgeries rejected as conflicting"
