#!/usr/bin/env bash
# A remote agent that was dropped learns it when it comes back. The world
# waits for local agents as long as their process lives, so a "remote" one
# is made honestly: an agent in a UTS namespace of its own with another host
# name (as in a container), which the world cannot watch through /proc and
# so drops after --agent-timeout of silence. Stopped with SIGSTOP until the
# world drops it, then continued, it must exit 1 saying the world dropped
# it; the run completes without it.
# usage: agent_revoked.sh DOMAIN DDS [AGENTS]
source "$(dirname "$0")/faults_lib.sh"
DOMAIN=$1 DDS=$2 AGENTS=${3:-8}
STEPS=1500 AGENT_TIMEOUT=3 REMOTE_HOST=flocktrack-remote-test
command -v unshare > /dev/null || fail "unshare not found (util-linux)"
fresh_work
trap cleanup_owned EXIT
run=$WORK/run
mkdir -p "$WORK/logs"
max=$((AGENTS + 10))
"$BIN/flocktrack-world" --scenario "$SRC/scenarios/sine.pbtxt" --law multi --agents "$AGENTS" --steps "$STEPS" \
  --dds "$DDS" --domain "$DOMAIN" --max-participants "$max" --join-timeout 120 --agent-timeout "$AGENT_TIMEOUT" \
  --out "$run" > /dev/null 2> "$WORK/logs/world.log" &
world=$!
own "$world"
agent_args=(--dds "$DDS" --domain "$DOMAIN" --max-participants "$max" --join-timeout 120 --world-timeout 60 --log-level info)
agents=()
for i in $(seq 0 $((AGENTS - 2))); do
  "$BIN/flocktrack-agent" "${agent_args[@]}" > "$WORK/logs/agent-$i.log" 2>&1 &
  agents+=($!)
  own $!
done
# unshare and sh exec in turn: $! is the agent's own pid.
unshare -u sh -c 'hostname "$0" && exec "$@"' "$REMOTE_HOST" "$BIN/flocktrack-agent" "${agent_args[@]}" \
  > "$WORK/logs/agent-remote.log" 2>&1 &
remote=$!
own "$remote"

joined_remote() { grep -qE "world: agent pid $remote on $REMOTE_HOST is id [0-9]+ .*remote" "$WORK/logs/world.log"; }
wait_until 120 joined_remote || fail "the remote agent (pid $remote) did not join as remote: $(grep 'is id' "$WORK/logs/world.log" | tail -3)"
remote_id=$(sed -nE "s/.*world: agent pid $remote on $REMOTE_HOST is id ([0-9]+) .*/\1/p" "$WORK/logs/world.log")
wait_until 120 run_reached "$run" 50 || fail "the world never reached step 50: $(tail -3 "$WORK/logs/world.log")"
kill -STOP "$remote"
stopped_at=$(now)
drop_line="world: agent $remote_id dropped at step [0-9]+: no control within the deadline \\(remote agent\\)"
dropped() { grep -qE "$drop_line" "$WORK/logs/world.log"; }
wait_until 30 dropped || fail "the stopped remote agent $remote_id was not dropped: $(tail -3 "$WORK/logs/world.log")"
dropped_after=$(awk -v a="$stopped_at" -v b="$(log_time "$WORK/logs/world.log" "$drop_line")" 'BEGIN { printf "%.1f", b - a }')
awk -v d="$dropped_after" -v l="$AGENT_TIMEOUT" 'BEGIN { exit !(d >= l - 0.05) }' ||
  fail "dropped $dropped_after s after SIGSTOP, before --agent-timeout $AGENT_TIMEOUT s"
kill -CONT "$remote"
wait_exit "$remote" 20
[ "$EXIT_CODE" = 1 ] || fail "the dropped agent exited $EXIT_CODE: $(tail -3 "$WORK/logs/agent-remote.log")"
grep -q "the world dropped this agent" "$WORK/logs/agent-remote.log" ||
  fail "the dropped agent did not say it was dropped: $(tail -3 "$WORK/logs/agent-remote.log")"

wait_exit "$world" 600
[ "$EXIT_CODE" = 0 ] || fail "the world exited $EXIT_CODE: $(tail -5 "$WORK/logs/world.log")"
for i in "${!agents[@]}"; do
  wait_exit "${agents[$i]}" 30
  [ "$EXIT_CODE" = 0 ] || fail "agent $i exited $EXIT_CODE: $(tail -3 "$WORK/logs/agent-$i.log")"
done
s=$run/summary.json
[ "$(json "$s" "d['completed']")" = True ] || fail "run not completed"
[ "$(json "$s" "d['dropped_agents']")" = "[$remote_id]" ] || fail "dropped_agents = $(json "$s" "d['dropped_agents']")"
[ "$(json "$s" "d['agents_final']")" = $((AGENTS - 1)) ] || fail "agents_final = $(json "$s" "d['agents_final']")"
echo "PASS: $DDS: remote-looking agent $remote_id (host $REMOTE_HOST) dropped $dropped_after s after SIGSTOP;" \
  "continued, it exited 1: $(grep -o 'the world dropped this agent.*' "$WORK/logs/agent-remote.log")"
