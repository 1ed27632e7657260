#!/usr/bin/env bash
# Sets up, builds and runs every test: the fast unit tests, then the
# process-level tests (real processes over real DDS), the slow end-to-end
# run and the docker test. `scripts/test.sh --fast` runs the unit tests only.
set -euo pipefail
cd "$(dirname "$0")/.."

fast=0
[ "${1:-}" = "--fast" ] && fast=1

bash scripts/setup.sh
[ "$fast" = 1 ] || bash scripts/setup-docker.sh
cmake --preset release
cmake --build --preset release -j 2

run_label() {  # anchored: -L is a regular expression, and "slow" must not match e.g. "slowish"
  echo "== ctest -L $1"
  ctest --test-dir build -L "^$1\$" --output-on-failure --no-tests=error "${@:2}"
}
run_label unit -j 2
[ "$fast" = 1 ] && exit 0
run_label process
run_label slow
run_label docker
