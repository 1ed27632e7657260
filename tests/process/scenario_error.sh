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
echo "PASS: bad scenario and unknown vendor exit 2 before any process starts"
