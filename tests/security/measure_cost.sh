#!/usr/bin/env bash
# The cost of DDS Security (docs/security.md): REPS secured and unsecured
# lock-step runs of AGENTS x STEPS per vendor through secure_lockstep.sh (so
# each run is also checked bit-identical to sim), one CSV row per run:
#   rep,dds,security,join_s,first_step_s,steps_per_s,steps_per_s_after_first,wire_bytes_per_agent_step,datagrams
# usage: BIN=<build>/bin SRC=<source> WORK=<dir> measure_cost.sh DOMAIN [REPS] [AGENTS] [STEPS] [DDS...]
# Not a CTest test: a measurement, to run on a machine that is otherwise idle.
set -euo pipefail
DOMAIN=$1 REPS=${2:-3} AGENTS=${3:-30} STEPS=${4:-300}
shift $(($# < 4 ? $# : 4))
VENDORS=${*:-fastdds cyclonedds}
ROOT=$WORK
mkdir -p "$ROOT"
echo "rep,dds,security,join_s,first_step_s,steps_per_s,steps_per_s_after_first,wire_bytes_per_agent_step,datagrams"
for rep in $(seq "$REPS"); do
  for dds in $VENDORS; do
    for security in on off; do
      w="$ROOT/$dds-$security-$rep"
      SECURITY=$security WORK=$w bash "$(dirname "$0")/secure_lockstep.sh" "$DOMAIN" "$dds" "$AGENTS" "$STEPS" > "$w.txt" 2>&1 ||
        { echo "$rep,$dds,$security,FAILED: $(tail -1 "$w.txt")"; continue; }
      bytes=$(sed -n 's/.* \([0-9]*\) UDP payload bytes per agent-step.*/\1/p' "$w.txt")
      datagrams=$(sed -n 's/.* \([0-9]*\) datagrams,.*/\1/p' "$w.txt")
      python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print(','.join(str(x) for x in [sys.argv[2], sys.argv[3], sys.argv[4], round(d['join_s'],2), round(d['first_step_s'],2), round(d['steps_per_s'],1), round(d['steps_per_s_after_first'],1), sys.argv[5], sys.argv[6]]))" \
        "$w/run/summary.json" "$rep" "$dds" "$security" "$bytes" "$datagrams"
    done
  done
done
