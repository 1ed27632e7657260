#!/usr/bin/env bash
# Identities bound to ids: a participant outside the run writes
# states and controls under the ids of real agents. The world gave each id
# to the participant whose join it answered and takes that id's controls
# only from it; agents take id j's state only from j's participant (the
# world's roster). So every forgery is rejected and counted, each agent
# logs the rogue once, and the run equals flocktrack sim.
# Args: DOMAIN DDS MODE LAW [ROGUE ARGS...]. MODE: forged-state (with
# --field/--offset/--ahead), huge-control, replay or flood. LAW multi runs
# with --cells 1000,0,1,1 (four cells around the target, which the rogue
# covers); single on "all".
source "$(dirname "$0")/lib.sh"
source "$(dirname "$0")/rogue_lib.sh"
DOMAIN=$1 DDS=$2 MODE=$3 LAW=$4
shift 4
fresh_work
flock_sim "$LAW"
cells=all run_args=()
[ "$LAW" = single ] || { cells=quadrants; run_args=(--cells 1000,0,1,1); }
start_rogue --mode "$MODE" --cells $cells "$@"
flock_run "$LAW" "${run_args[@]}"
stop_rogue
expect_unharmed
rogue_key=$(grep -ho "from participant [0-9a-f]*" "$WORK"/run/logs/*.log | sort | uniq -c | sort -rn | head -1 | awk '{print $4}')
[ -n "$rogue_key" ] || fail "no node logged a sample from a participant that does not hold its id (rogue: $(cat "$WORK/rogue.txt"))"
states=0 controls=$(summary controls_from_impostors)
case "$MODE" in
  forged-state|replay|flood)
    expect_positive rejected_samples
    states=$(summary rejected_samples)
    # Once per sender: each agent names the rogue in at most one line.
    for log in "$WORK"/run/logs/agent-*.log; do
      n=$(grep -c "participant $rogue_key" "$log" || true)
      [ "$n" -le 1 ] || fail "$log names the rogue $n times (once per sender expected)"
    done ;;
esac
case "$MODE" in
  huge-control|replay|flood)
    expect_positive controls_from_impostors
    n=$(grep -c "from participant $rogue_key" "$WORK/run/logs/world.log" || true)
    [ "$n" = 1 ] || fail "the world names the rogue $n times (once per sender expected)" ;;
esac
[ "$(summary controls_exact)" = $((AGENTS * STEPS)) ] ||
  fail "controls_exact $(summary controls_exact), expected every one of $((AGENTS * STEPS))"
echo "PASS: $MODE ($LAW, $DDS): $states forged states and $controls forged controls from participant $rogue_key" \
  "rejected and counted; $(summary controls_exact) exact controls; trajectories equal to flocktrack sim"
