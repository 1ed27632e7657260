#!/usr/bin/env bash
# One world per DDS domain. Two worlds started by hand on one --domain: the
# second (or both) exits 1 saying another flocktrack world publishes there.
# And `flocktrack run --domain D` while another launcher holds D fails at
# once (exit 2) with a clear error, starting nothing; once that launcher is
# gone, D is free again.
# usage: foreign_world.sh DOMAIN DDS
source "$(dirname "$0")/faults_lib.sh"
DOMAIN=$1 DDS=$2
fresh_work
trap cleanup_owned EXIT
mkdir -p "$WORK/logs"

# ---- two worlds ----------------------------------------------------------------
start_world() {  # start_world NAME: a world waiting for 2 agents that never come
  "$BIN/flocktrack-world" --scenario "$SRC/scenarios/sine.pbtxt" --law multi --agents 2 --steps 100 --dds "$DDS" \
    --domain "$DOMAIN" --join-timeout 60 --out "$WORK/$1" > /dev/null 2> "$WORK/logs/$1.log" &
  WORLD_PID=$!
  own "$WORLD_PID"
}
start_world first
first=$WORLD_PID
sleep 2
alive "$first" || fail "the first world exited alone: $(tail -3 "$WORK/logs/first.log")"
start_world second
second=$WORLD_PID
wait_exit "$second" 40
[ "$EXIT_CODE" = 1 ] || fail "the second world exited $EXIT_CODE: $(tail -3 "$WORK/logs/second.log")"
grep -q "another flocktrack world" "$WORK/logs/second.log" ||
  fail "the second world did not name the other world: $(tail -3 "$WORK/logs/second.log")"
first_said="still waiting"
if wait_until 5 eval '! alive '"$first"; then
  wait_exit "$first" 1
  [ "$EXIT_CODE" = 1 ] || fail "the first world exited $EXIT_CODE: $(tail -3 "$WORK/logs/first.log")"
  grep -q "another flocktrack world" "$WORK/logs/first.log" ||
    fail "the first world exited without naming the other world: $(tail -3 "$WORK/logs/first.log")"
  first_said="exit 1 too"
else
  kill -TERM "$first"
  wait_exit "$first" 10
fi

# ---- two launchers ---------------------------------------------------------------
run_args=(--scenario "$SRC/scenarios/sine.pbtxt" --law multi --agents 2 --dds "$DDS" --domain "$DOMAIN")
"$BIN/flocktrack" run "${run_args[@]}" --steps 4000 --out "$WORK/holder" > "$WORK/holder.txt" 2>&1 &
holder=$!
own "$holder"
holds() { grep -q "on domain $DOMAIN," "$WORK/holder.txt"; }
wait_until 30 holds || fail "the first launcher did not start on domain $DOMAIN: $(cat "$WORK/holder.txt")"
wait_until 60 test -s "$WORK/holder/logs/pids.txt" && own_run "$WORK/holder"
started=$(now)
set +e
timeout 30 "$BIN/flocktrack" run "${run_args[@]}" --steps 10 --out "$WORK/intruder" > "$WORK/intruder.txt" 2>&1
rc=$?
set -e
took=$(elapsed_since "$started")
[ "$rc" = 2 ] || fail "a second launcher on domain $DOMAIN exited $rc, expected 2: $(cat "$WORK/intruder.txt")"
grep -q "DDS domain $DOMAIN is in use by another flocktrack run" "$WORK/intruder.txt" ||
  fail "the error does not say the domain is taken: $(cat "$WORK/intruder.txt")"
[ ! -e "$WORK/intruder" ] || fail "the refused launcher created $WORK/intruder"
awk -v t="$took" 'BEGIN { exit !(t < 5) }' || fail "the refusal took $took s"
alive "$holder" || fail "the first launcher died: $(tail -3 "$WORK/holder.txt")"
kill -TERM "$holder"
wait_exit "$holder" 30
[ "$EXIT_CODE" = 130 ] || fail "the interrupted launcher exited $EXIT_CODE: $(tail -3 "$WORK/holder.txt")"
# Its lease is gone with it: the domain can be claimed again.
timeout 300 "$BIN/flocktrack" run "${run_args[@]}" --steps 20 --out "$WORK/after" > "$WORK/after.txt" 2>&1 ||
  fail "a launcher on domain $DOMAIN after the holder left failed: $(tail -3 "$WORK/after.txt")"
echo "PASS: $DDS: the second world on domain $DOMAIN exited 1 naming the other (the first: $first_said);" \
  "a second launcher was refused in $took s: $(grep -o 'DDS domain .* is in use[^(]*' "$WORK/intruder.txt")"
