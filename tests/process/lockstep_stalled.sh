#!/usr/bin/env bash
# Paused is waited for, stuck is reported. A world and AGENTS agents started by
# hand in a network namespace of the test's own, the world with
# --stall-timeout STALL_S:
#   1. one agent is stopped (SIGSTOP) for three stall timeouts and continued:
#      the run waits for it and goes on (a paused agent is not a stall);
#   2. another agent, running as uid 65534, has every datagram it sends
#      dropped (iptables owner match): it runs, but no control of it comes.
#      The world ends the run within STALL_S (plus its checks) as failed,
#      naming the agent, with completed: false in summary.json, and every
#      agent exits by itself.
# usage: lockstep_stalled.sh DOMAIN DDS [AGENTS] [STALL_S]
set -euo pipefail
if [ "${FLOCKTRACK_IN_NETNS:-}" != 1 ]; then
  command -v unshare > /dev/null || { echo "FAIL: unshare not found (util-linux)" >&2; exit 1; }
  FLOCKTRACK_IN_NETNS=1 exec unshare -n bash "$0" "$@"
fi
source "$(dirname "$0")/faults_lib.sh"
DOMAIN=$1 DDS=$2 AGENTS=${3:-4} STALL_S=${4:-4}
NOBODY=65534
command -v iptables > /dev/null || fail "iptables not found"
command -v setpriv > /dev/null || fail "setpriv not found (util-linux)"
[ "$(readlink /proc/self/ns/net)" != "$(readlink /proc/1/ns/net)" ] || fail "not in a network namespace of our own"
ip link set lo up
fresh_work
trap cleanup_owned EXIT
run=$WORK/run
mkdir -p "$WORK/logs"
chmod 755 "$WORK"
max=$((AGENTS + 10))
"$BIN/flocktrack-world" --scenario "$SRC/scenarios/sine.pbtxt" --law multi --agents "$AGENTS" \
  --dds "$DDS" --domain "$DOMAIN" --max-participants "$max" --join-timeout 120 --stall-timeout "$STALL_S" \
  --out "$run" > /dev/null 2> "$WORK/logs/world.log" &
world=$!
own "$world"
agents=()
for i in $(seq 0 $((AGENTS - 1))); do
  # The last agent runs as another user, so that its traffic alone can be cut.
  as=()
  [ "$i" = $((AGENTS - 1)) ] && as=(setpriv --reuid="$NOBODY" --regid="$NOBODY" --clear-groups)
  "${as[@]}" "$BIN/flocktrack-agent" --dds "$DDS" --domain "$DOMAIN" --max-participants "$max" \
    --join-timeout 120 --log-level info > "$WORK/logs/agent-$i.log" 2>&1 &
  agents+=($!)
  own $!
done
paused=${agents[0]} stuck=${agents[-1]}
id_of() { sed -n "s/.*world: agent pid $1 .*is id \([0-9]*\).*/\1/p" "$WORK/logs/world.log" | head -1; }
wait_until 120 run_reached "$run" 20 || fail "the run never reached step 20: $(tail -3 "$WORK/logs/world.log")"
stuck_id=$(id_of "$stuck")
[ -n "$stuck_id" ] || fail "no id for the agent of pid $stuck in the world's log"

# 1. Paused for three stall timeouts: waited for.
kill -STOP "$paused"
stopped_at=$(run_steps "$run")
sleep $((3 * STALL_S))
alive "$world" || fail "the world ended while an agent was paused: $(tail -3 "$WORK/logs/world.log")"
[ "$(proc_state "$paused")" = T ] || fail "the agent (pid $paused) was not stopped: state $(proc_state "$paused")"
during=$(run_steps "$run")
[ $((during - stopped_at)) -le 1 ] || fail "the run went on from step $stopped_at to $during without the paused agent"
kill -CONT "$paused"
wait_until 60 run_reached "$run" $((during + 5)) ||
  fail "the run did not go on after the agent was continued: $(tail -3 "$WORK/logs/world.log")"

# 2. Running but cut off: a stall, reported.
iptables -A OUTPUT -o lo -m owner --uid-owner "$NOBODY" -j DROP
cut=$(now)
wait_exit "$world" $((STALL_S + 30))
took=$(elapsed_since "$cut")
[ "$EXIT_CODE" = 1 ] || fail "the world exited $EXIT_CODE, not 1, after the stall: $(tail -3 "$WORK/logs/world.log")"
line=$(grep -m1 "made no progress for" "$WORK/logs/world.log") || fail "no stall message: $(tail -3 "$WORK/logs/world.log")"
case "$line" in
  *"(--stall-timeout)"*"(ids "*"$stuck_id"*) ;;
  *) fail "the stall message does not name --stall-timeout and agent $stuck_id: $line" ;;
esac
[ "$(json "$run/summary.json" "d['completed']")" = False ] || fail "summary.json says the stalled run completed"
json "$run/summary.json" "d.get('reason', '')" | grep -q "made no progress" ||
  fail "summary.json's reason is not the stall: $(json "$run/summary.json" "d.get('reason')")"
for i in "${!agents[@]}"; do
  wait_exit "${agents[$i]}" 30
  [ "$EXIT_CODE" != 0 ] || fail "agent $i (pid ${agents[$i]}) exited 0 from a failed run"
done
echo "PASS: $DDS, $AGENTS agents: paused $((3 * STALL_S)) s at step $stopped_at and waited for;" \
  "agent $stuck_id cut off at step $during+: the world failed in $took s (--stall-timeout $STALL_S), every agent gone"
