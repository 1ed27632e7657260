#!/usr/bin/env bash
# Sets up, builds and runs every test: the fast unit tests (with the bounded
# fuzz harness, label fuzz), then the process-level tests (real processes
# over real DDS), the slow end-to-end run and the docker test.
# Last, the sanitizer stage builds with AddressSanitizer +
# UndefinedBehaviorSanitizer (`cmake --preset asan`, build-asan/) and runs the
# unit tests and a representative subset of process tests under them.
#   scripts/test.sh          everything (what CI runs)
#   scripts/test.sh --fast   the unit tests only
#   scripts/test.sh --asan   the sanitizer stage only
set -euo pipefail
cd "$(dirname "$0")/.."

mode=all
case "${1:-}" in
  --fast) mode=fast ;;
  --asan) mode=asan ;;
  "") ;;
  *) echo "usage: scripts/test.sh [--fast|--asan]" >&2; exit 2 ;;
esac

run_label() {  # DIR LABEL ARGS...; anchored: -L is a regular expression, and "slow" must not match e.g. "slowish"
  echo "== ctest --test-dir $1 -L $2"
  ctest --test-dir "$1" -L "^$2\$" --output-on-failure --no-tests=error "${@:3}"
}

# The process tests most exposed to hostile or broken input: lock-step on
# each vendor and mixed, forged and absurd samples, a killed agent.
asan_process_tests='^process\.(scenario_error|lockstep_equal\.(fastdds\.multi|cyclonedds\.single|mixed_multi)|agent_killed|rogue\.(nan_control|huge_control|future_step|forged_state|forged_config))$'

asan_stage() {
  cmake --preset asan
  cmake --build --preset asan -j 2
  # Every report to a file of its own (a process test may not look at an
  # agent's stderr); any file there fails the stage. exitcode 86: never one
  # of the programs' own codes.
  local reports; reports="$(mktemp -d)"
  # new_delete_type_mismatch=0: Debian's libfastrtps 2.9 deletes every
  # RTPSWriter/RTPSReader through a base of another size than it allocated
  # (its statistics mixin, StatisticsWriterImpl), in the library alone; with
  # the check on, every Fast DDS process aborts the first time it deletes an
  # endpoint. Every other ASan and UBSan check stays on.
  export ASAN_OPTIONS="detect_leaks=1:exitcode=86:strict_string_checks=1:new_delete_type_mismatch=0:log_path=$reports/asan"
  export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:exitcode=86:log_path=$reports/ubsan"
  local status=0
  run_label build-asan unit -j 2 || status=$?
  echo "== ctest --test-dir build-asan (process subset)"
  ctest --test-dir build-asan -R "$asan_process_tests" --output-on-failure --no-tests=error || status=$?
  if compgen -G "$reports/*" >/dev/null; then
    echo "== sanitizer reports:"
    for f in "$reports"/*; do echo "--- $f"; head -60 "$f"; done
    status=1
  fi
  return "$status"
}

bash scripts/setup.sh
if [ "$mode" = asan ]; then asan_stage; exit; fi
[ "$mode" = fast ] || bash scripts/setup-docker.sh
cmake --preset release
cmake --build --preset release -j 2

run_label build unit -j 2
[ "$mode" = fast ] && exit 0
run_label build process
run_label build slow
run_label build docker
run_label build multihost
run_label build swarm
asan_stage
