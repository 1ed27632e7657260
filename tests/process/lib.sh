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

# Fails if any UDP socket of the given PIDs is bound to a non-loopback address.
check_loopback_only() {
  local pids="$1" bad
  bad=$(ss -uanp 2>/dev/null | grep -E "pid=($pids)," | awk '{print $4}' | grep -vE '^(127\.|\[::1\]|\[::ffff:127\.)' || true)
  [ -z "$bad" ] || fail "sockets bound outside loopback: $bad"
}
