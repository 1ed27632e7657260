#!/usr/bin/env bash
# A RunConfig of another run id on the domain (a second
# world, or one faking it). The world refuses to share the domain: it exits
# 1 naming the other world, and the launcher fails.
source "$(dirname "$0")/lib.sh"
source "$(dirname "$0")/rogue_lib.sh"
DOMAIN=$1 DDS=$2
fresh_work
start_rogue --mode forged-config
sleep 1  # transient-local: the world gets it whenever it matches, but let it be there first
flock_run single
stop_rogue
[ "$RUN_RC" = 1 ] || fail "the launcher exited $RUN_RC, expected 1: $(tail -2 "$WORK/launcher.txt")"
grep -q "another flocktrack world" "$WORK/run/logs/world.log" ||
  fail "the world did not name the other world: $(tail -3 "$WORK/run/logs/world.log")"
echo "PASS: the world refused a domain with another run's configuration on it (exit $RUN_RC)"
