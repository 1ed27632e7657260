# Helpers of the fault tests (lockstep_faults.cmake, realtime.cmake), on top of lib.sh.
# Every process a test starts is "owned" with its kernel start time, so the
# cleanup signals it by PID and never a recycled PID of someone else's.
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"

declare -A OWNED_START=()

# proc_start PID: field 22 of /proc/PID/stat (start time, clock ticks since
# boot), empty if there is no such process. The name field may hold spaces:
# count from its closing parenthesis.
proc_start() { sed 's/.*) //' "/proc/$1/stat" 2> /dev/null | awk '{print $20}'; }
proc_state() { sed 's/.*) //' "/proc/$1/stat" 2> /dev/null | awk '{print $1}'; }

own() {
  local p s
  for p in "$@"; do
    s=$(proc_start "$p" || true)  # the process may be gone already (pipefail)
    [ -n "$s" ] && OWNED_START[$p]=$s
  done
  return 0
}

# alive PID: the owned process is still there and not a zombie.
alive() {
  [ -n "${OWNED_START[$1]:-}" ] && [ "$(proc_start "$1")" = "${OWNED_START[$1]}" ] &&
    [ "$(proc_state "$1")" != Z ]
}

# Stops every owned process still running: SIGCONT (a stopped one cannot act
# on SIGTERM), SIGTERM, up to 3 s, SIGKILL.
cleanup_owned() {
  local p t any
  for p in "${!OWNED_START[@]}"; do alive "$p" && kill -CONT "$p" 2> /dev/null && kill -TERM "$p" 2> /dev/null; done
  for t in $(seq 30); do
    any=0
    for p in "${!OWNED_START[@]}"; do alive "$p" && any=1; done
    [ $any = 0 ] && break
    sleep 0.1
  done
  for p in "${!OWNED_START[@]}"; do alive "$p" && kill -KILL "$p" 2> /dev/null; done
  return 0
}

now() { date +%s.%N; }
elapsed_since() { awk -v a="$1" -v b="$(now)" 'BEGIN { printf "%.1f", b - a }'; }

# wait_until SECONDS CMD...: polls CMD every 0.2 s; non-zero if it never held.
wait_until() {
  local limit=$1 i
  shift
  for i in $(seq 1 $((limit * 5))); do
    "$@" && return 0
    sleep 0.2
  done
  "$@"
}

# wait_exit PID SECONDS: waits (bounded) for a child of this shell and sets
# EXIT_CODE; fails the test if it is still running after SECONDS.
wait_exit() {
  local pid=$1 limit=$2 i
  for i in $(seq 1 $((limit * 5))); do
    [ "$(proc_state "$pid")" = Z ] || ! kill -0 "$pid" 2> /dev/null && break
    sleep 0.2
  done
  [ "$(proc_state "$pid")" = Z ] || ! kill -0 "$pid" 2> /dev/null || fail "pid $pid still running after $limit s"
  set +e
  wait "$pid"
  EXIT_CODE=$?
  set -e
}

# Steps the run in DIR has done (metrics.csv: a header, then a row per step).
run_steps() {
  local n
  n=$( { wc -l < "$1/metrics.csv"; } 2> /dev/null || echo 0)
  echo $((n > 1 ? n - 1 : 0))
}
run_reached() { [ "$(run_steps "$1")" -ge "$2" ]; }

# logs/pids.txt of a `flocktrack run`: "<name> <pid> <world id or ->".
agents_with_ids() { awk '$1 ~ /^agent-/ && $3 != "-"' "$1/logs/pids.txt" 2> /dev/null | wc -l; }
all_ids_known() { [ "$(agents_with_ids "$1")" -ge "$2" ]; }
pid_of_id() { awk -v id="$2" '$1 ~ /^agent-/ && $3 == id {print $2}' "$1/logs/pids.txt"; }
run_pids() { awk '{print $2}' "$1/logs/pids.txt"; }
own_run() { own $(run_pids "$1"); }

