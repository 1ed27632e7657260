#!/usr/bin/env bash
# The paper's six runs (sine and circle x No-CoM, Single-CoM, Multi-CoM) in
# the in-process engine, then their report (Fig. 3 and Fig. 4 analogues).
# usage: scripts/paper-report.sh [OUT]   (default OUT: out/paper; figures in OUT/report)
# Add LOAD=bench-out/load.csv to draw the message-load figure too.
set -euo pipefail
cd "$(dirname "$0")/.."
OUT=${1:-out/paper}
BIN=${BIN:-build/bin}
[ -x "$BIN/flocktrack" ] || { echo "paper-report: $BIN/flocktrack not found; build first (see README)" >&2; exit 2; }
dirs=()
for scenario in sine circle; do
  for law in nocom single multi; do
    "$BIN/flocktrack" sim --scenario "scenarios/$scenario.pbtxt" --law "$law" --out "$OUT/$scenario-$law"
    dirs+=("$OUT/$scenario-$law")
  done
done
load_args=()
[ -n "${LOAD:-}" ] && load_args=(--load "$LOAD")
"$BIN/flocktrack" report "${dirs[@]}" --out "$OUT/report" "${load_args[@]}"
echo "paper-report: figures in $OUT/report"
