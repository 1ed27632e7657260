#!/usr/bin/env bash
# Every DDS socket of a run is bound to loopback (DESIGN §6b).
source "$(dirname "$0")/lib.sh"
DOMAIN=$1 DDS=${2:-fastdds}
fresh_work
"$BIN/flocktrack" run --scenario "$SRC/scenarios/sine.pbtxt" --law multi --agents 4 --steps 1500 --dds "$DDS" \
  --domain "$DOMAIN" --out "$WORK/run" > "$WORK/launcher.txt" 2>&1 &
launcher=$!
trap 'kill $launcher 2>/dev/null || true' EXIT
for _ in $(seq 1 600); do
  [ -s "$WORK/run/metrics.csv" ] && [ "$(wc -l < "$WORK/run/metrics.csv")" -gt 20 ] && break
  sleep 0.5
done
pids=$(awk '{print $2}' "$WORK/run/logs/pids.txt" | paste -sd'|')
[ -n "$pids" ] || fail "no pids"
sockets=$(ss -uanp 2>/dev/null | grep -cE "pid=($pids)," || true)
[ "$sockets" -gt 0 ] || fail "found no UDP socket of the run (ss -uanp)"
check_loopback_only "$pids"
wait $launcher || fail "run failed"
trap - EXIT
echo "PASS: $sockets UDP sockets of the run, all on loopback ($DDS)"
