#!/usr/bin/env bash
# Loss: the repair path. World and agents run in a network namespace of the
# test's own where PROBABILITY of every UDP datagram on loopback is dropped
# (discovery included). Body, State and Control are best-effort and repeated
# while a step is open, so the run is still bit-identical to `flocktrack
# sim`, with no neighbour miss; body_resends > 0 and the DROP rule's counter
# show that datagrams were lost and repaired.
# Needs iptables (and root, for the namespace).
# usage: lockstep_loss.sh DOMAIN DDS [AGENTS] [STEPS] [PROBABILITY]
source "$(dirname "$0")/faults_lib.sh"
DOMAIN=$1 DDS=$2 AGENTS=${3:-20} STEPS=${4:-200} PROBABILITY=${5:-0.05}
command -v iptables > /dev/null ||
  fail "iptables not found (Debian package iptables; scripts/setup.sh must install it)"
command -v unshare > /dev/null || fail "unshare not found (util-linux)"
fresh_work
trap cleanup_owned EXIT

sim_reference "$WORK/sim" multi "$AGENTS" "$STEPS"
run=$WORK/run
unshare -n bash "$SRC/tests/process/lossy_netns.sh" "$PROBABILITY" "$WORK/launcher.pid" "$WORK/iptables.txt" \
  "$BIN/flocktrack" run --scenario "$SRC/scenarios/sine.pbtxt" --law multi --agents "$AGENTS" --steps "$STEPS" \
  --domain "$DOMAIN" --dds "$DDS" --out "$run" > "$WORK/launcher.txt" 2>&1 &
wrapper=$!
own "$wrapper"
wait_until 10 test -s "$WORK/launcher.pid" || fail "the namespace did not start: $(cat "$WORK/launcher.txt")"
own "$(cat "$WORK/launcher.pid")"
wait_until 600 all_ids_known "$run" "$AGENTS" || fail "not all agents joined: $(tail -3 "$WORK/launcher.txt")"
own_run "$run"
wait_exit "$wrapper" 1200
[ "$EXIT_CODE" = 0 ] || fail "flocktrack run exited $EXIT_CODE: $(tail -5 "$WORK/launcher.txt"); world: $(tail -5 "$run/logs/world.log")"

s=$run/summary.json
assert_clean_run "$s" "$AGENTS"
assert_identical "$WORK/sim" "$run"
resends=$(json "$s" "d['body_resends']")
[ "$resends" -gt 0 ] || fail "body_resends = $resends: no repair happened"
dropped=$(awk '$3 == "DROP" && /statistic/ {print $1}' "$WORK/iptables.txt")
[ -n "$dropped" ] && [ "$dropped" -gt 0 ] || fail "the DROP rule dropped nothing: $(cat "$WORK/iptables.txt")"
echo "PASS: $DDS, $AGENTS agents x $STEPS steps with $PROBABILITY UDP loss ($dropped datagrams dropped):" \
  "bit-identical to flocktrack sim, 0 misses, body_resends $resends," \
  "controls rejected $(json "$s" "d['controls_rejected']"), $(json "$s" "round(d['stepping_s'],1)") s stepping"
