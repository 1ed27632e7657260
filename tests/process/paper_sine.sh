#!/usr/bin/env bash
# The full paper sine scenario (4250 steps) with N agent processes (the
# paper's 120 by default) and Multi-CoM: completes with zero neighbour misses
# and the same summary as flocktrack sim.
# usage: paper_sine.sh DOMAIN [DDS] [N]
source "$(dirname "$0")/lib.sh"
DOMAIN=$1 DDS=${2:-fastdds} N=${3:-120}
fresh_work
"$BIN/flocktrack" sim --scenario "$SRC/scenarios/sine.pbtxt" --law multi --agents "$N" --out "$WORK/sim" >/dev/null
timeout 3000 "$BIN/flocktrack" run --scenario "$SRC/scenarios/sine.pbtxt" --law multi --agents "$N" --dds "$DDS" \
  --domain "$DOMAIN" --out "$WORK/run" || fail "run failed: $(tail -5 "$WORK/run/logs/world.log")"
s="$WORK/run/summary.json"
[ "$(json "$s" "d['neighbour_misses']")" = 0 ] || fail "neighbour misses $(json "$s" "d['neighbour_misses']")"
[ "$(json "$s" "d['agents_final']")" = "$N" ] || fail "agents dropped: $(json "$s" "d['dropped_agents']")"
for key in err_mean_last30 err_max_last30 err_final min_pair_dist components_final gap_count steps; do
  a=$(json "$WORK/sim/summary.json" "d['$key']"); b=$(json "$s" "d['$key']")
  [ "$a" = "$b" ] || fail "$key: sim $a, distributed $b"
done
cmp "$WORK/sim/final_state.csv" "$WORK/run/final_state.csv" || fail "final state differs"
echo "PASS: $N processes, 4250 steps, summary equal to flocktrack sim;" \
  "join $(json "$s" "round(d['join_s'],1)") s, stepping $(json "$s" "round(d['stepping_s'],1)") s," \
  "$(json "$s" "round(d['steps_per_s'],1)") steps/s"