# The reference: the same run by the single-process engine.
sim_reference() {  # sim_reference OUT LAW AGENTS STEPS
  timeout 300 "$BIN/flocktrack" sim --scenario "$SRC/scenarios/sine.pbtxt" --law "$2" --agents "$3" \
    --steps "$4" --out "$1" > /dev/null || fail "flocktrack sim failed"
}
assert_identical() {  # assert_identical SIM_DIR RUN_DIR
  cmp "$1/final_state.csv" "$2/final_state.csv" || fail "final_state.csv differs from flocktrack sim"
  cmp "$1/metrics.csv" "$2/metrics.csv" || fail "metrics.csv differs from flocktrack sim"
}
# assert_clean_run SUMMARY AGENTS: completed, no misses, nobody dropped.
assert_clean_run() {
  [ "$(json "$1" "d['completed']")" = True ] || fail "run not completed: $(json "$1" "d.get('reason')")"
  [ "$(json "$1" "d['neighbour_misses']")" = 0 ] || fail "neighbour_misses = $(json "$1" "d['neighbour_misses']")"
  [ "$(json "$1" "d['dropped_agents']")" = "[]" ] || fail "dropped_agents = $(json "$1" "d['dropped_agents']")"
  [ "$(json "$1" "d['agents_final']")" = "$2" ] || fail "agents_final = $(json "$1" "d['agents_final']")"
}

# log_time FILE REGEX: the epoch seconds of the first spdlog line matching
# REGEX ("[YYYY-mm-dd HH:MM:SS.mmm] ...", local time); empty if none.
log_time() {
  /usr/bin/python3 - "$1" "$2" <<'PY'
import datetime, re, sys
pattern = re.compile(sys.argv[2])
for line in open(sys.argv[1], errors="replace"):
    m = re.match(r"\[(\d{4}-\d\d-\d\d \d\d:\d\d:\d\d\.\d+)\]", line)
    if m and pattern.search(line):
        print(datetime.datetime.strptime(m.group(1), "%Y-%m-%d %H:%M:%S.%f").timestamp())
        break
PY
}

# cpu_hog SECONDS: one busy loop, bounded by itself; its PID in HOG_PID (owned).
cpu_hog() {
  /usr/bin/python3 -c '
import sys, time
end = time.monotonic() + float(sys.argv[1])
while time.monotonic() < end:
    pass' "$1" &
  HOG_PID=$!
  own "$HOG_PID"
}

# The preamble of the real-time launcher tests (realtime*.sh, join, delay).
RT_TIME_SCALE=0.1
RT=(--mode realtime --time-scale "$RT_TIME_SCALE" --control-hz 50)
# launch_and_wait RUN AGENTS [flocktrack run args...]: runs `flocktrack run`
# on the sine scenario ($SCENARIO if set) with --agents AGENTS --out RUN (its output in
# $WORK/launcher.txt), owns it and, once AGENTS have ids, its children;
# waits (bounded) for it to end and fails unless it exited 0 and the run
# completed. Sets S to RUN/summary.json.
launch_and_wait() {
  local run=$1 agents=$2 launcher
  shift 2
  "$BIN/flocktrack" run --scenario "${SCENARIO:-$SRC/scenarios/sine.pbtxt}" --agents "$agents" --out "$run" "$@" \
    > "$WORK/launcher.txt" 2>&1 &
  launcher=$!
  own "$launcher"
  wait_until 300 all_ids_known "$run" "$agents" || fail "not all agents joined: $(tail -3 "$WORK/launcher.txt")"
  own_run "$run" || true  # own() fails under pipefail for a process already gone (a killed agent)
  wait_exit "$launcher" 600
  [ "$EXIT_CODE" = 0 ] ||
    fail "flocktrack run exited $EXIT_CODE: $(tail -5 "$WORK/launcher.txt"); world: $(tail -5 "$run/logs/world.log")"
  S=$run/summary.json
  [ "$(json "$S" "d['completed']")" = True ] || fail "run not completed: $(json "$S" "d.get('reason')")"
}
