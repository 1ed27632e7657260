#!/usr/bin/env bash
# The launcher's --delay MS[,JITTER]: in its own network namespace every UDP
# datagram on lo goes to NFQUEUE and is held MS ± JITTER (simulated ms in
# real time, wall ms in lock-step) by a holding process (delay_queue.hpp).
#   realtime: the run completes and every control the world applied answers a
#             body at least 2·MS old (body out, control back, both held): the
#             p05 control age is >= 2·(MS − JITTER); without the delay it is
#             ~10–20 ms. The holding process queued and released datagrams.
#   lockstep: delay costs time, never correctness: bit-identical to
#             flocktrack sim, 0 misses.
# Both: discovery (datagrams to even, metatraffic ports) is held MS wall ms,
# the samples MS / S (S the time scale, 1 in lock-step), and both kinds were
# held, and the kernel dropped none of them; every agent exits 0 (the end of
# the run reached it through the hold).
# --delay 0, -5, 5,6 (jitter > delay), 5,x, abc exit 2.
# usage: realtime_delay.sh DOMAIN DDS MODE [AGENTS] [STEPS] [MS] [JITTER]
source "$(dirname "$0")/faults_lib.sh"
DOMAIN=$1 DDS=$2 MODE=$3 AGENTS=${4:-20} STEPS=${5:-300} MS=${6:-20} JITTER=${7:-0}
fresh_work
trap cleanup_owned EXIT

# Bad values are refused (exit 2) before anything starts, naming the value.
for bad in 0 -5 5,6 5,x abc; do
  set +e
  "$BIN/flocktrack" run --scenario "$SRC/scenarios/sine.pbtxt" --agents 2 --steps 10 --domain "$DOMAIN" \
    --out "$WORK/bad" --delay "$bad" > "$WORK/bad.txt" 2>&1
  rc=$?
  set -e
  [ "$rc" = 2 ] && grep -q -- "--delay" "$WORK/bad.txt" || fail "--delay $bad: exit $rc, $(cat "$WORK/bad.txt")"
done

run=$WORK/run
if [ "$MODE" = lockstep ]; then
  sim_reference "$WORK/sim" multi "$AGENTS" "$STEPS"
  launch_and_wait "$run" "$AGENTS" --law multi --steps "$STEPS" --domain "$DOMAIN" --dds "$DDS" --delay "$MS,$JITTER"
  assert_identical "$WORK/sim" "$run"
  assert_clean_run "$S" "$AGENTS"
else
  launch_and_wait "$run" "$AGENTS" --law multi --steps "$STEPS" --domain "$DOMAIN" --dds "$DDS" "${RT[@]}" \
    --delay "$MS,$JITTER"
  [ "$(json "$S" "d['agents_final']")" = "$AGENTS" ] || fail "agents_final = $(json "$S" "d['agents_final']")"
  p05=$(json "$S" "d['control_age_ms_p05']")
  awk -v a="$p05" -v m="$MS" -v j="$JITTER" 'BEGIN { exit !(a >= 2 * (m - j)) }' ||
    fail "control age p05 $p05 ms < 2 x ($MS - $JITTER) ms: the datagrams were not held"
fi
[ "$(json "$S" "d['delay_ms'] == $MS and d['jitter_ms'] == $JITTER")" = True ] ||
  fail "delay_ms $(json "$S" "d['delay_ms']"), jitter_ms $(json "$S" "d['jitter_ms']")"
scale=$( [ "$MODE" = lockstep ] && echo 1 || echo "$RT_TIME_SCALE")
[ "$(json "$S" "abs(d['delay_wall_ms'] - $MS / $scale) < 1e-6 and d['delay_protocol_wall_ms'] == $MS")" = True ] ||
  fail "held $(json "$S" "d['delay_wall_ms']") wall ms (want $MS / $scale), discovery" \
    "$(json "$S" "d['delay_protocol_wall_ms']") (want $MS)"
[ "$(json "$S" "0 < d['delay_queued_protocol'] < d['delay_queued']")" = True ] ||
  fail "of $(json "$S" "d['delay_queued']") datagrams held, $(json "$S" "d['delay_queued_protocol']") were discovery's"
failed=$(awk -F, '$1 ~ /^agent-/ && $3 != 0' "$run/logs/processes.csv")
[ -z "$failed" ] || fail "agents exited non-zero: $failed; $(grep -h error "$run"/logs/agent-*.log | head -3)"
# The delay adds no loss: the kernel dropped nothing it should have queued
# for the holding process (a full queue, or an overrun of its socket).
[ "$(json "$S" "d['delay_dropped_queue_full'] == 0 and d['delay_dropped_socket_full'] == 0")" = True ] ||
  fail "the kernel dropped $(json "$S" "d['delay_dropped_queue_full']") datagrams at a full queue and" \
    "$(json "$S" "d['delay_dropped_socket_full']") at a full socket of the holding process"
queued=$(json "$S" "int(d['delay_queued'])")
[ "$queued" -gt 0 ] && [ "$(json "$S" "d['delay_released'] > 0.9 * d['delay_queued']")" = True ] ||
  fail "the holding process queued $queued, released $(json "$S" "d['delay_released']")"
# On INPUT: held on OUTPUT, a datagram stays charged to its sender's socket
# and a busy sender (the world at n = 120) blocks on a full send buffer.
nfq=$(awk '$1 == "Chain" {chain = $2} $3 == "NFQUEUE" && chain == "INPUT" {print $1}' "$run/logs/iptables.txt")
[ -n "$nfq" ] && [ "$nfq" -gt 0 ] || fail "no NFQUEUE rule on INPUT matched: $(cat "$run/logs/iptables.txt")"
echo "PASS: $DDS $MODE, $AGENTS agents x $STEPS steps, delay $MS ± $JITTER ms: $queued datagrams held" \
  "(max $(json "$S" "d['delay_max_held']") at once), control age p05/p50/p95" \
  "$(json "$S" "d.get('control_age_ms_p05')")/$(json "$S" "d.get('control_age_ms_p50')")/$(json "$S" "d.get('control_age_ms_p95')") ms" \
  "$( [ "$MODE" = lockstep ] && echo "(bit-identical to flocktrack sim, 0 misses)")"
