#!/usr/bin/env bash
# A rogue participant publishing NaN states is ignored and counted (the whole
# run, so that the rogue is matched and heard while the flock steps: the
# per-step topics are best-effort, nothing reaches a reader matched later).
source "$(dirname "$0")/lib.sh"
DOMAIN=$1
fresh_work
"$BIN/flocktrack-rogue" --domain "$DOMAIN" --seconds 120 > "$WORK/rogue.txt" 2>&1 &
rogue=$!
trap 'kill $rogue 2>/dev/null || true' EXIT
timeout 600 "$BIN/flocktrack" sim --scenario "$SRC/scenarios/sine.pbtxt" --law single --agents 6 --steps 4250 \
  --out "$WORK/sim" >/dev/null
timeout 900 "$BIN/flocktrack" run --scenario "$SRC/scenarios/sine.pbtxt" --law single --agents 6 --steps 4250 \
  --domain "$DOMAIN" --out "$WORK/run" || fail "run failed"
kill $rogue 2>/dev/null || true
wait $rogue 2>/dev/null || true
trap - EXIT
s="$WORK/run/summary.json"
rejected=$(json "$s" "d['rejected_samples']")
[ "$rejected" -gt 0 ] || fail "no rejected sample counted (rogue: $(cat "$WORK/rogue.txt"))"
[ "$(json "$s" "d['neighbour_misses']")" = 0 ] || fail "neighbour misses"
cmp "$WORK/sim/final_state.csv" "$WORK/run/final_state.csv" || fail "rogue samples changed the trajectories"
echo "PASS: $rejected rogue samples rejected, trajectories unchanged"
