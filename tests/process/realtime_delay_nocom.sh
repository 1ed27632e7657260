#!/usr/bin/env bash
# Real-time agents starved of CPU under --delay: bench/faults' failed point
# (Fast DDS, nocom, --delay 5 on a loaded machine: from some step on no
# control reached the world, which dropped every agent). An agent that wakes
# less often than bodies arrive found, at each wake, a new body and a control
# already due; the body pushed the control back by half a period, so it was
# never sent (agent/src/realtime_agent.cpp, publish_state). The starvation
# here: once every agent has an id, each agent thread is reniced to 19 and
# HOGS busy loops at nice 0 (default 2 per core) take the CPU for the rest of
# the run. Passes if no agent was dropped (--agent-timeout AGENT_TIMEOUT s)
# and bodies did outpace the agents (controls_skipped > 0 in the .stats).
# Fast DDS, 10 agents: before the fix 2-9 were dropped in each of 6 runs; after it none
# in 4 (--agent-timeout 5; once 1 with 3 s). Cyclone DDS passes here either way.
# usage: realtime_delay_nocom.sh DOMAIN DDS [AGENTS] [STEPS] [MS] [HOGS] [AGENT_TIMEOUT]
source "$(dirname "$0")/faults_lib.sh"
DOMAIN=$1 DDS=$2 AGENTS=${3:-10} STEPS=${4:-1000} MS=${5:-5} HOGS=${6:-$((2 * $(nproc)))} AGENT_TIMEOUT=${7:-5}
fresh_work
trap cleanup_owned EXIT

run=$WORK/run
"$BIN/flocktrack" run --scenario "$SRC/scenarios/sine.pbtxt" --agents "$AGENTS" --out "$run" --law nocom \
  --steps "$STEPS" --domain "$DOMAIN" --dds "$DDS" "${RT[@]}" --delay "$MS" --agent-timeout "$AGENT_TIMEOUT" \
  > "$WORK/launcher.txt" 2>&1 &
launcher=$!
own "$launcher"
wait_until 300 all_ids_known "$run" "$AGENTS" || fail "not all agents joined: $(tail -3 "$WORK/launcher.txt")"
own_run "$run" || true
for pid in $(awk '$1 ~ /^agent-/ {print $2}' "$run/logs/pids.txt"); do
  for task in /proc/"$pid"/task/*; do renice -n 19 -p "${task##*/}" > /dev/null 2>&1 || true; done
done
# The hogs outlast the run's wall time (STEPS x dt / time scale), bounded by themselves.
dt=$(awk '$1 == "dt:" {print $2}' "$SRC/scenarios/sine.pbtxt")
wall=$(awk -v k="$STEPS" -v dt="$dt" -v scale="$RT_TIME_SCALE" 'BEGIN { printf "%d", k * dt / scale + 10 }')
hogs=()
for h in $(seq "$HOGS"); do
  cpu_hog "$wall"
  hogs+=("$HOG_PID")
done
wait_exit "$launcher" 600
for p in "${hogs[@]}"; do alive "$p" && kill -TERM "$p" 2> /dev/null; done  # the run is over: so are the hogs
[ "$EXIT_CODE" = 0 ] ||
  fail "flocktrack run exited $EXIT_CODE: $(tail -3 "$WORK/launcher.txt"); world: $(grep -m3 dropped "$run/logs/world.log")"
S=$run/summary.json
[ "$(json "$S" "d['completed']")" = True ] || fail "run not completed: $(json "$S" "d.get('reason')")"
[ "$(json "$S" "d['dropped_agents']")" = "[]" ] ||
  fail "dropped $(json "$S" "d['dropped_agents']") of $AGENTS: $(grep -m3 dropped "$run/logs/world.log")"
read -r sent skipped < <(cat "$run"/logs/agent-*.stats |
  awk '$1 == "controls_sent" {s += $2} $1 == "controls_skipped" {k += $2} END {print s + 0, k + 0}')
[ "$skipped" -gt 0 ] || fail "no body came before a control was sent: the agents were not starved (sent $sent)"
echo "PASS: $DDS nocom real-time, $AGENTS agents x $STEPS steps, --delay $MS, agents at nice 19 against $HOGS" \
  "busy loops: none dropped; controls sent $sent, bodies that came before the control $skipped, controls missed" \
  "$(json "$S" "d['controls_missed']")"
