#!/usr/bin/env bash
# A secured 6-agent run with three flocktrack-rogue participants on its
# domain, each trying to overhear the world's bodies and answer them with
# forged controls (u = 1e300):
#  - outsider: no DDS Security. It must hear no body (so it sends nothing).
#  - observer: authenticated, permissions without any write: it must not get
#    an ft_control writer (the rogue fails creating it).
#  - insider: authenticated as a spare agent identity (agent_6), which may
#    write ft_control: the positive control. It hears bodies and sends; the
#    world's own checks reject its forgeries (counted), as in unsecured runs.
# The run stays bit-identical to flocktrack sim.
# usage: secure_outsiders.sh DOMAIN DDS
source "$SRC/tests/process/lib.sh"
source "$(dirname "$0")/lib.sh"
DOMAIN=$1 DDS=$2 AGENTS=6 STEPS=${STEPS:-2000}  # long enough for the rogues to authenticate and match
fresh_work
make_store $((AGENTS + 1))
secure_sim single $AGENTS $STEPS
rogue() {  # rogue NAME [ENV...]: flocktrack-rogue in the background, pid in ROGUE_<NAME>
  local name=$1
  shift
  env "$@" "$BIN/flocktrack-rogue" --domain "$DOMAIN" --dds "$DDS" --mode huge-control --agents $AGENTS \
    --seconds 300 > "$WORK/$name.txt" 2>&1 &
  eval "ROGUE_$name=$!"
}
rogue outsider -u FLOCKTRACK_DDS_SECURITY -u FLOCKTRACK_DDS_IDENTITY
rogue observer FLOCKTRACK_DDS_SECURITY="$KEYS" FLOCKTRACK_DDS_IDENTITY=observer
rogue insider FLOCKTRACK_DDS_SECURITY="$KEYS" FLOCKTRACK_DDS_IDENTITY=agent_$AGENTS
trap 'kill $ROGUE_outsider $ROGUE_observer $ROGUE_insider 2>/dev/null || true' EXIT
secure_run single $AGENTS $STEPS "$DOMAIN" "$DDS" "$WORK/run" --agent-timeout 5
for name in outsider insider; do kill -INT "$(eval echo \$ROGUE_$name)" 2>/dev/null || true; done
set +e
for name in outsider observer insider; do
  for _ in $(seq 50); do kill -0 "$(eval echo \$ROGUE_$name)" 2>/dev/null || break; sleep 0.2; done
  kill -KILL "$(eval echo \$ROGUE_$name)" 2>/dev/null
  wait "$(eval echo \$ROGUE_$name)"
  eval "RC_$name=$?"
done
set -e
trap - EXIT
expect_equal_to_sim "$WORK/run"
grep -q 'huge-control: sent 0 samples' "$WORK/outsider.txt" ||
  fail "the unauthenticated outsider heard the flock: $(tail -2 "$WORK/outsider.txt")"
[ "$RC_observer" != 0 ] || fail "the observer (no write permission) ran to the end: $(tail -2 "$WORK/observer.txt")"
grep -qi 'writer' "$WORK/observer.txt" || fail "the observer failed, but not creating its writer: $(tail -2 "$WORK/observer.txt")"
sent=$(sed -n 's/.*huge-control: sent \([0-9]*\) samples.*/\1/p' "$WORK/insider.txt")
[ "${sent:-0}" -gt 0 ] || fail "the authenticated insider heard no body (the test proves nothing): $(tail -2 "$WORK/insider.txt")"
rejected=$(json "$WORK/run/summary.json" "d['controls_rejected']")
[ "$rejected" -gt 0 ] || fail "the insider's $sent forged controls were not counted as rejected"
echo "PASS: $DDS: outsider heard nothing; observer refused an ft_control writer ($(grep -i -m1 writer "$WORK/observer.txt"));" \
  "insider sent $sent forged controls, $rejected rejected; run bit-identical to flocktrack sim"
