# Shared helpers of the process-level tests. Each test script gets:
#   $BIN (folder with flocktrack, flocktrack-world, flocktrack-agent),
#   $SRC (source tree), $WORK (a fresh folder of its own).
set -euo pipefail

fail() { echo "FAIL: $*" >&2; exit 1; }

# json FILE EXPR: evaluates a Python expression over the parsed JSON `d`.
json() { /usr/bin/python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print($2)" "$1"; }

fresh_work() { rm -rf "$WORK"; mkdir -p "$WORK"; }

# Frames of a record.pb: prints "frames=N end=0|1"; exits non-zero on a torn
# frame other than the last.
record_frames() {
  /usr/bin/python3 - "$1" <<'PY'
import sys
data = open(sys.argv[1], 'rb').read()
i = frames = 0; last_tag = None
while i < len(data):
    size = shift = 0
    while True:
        if i >= len(data): break
        b = data[i]; i += 1; size |= (b & 0x7f) << shift; shift += 7
        if not b & 0x80: break
    if i + size > len(data): break  # torn last frame: readable up to here
    last_tag = data[i] >> 3 if size else None
    i += size; frames += 1
print(f"frames={frames} end={1 if last_tag == 4 else 0}")
PY
}

# Fails if any UDP socket of the given PIDs is bound to an address other than
# loopback. ALLOW_ANY=1 would let wildcard (0.0.0.0) sockets pass; no test
# sets it: Cyclone DDS 0.10 binds its receive sockets to the wildcard, but the
# backend pins them to the interface address (transport/cyclonedds/src/
# bind_pin.hpp), so both vendors are held to loopback.
check_loopback_only() {
  local pids="$1" allowed='^(127\.|\[::1\]|\[::ffff:127\.)' bad
  [ "${ALLOW_ANY:-0}" = 1 ] && allowed='^(127\.|\[::1\]|\[::ffff:127\.|0\.0\.0\.0:|\*:)'
  bad=$(ss -uanp 2>/dev/null | grep -E "pid=($pids)," | awk '{print $4}' | grep -vE "$allowed" || true)
  [ -z "$bad" ] || fail "sockets bound outside loopback: $bad"
}

# start_capture IFACE FILTER: counts packets matching FILTER on IFACE until
# stop_capture; prints nothing. Needs tcpdump (scripts/setup.sh installs it).
start_capture() {
  CAPTURE_OUT="$WORK/capture.txt"
  tcpdump -i "$1" -n -l -p "$2" > "$CAPTURE_OUT" 2> "$WORK/capture.err" &
  CAPTURE_PID=$!
  sleep 1
}
stop_capture() {  # prints the number of packets seen
  kill "$CAPTURE_PID" 2>/dev/null || true
  wait "$CAPTURE_PID" 2>/dev/null || true
  grep -c . "$CAPTURE_OUT" || true
}
