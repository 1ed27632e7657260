#!/usr/bin/env bash
# An agent killed with SIGKILL mid-run is dropped; the run completes with a
# complete record.
source "$(dirname "$0")/lib.sh"
DOMAIN=$1
fresh_work
"$BIN/flocktrack" run --scenario "$SRC/scenarios/sine.pbtxt" --law multi --agents 8 --steps 400 \
  --domain "$DOMAIN" --agent-timeout 2 --out "$WORK/run" > "$WORK/launcher.txt" 2>&1 &
launcher=$!
trap 'kill $launcher 2>/dev/null || true' EXIT
# Wait (bounded) until the run is stepping, then kill one agent.
for _ in $(seq 1 600); do
  [ -s "$WORK/run/metrics.csv" ] && [ "$(wc -l < "$WORK/run/metrics.csv")" -gt 50 ] && break
  sleep 0.5
done
[ "$(wc -l < "$WORK/run/metrics.csv")" -gt 50 ] || fail "run never reached step 50"
victim=$(awk '$1=="agent-3"{print $2}' "$WORK/run/logs/pids.txt")
kill -9 "$victim"
wait $launcher || fail "launcher failed: $(cat "$WORK/launcher.txt")"
trap - EXIT
s="$WORK/run/summary.json"
[ "$(json "$s" "d['completed']")" = True ] || fail "run not completed"
[ "$(json "$s" "len(d['dropped_agents'])")" = 1 ] || fail "dropped: $(json "$s" "d['dropped_agents']")"
[ "$(json "$s" "d['agents_final']")" = 7 ] || fail "agents_final"
[ "$(json "$s" "d['steps']")" = 400 ] || fail "steps"
frames=$(record_frames "$WORK/run/record.pb")
# header + 400 steps + 1 drop + end
[ "$frames" = "frames=403 end=1" ] || fail "record: $frames"
kill -0 "$victim" 2>/dev/null && fail "victim still alive"
echo "PASS: killed agent dropped ($(json "$s" "d['dropped_agents']")), run completed, record $frames"
