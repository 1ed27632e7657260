#!/usr/bin/env bash
# Forged controls (u = 1e300, once accepted, or NaN) for every agent, sent
# the moment each Body is written, before the agent can answer. The world
# recomputes every control: the forgeries are rejected and counted, every
# real control is verified exact, and the run equals flocktrack sim.
source "$(dirname "$0")/lib.sh"
source "$(dirname "$0")/rogue_lib.sh"
DOMAIN=$1 DDS=$2 MODE=${3:-huge-control}
fresh_work
flock_sim single
start_rogue --mode "$MODE"
flock_run single
stop_rogue
expect_unharmed
expect_positive controls_rejected
[ "$(summary controls_exact)" = $((AGENTS * STEPS)) ] ||
  fail "controls_exact $(summary controls_exact), expected every one of $((AGENTS * STEPS))"
echo "PASS: $MODE: $(summary controls_rejected) forged controls rejected; $(summary controls_exact) exact; trajectories unchanged"
