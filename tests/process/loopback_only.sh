#!/usr/bin/env bash
# Every UDP socket of every process of a run (launcher, world, agents and a
# discovery server if any) is bound to 127.x, and a capture on the machine's
# outside interface sees none of the run's packets (that interface reaches a
# real network; Cyclone DDS 0.10 once bound 10 of 15 sockets to 0.0.0.0).
source "$(dirname "$0")/lib.sh"
DOMAIN=$1 DDS=${2:-fastdds}
fresh_work
# The ports of this domain: 7400 + 700 d .. + 699, its discovery server's
# included (common/include/flocktrack/transport/domain_ports.hpp).
lo_port=$((7400 + 700 * DOMAIN)) hi_port=$((7400 + 700 * DOMAIN + 699))
outside=$(ip -o route get 1.1.1.1 2>/dev/null | awk '{for (i = 1; i < NF; i++) if ($i == "dev") print $(i + 1)}' || true)
if [ -n "$outside" ] && command -v tcpdump > /dev/null; then
  start_capture "$outside" "udp and portrange $lo_port-$hi_port"
fi
"$BIN/flocktrack" run --scenario "$SRC/scenarios/sine.pbtxt" --law multi --agents 4 --steps 1500 --dds "$DDS" \
  --domain "$DOMAIN" --out "$WORK/run" > "$WORK/launcher.txt" 2>&1 &
launcher=$!
held=
trap 'kill $launcher 2>/dev/null || true; [ -n "$held" ] && kill -CONT "$held" 2>/dev/null || true' EXIT
# Once it steps, one agent is stopped: lock-step waits for it, so every
# process and socket of the run is still there when they are listed (4
# agents run 1,500 steps in about a second: a look "during the run" without
# this came after the agents had exited).
for _ in $(seq 1 1200); do
  [ -s "$WORK/run/metrics.csv" ] && [ -s "$WORK/run/logs/pids.txt" ] && break
  sleep 0.05
done
[ -s "$WORK/run/logs/pids.txt" ] || fail "no pids.txt"
held=$(awk '$1 ~ /^agent-/ {print $2; exit}' "$WORK/run/logs/pids.txt")
[ -n "$held" ] || fail "no agent in pids.txt: $(cat "$WORK/run/logs/pids.txt")"
kill -STOP "$held" || fail "agent $held is gone before its sockets were listed (the run ended first?)"
# The launcher and all its descendants.
tree=$launcher frontier=$launcher
while [ -n "$frontier" ]; do
  frontier=$(pgrep -P "$(echo "$frontier" | paste -sd,)" || true)
  [ -n "$frontier" ] && tree="$tree $frontier"
done
pids=$(echo $tree | tr ' ' '\n' | sort -u | paste -sd'|')
for p in $(awk '{print $2}' "$WORK/run/logs/pids.txt"); do
  echo "$tree" | tr ' ' '\n' | grep -qx "$p" || fail "process $p of pids.txt is not a child of the launcher"
done
ss -uanp 2>/dev/null | grep -E "pid=($pids)," > "$WORK/sockets.txt" || true
sockets=$(grep -c . "$WORK/sockets.txt" || true)
[ "$sockets" -ge 5 ] || fail "found only $sockets UDP sockets of the run (ss -uanp): $(cat "$WORK/sockets.txt")"
bad=$(awk '{print $4}' "$WORK/sockets.txt" | grep -vE '^127\.' || true)
[ -z "$bad" ] || fail "$(echo "$bad" | wc -l) of $sockets UDP sockets bound outside 127.x ($DDS): $(echo $bad)"
kill -CONT "$held"
held=
wait $launcher || fail "run failed: $(tail -3 "$WORK/launcher.txt")"
trap - EXIT
seen=none
if [ -n "${CAPTURE_PID:-}" ]; then
  seen=$(stop_capture)
  [ "$seen" = 0 ] || fail "$seen DDS packets of the run on $outside: $(head -3 "$CAPTURE_OUT")"
fi
echo "PASS: $sockets UDP sockets of the run, all bound to 127.x ($DDS); packets on ${outside:-no outside interface}: $seen"
