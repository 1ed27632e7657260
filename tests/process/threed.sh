#!/usr/bin/env bash
# In 3-D too, a lock-step distributed run gives exactly the trajectories of
# `flocktrack sim`: a dense 3-D flock (dense3d.pbtxt: 20 agents in [0, 25]^3,
# an obstacle sphere above them, 200 steps) with range-limited discovery over
# 3-D cells and regions.
# usage: threed.sh LAW DOMAIN [DDS]
source "$(dirname "$0")/lib.sh"
LAW=$1 DOMAIN=$2 DDS=${3:-fastdds}
SCENARIO="$SRC/tests/process/dense3d.pbtxt"
fresh_work
timeout 300 "$BIN/flocktrack" sim --scenario "$SCENARIO" --law "$LAW" --out "$WORK/sim" >/dev/null
timeout 600 "$BIN/flocktrack" run --scenario "$SCENARIO" --law "$LAW" --domain "$DOMAIN" --dds "$DDS" \
  --out "$WORK/run" || fail "flocktrack run failed; world log: $(tail -5 "$WORK/run/logs/world.log")"
S="$WORK/run/summary.json"
[ "$(json "$S" "d['completed']")" = True ] || fail "run not completed"
[ "$(json "$S" "d['dimensions']")" = 3 ] || fail "not a 3-D run"
[ "$(json "$S" "d['neighbour_misses']")" = 0 ] || fail "neighbour_misses = $(json "$S" "d['neighbour_misses']")"
[ "$(json "$S" "d['controls_exact'] == d['agents'] * d['steps']")" = True ] ||
  fail "not every control exact: $(json "$S" "(d['controls_exact'], d['controls_inexact'], d['controls_rejected'])")"
cmp "$WORK/sim/final_state.csv" "$WORK/run/final_state.csv" || fail "final_state.csv differs from flocktrack sim"
cmp "$WORK/sim/metrics.csv" "$WORK/run/metrics.csv" || fail "metrics.csv differs from flocktrack sim"
# The flock is really 3-D (z spread over more than a lattice distance d = 7.5 m)...
zspread=$(awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) if ($i == "qz") c = i; next }
  { z = $c; if (NR == 2 || z < lo) lo = z; if (NR == 2 || z > hi) hi = z } END { print hi - lo }' "$WORK/run/final_state.csv")
awk -v s="$zspread" 'BEGIN { exit !(s > 7.5) }' || fail "final z spread $zspread m: a flat flock"
# ...and the 3-D cells kept discovery range-limited in z too: an agent heard
# at most 1.85x its true neighbours (measured 1.67x; cells that ignore z,
# i.e. 2-D cells, give 2.04x here). Single-CoM hears everyone on purpose.
if [ "$LAW" != single ]; then
  heard=$(awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) if ($i == "state_rx_mean") c = i; next }
    { s += $c; n += 1 } END { print s / n }' "$WORK/run/load.csv")
  true_nb=$(json "$S" "d['true_neighbours_per_agent_step']")
  awk -v h="$heard" -v t="$true_nb" 'BEGIN { exit !(h <= 1.85 * t) }' ||
    fail "agents heard $heard others per step for $true_nb true neighbours (> 1.85x)"
fi
echo "PASS: 3-D, $LAW, $(json "$S" "d['agents']") agents x $(json "$S" "d['steps']") steps ($DDS): bit-identical" \
  "to flocktrack sim, z spread $zspread m, heard ${heard:-all} per agent-step (true $(json "$S" \
  "round(d['true_neighbours_per_agent_step'], 2)")), $(json "$S" "round(d['steps_per_s'], 1)") steps/s"
