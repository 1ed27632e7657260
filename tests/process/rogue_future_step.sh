#!/usr/bin/env bash
# Every true neighbour state echoed as step k + 100 (same values, real ids);
# such a step once took the newest-state slot and stalled the run. Agents
# keep states of steps k and k + 1 only: the echoes are rejected and counted
# (rejected_samples), and the run equals flocktrack sim at full recall.
source "$(dirname "$0")/lib.sh"
source "$(dirname "$0")/rogue_lib.sh"
DOMAIN=$1 DDS=$2
fresh_work
flock_sim single
start_rogue --mode future-step
flock_run single
stop_rogue
expect_unharmed
expect_positive rejected_samples
echo "PASS: $(summary rejected_samples) future-step states rejected; no miss; trajectories unchanged"
