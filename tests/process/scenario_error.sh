#!/usr/bin/env bash
# A scenario error gives exit 2 before any process starts.
source "$(dirname "$0")/lib.sh"
fresh_work
sed 's/radius: 24/radius: -3/' "$SRC/scenarios/sine.pbtxt" > "$WORK/bad.pbtxt"
set +e
"$BIN/flocktrack" run --scenario "$WORK/bad.pbtxt" --law multi --agents 3 --out "$WORK/run" 2> "$WORK/err.txt"
rc=$?
set -e
[ "$rc" = 2 ] || fail "exit code $rc, expected 2"
grep -q "obstacles\[0\].radius must be > 0, got -3" "$WORK/err.txt" || fail "message: $(cat "$WORK/err.txt")"
[ ! -e "$WORK/run" ] || fail "the launcher created the run folder (started processes?)"
"$BIN/flocktrack" run --scenario "$WORK/missing.pbtxt" 2>/dev/null && fail "missing file accepted"
set +e; "$BIN/flocktrack" run --scenario "$SRC/scenarios/sine.pbtxt" --dds nosuchdds 2> "$WORK/err2.txt"; rc=$?; set -e
[ "$rc" = 2 ] || fail "unknown vendor: exit $rc"
grep -q "nosuchdds" "$WORK/err2.txt" || fail "vendor message: $(cat "$WORK/err2.txt")"
# Launcher options checked before any process starts (--join-timeout 0 was an
# uncaught exception, exit 134, after the run folder was made; --wave -1 was
# exit 1 after the world had started).
set +e; "$BIN/flocktrack" run --scenario "$SRC/scenarios/sine.pbtxt" --agents 3 --join-timeout 0 --out "$WORK/run3" 2> "$WORK/err3.txt"; rc=$?; set -e
[ "$rc" = 2 ] || fail "--join-timeout 0: exit $rc, expected 2"
grep -q -- "--join-timeout must be in \[1, 86400\], got 0" "$WORK/err3.txt" || fail "--join-timeout message: $(cat "$WORK/err3.txt")"
[ ! -e "$WORK/run3" ] || fail "--join-timeout 0: the launcher created the run folder (started processes?)"
set +e; "$BIN/flocktrack" run --scenario "$SRC/scenarios/sine.pbtxt" --agents 3 --wave -1 --out "$WORK/run4" 2> "$WORK/err4.txt"; rc=$?; set -e
[ "$rc" = 2 ] || fail "--wave -1: exit $rc, expected 2"
grep -q -- "--wave must be in \[0, 10000\], got -1" "$WORK/err4.txt" || fail "--wave message: $(cat "$WORK/err4.txt")"
! grep -qE "logs in|started" "$WORK/err4.txt" || fail "--wave -1: the launcher started the run: $(cat "$WORK/err4.txt")"
[ ! -e "$WORK/run4" ] || fail "--wave -1: the launcher created the run folder (started processes?)"
# Timeouts in seconds, checked by the launcher (they used to reach the world and fail it).
for opt in --agent-timeout --stall-timeout; do
  rm -rf "$WORK/run6"
  set +e; "$BIN/flocktrack" run --scenario "$SRC/scenarios/sine.pbtxt" --agents 3 $opt 0 --out "$WORK/run6" 2> "$WORK/err6.txt"; rc=$?; set -e
  [ "$rc" = 2 ] || fail "$opt 0: exit $rc, expected 2"
  grep -qF -- "$opt must be > 0 and <= 86400 seconds, got 0" "$WORK/err6.txt" || fail "$opt message: $(cat "$WORK/err6.txt")"
  [ ! -e "$WORK/run6" ] || fail "$opt 0: the launcher created the run folder (started processes?)"
done
# --join: checked before anything starts, in the launcher and in sim alike.
expect_join_error() {  # expect_join_error MESSAGE ARGS...: exit 2, MESSAGE on stderr, no run folder
  local msg=$1 rc
  shift
  rm -rf "$WORK/run5"
  set +e; "$BIN/flocktrack" "$@" --scenario "$SRC/scenarios/sine.pbtxt" --agents 3 --out "$WORK/run5" 2> "$WORK/err5.txt"; rc=$?; set -e
  [ "$rc" = 2 ] || fail "$*: exit $rc, expected 2"
  grep -qF -- "$msg" "$WORK/err5.txt" || fail "$*: message: $(cat "$WORK/err5.txt")"
  [ ! -e "$WORK/run5" ] || fail "$*: the run folder was created"
}
for cmd in run sim; do
  expect_join_error "K must be 1.." $cmd --join 0@0.1
  expect_join_error "T must be within the run" $cmd --join 2@99 --steps 300
  expect_join_error "T must be > 0" $cmd --join 2@0
  expect_join_error "takes K@T" $cmd --join 2
  expect_join_error "law consensus" $cmd --join 2@0.1 --law consensus
  expect_join_error "T falls after the run's last step" $cmd --join 2@0.5995 --steps 300
done
echo "PASS: bad scenario, unknown vendor, --join-timeout 0, --wave -1 and bad --join exit 2 before any process starts"
