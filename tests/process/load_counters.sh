#!/usr/bin/env bash
# The load counters are exact on a scripted run: 3 agents in a line at
# x = 2, 10, 18 (8 m apart, r = 9): 0-1 and 1-2 are neighbours, 0 and 2 are
# not. Cells are 3 m (x = 2 in cell 0, 10 in cell 3, 18 in cell 6; 18 m
# regions: 0 and 1 on region topic r0, 2 on r1) and an agent subscribes to
# the cells within r + 1 = 10 m: agent 0 reaches x <= 12 (cells -3..4),
# agent 2 x >= 8 (cells 2..9), so neither hears the other at all. Own
# samples are not counted. So per step, by hand:
#   Multi-CoM: received 1 + 2 + 1 = 4 states, used 4, true neighbours 4
#   Single-CoM: received 2 + 2 + 2 = 6 = n(n - 1), used 4
# usage: load_counters.sh DOMAIN [DDS]
source "$(dirname "$0")/lib.sh"
DOMAIN=$1 DDS=${2:-fastdds}
STEPS=20
fresh_work
printf 'id,qx,qy,px,py\n0,2,100,0,0\n1,10,100,0,0\n2,18,100,0,0\n' > "$WORK/line.csv"
for law in multi single; do
  timeout 600 "$BIN/flocktrack" run --scenario "$SRC/scenarios/sine.pbtxt" --law $law --initial "$WORK/line.csv" \
    --steps $STEPS --dds "$DDS" --domain "$DOMAIN" --out "$WORK/$law" > /dev/null || fail "$law run failed"
done
s="$WORK/multi/summary.json"
check() {  # check FILE EXPR EXPECTED
  got=$(json "$1" "$2")
  [ "$got" = "$3" ] || fail "$(basename "$(dirname "$1")"): $2 = $got, expected $3"
}
# Totals over the run: mean per agent-step x 3 agents x STEPS steps.
total() { echo "round($1 * 3 * $STEPS, 9)"; }
check "$WORK/multi/summary.json" "$(total "d['neighbour_samples_rx_per_agent_step']['mean']") == $((4 * STEPS))" True
check "$WORK/multi/summary.json" "$(total "d['neighbour_samples_used_per_agent_step']") == $((4 * STEPS))" True
check "$WORK/multi/summary.json" "$(total "d['true_neighbours_per_agent_step']") == $((4 * STEPS))" True
check "$WORK/multi/summary.json" "d['neighbour_samples_rx_per_agent_step']['p95'] == 2" True
check "$WORK/single/summary.json" "$(total "d['neighbour_samples_rx_per_agent_step']['mean']") == $((6 * STEPS))" True
check "$WORK/single/summary.json" "$(total "d['neighbour_samples_used_per_agent_step']") == $((4 * STEPS))" True
check "$WORK/single/summary.json" "d['neighbour_samples_rx_per_agent_step']['mean'] == 2" True
# Every step wrote a load row whose true-neighbour mean is 4/3.
rows=$(awk -F, 'NR > 1 && $8 + 0 > 1.3333 && $8 + 0 < 1.3334' "$WORK/multi/load.csv" | wc -l)
[ "$rows" = $STEPS ] || fail "load.csv: $rows of $STEPS rows with 4/3 true neighbours per agent"
# NeighbourState payload: 4-byte encapsulation + id + step + 6 doubles = 60 bytes (XCDR1).
check "$WORK/multi/summary.json" "d['neighbour_misses']" 0
echo "PASS: Multi-CoM received exactly $((4 * STEPS)) states, Single-CoM exactly $((6 * STEPS)) = n(n-1)*steps ($DDS)"
