#!/usr/bin/env bash
# Real-time mode: 30 agents on their own clocks, the world on its scaled wall
# clock (time scale 0.1, 50 Hz controls), optionally PROBABILITY of every UDP
# datagram dropped in the launcher's own network namespace (--loss). The run
# completes, summary.json reports mode, recall, state and control ages and
# controls missed, and the flock ends near the lock-step flock: the mean
# distance between an agent's final position in the two runs is at most
# BOUND (a fraction) of the mean distance the lock-step agents moved, and
# err_mean_last30 differs by at most BOUND of the lock-step value.
# (Lock-step is bit-identical to flocktrack sim, which is the reference.)
# usage: realtime.sh DOMAIN DDS [AGENTS] [STEPS] [PROBABILITY] [BOUND]
source "$(dirname "$0")/faults_lib.sh"
DOMAIN=$1 DDS=$2 AGENTS=${3:-30} STEPS=${4:-300} PROBABILITY=${5:-0} BOUND=${6:-0.25}
fresh_work
trap cleanup_owned EXIT

sim_reference "$WORK/sim" multi "$AGENTS" "$STEPS"
run=$WORK/run
loss=()
[ "$PROBABILITY" = 0 ] || loss=(--loss "$PROBABILITY")
launch_and_wait "$run" "$AGENTS" --law multi --steps "$STEPS" --domain "$DOMAIN" --dds "$DDS" "${RT[@]}" "${loss[@]}"
s=$S
[ "$(json "$s" "d['mode']")" = realtime ] || fail "mode = $(json "$s" "d['mode']")"
[ "$(json "$s" "d['agents_final']")" = "$AGENTS" ] || fail "agents_final = $(json "$s" "d['agents_final']")"
recall=$(json "$s" "d['neighbour_recall_mean']")
[ "$(json "$s" "0 < d['neighbour_recall_mean'] <= 1")" = True ] || fail "neighbour_recall_mean = $recall"
for key in state_age_ms_p95 control_age_ms_p95; do
  [ "$(json "$s" "d['$key'] is not None and d['$key'] >= 0")" = True ] || fail "$key = $(json "$s" "d['$key']")"
done
[ "$(json "$s" "d['controls_missed'] >= 0 and d['loss'] == $PROBABILITY")" = True ] ||
  fail "controls_missed $(json "$s" "d['controls_missed']"), loss $(json "$s" "d['loss']")"
[ "$(json "$s" "d['killed'] == [] and d['paused'] == [] and d['joined'] == []")" = True ] || fail "faults in a clean run"
[ "$(run_steps "$run")" = "$STEPS" ] || fail "metrics.csv has $(run_steps "$run") steps"
if [ "$PROBABILITY" != 0 ]; then
  dropped=$(awk '$3 == "DROP" && /statistic/ {print $1}' "$run/logs/iptables.txt")
  [ -n "$dropped" ] && [ "$dropped" -gt 0 ] || fail "the DROP rule dropped nothing: $(cat "$run/logs/iptables.txt")"
fi

# Against lock-step: final positions and the tracking error.
read -r ratio deviation moved _ < <(/usr/bin/python3 - "$WORK/sim" "$run" <<'PY'
import csv, math, sys
def final(p): return {int(r['id']): (float(r['qx']), float(r['qy'])) for r in csv.DictReader(open(p))}
def initial(p): return {int(r['id']): (float(r['qx']), float(r['qy'])) for r in csv.DictReader(open(p)) if r['step'] == '0'}
ref, run = sys.argv[1], sys.argv[2]
q0, a, b = initial(ref + '/snapshots.csv'), final(ref + '/final_state.csv'), final(run + '/final_state.csv')
ids = sorted(set(a) & set(b))
moved = sum(math.dist(a[i], q0[i]) for i in ids) / len(ids)
dev = sum(math.dist(a[i], b[i]) for i in ids) / len(ids)
print(f"{dev / moved:.4f} {dev:.3f} {moved:.3f} {len(ids)}")
PY
)
err_ls=$(json "$WORK/sim/summary.json" "d['err_mean_last30']")
err_rt=$(json "$s" "d['err_mean_last30']")
err_rel=$(awk -v a="$err_rt" -v b="$err_ls" 'BEGIN { d = (a - b) / b; printf "%.4f", d < 0 ? -d : d }')
awk -v r="$ratio" -v b="$BOUND" 'BEGIN { exit !(r <= b) }' ||
  fail "final positions $deviation m from lock-step's on average, $ratio of the $moved m moved (bound $BOUND)"
awk -v r="$err_rel" -v b="$BOUND" 'BEGIN { exit !(r <= b) }' ||
  fail "err_mean_last30 $err_rt against lock-step $err_ls: relative difference $err_rel (bound $BOUND)"
echo "PASS: $DDS real-time, $AGENTS agents x $STEPS steps, loss $PROBABILITY${dropped:+ ($dropped datagrams dropped)}:" \
  "recall $recall, state age p95 $(json "$s" "d['state_age_ms_p95']") ms, control age p95" \
  "$(json "$s" "d['control_age_ms_p95']") ms, controls missed $(json "$s" "d['controls_missed']")," \
  "final positions $deviation m from lock-step ($ratio of $moved m moved), err_mean_last30 $err_rt vs $err_ls" \
  "(relative $err_rel, bound $BOUND)"
