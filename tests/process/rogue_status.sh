#!/usr/bin/env bash
# RunStatus{Aborted} every 200 ms from outside the run (one such sample used
# to end every agent: the run id was never checked).
# forged-status (another run id): agents ignore a status of another run (and
# say so once). copied-status (the run's own id, read from ft_config): what
# must hold is the same, the run equals flocktrack sim: agents take a status
# only from the world's participant (the one that sent the run configuration).
source "$(dirname "$0")/lib.sh"
source "$(dirname "$0")/rogue_lib.sh"
DOMAIN=$1 DDS=$2 MODE=${3:-forged-status}
fresh_work
flock_sim single
start_rogue --mode "$MODE"
flock_run single
stop_rogue
expect_unharmed
if [ "$MODE" = copied-status ]; then
  warned=$(grep -l "ignored a run status of this run from participant" "$WORK"/run/logs/agent-*.log | wc -l)
  [ "$warned" -gt 0 ] || fail "no agent saw the copied status (rogue: $(cat "$WORK/rogue.txt"))"
  echo "PASS: copied-status: $warned of $AGENTS agents ignored an Aborted status with the run's own id from a" \
    "participant other than the world; trajectories unchanged"
  exit 0
fi
warned=$(grep -l "ignored a run status of another run" "$WORK"/run/logs/agent-*.log | wc -l)
[ "$warned" -gt 0 ] || fail "no agent saw the forged status (rogue: $(cat "$WORK/rogue.txt"))"
echo "PASS: $warned of $AGENTS agents ignored the forged Aborted status; trajectories unchanged"
