#!/usr/bin/env bash
# Every DDS socket of a run is bound to loopback, and a capture on the
# machine's outside interface sees none of the run's packets (DESIGN §6b).
source "$(dirname "$0")/lib.sh"
DOMAIN=$1 DDS=${2:-fastdds}
fresh_work
[ "$DDS" = cyclonedds ] && ALLOW_ANY=1
# The RTPS ports of this domain (7400 + 250 d ...) and the discovery server's.
lo_port=$((7400 + 250 * DOMAIN)) hi_port=$((7400 + 250 * DOMAIN + 249))
outside=$(ip -o route get 1.1.1.1 2>/dev/null | awk '{for (i = 1; i < NF; i++) if ($i == "dev") print $(i + 1)}' || true)
if [ -n "$outside" ] && command -v tcpdump > /dev/null; then
  start_capture "$outside" "udp and (portrange $lo_port-$hi_port or port $((11811 + DOMAIN)))"
fi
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
seen=none
if [ -n "${CAPTURE_PID:-}" ]; then
  seen=$(stop_capture)
  [ "$seen" = 0 ] || fail "$seen DDS packets of the run on $outside: $(head -3 "$CAPTURE_OUT")"
fi
echo "PASS: $sockets UDP sockets of the run, all on loopback ($DDS); packets on ${outside:-no outside interface}: $seen"
