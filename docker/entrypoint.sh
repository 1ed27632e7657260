#!/bin/bash
# Entrypoint of the flocktrack image.
#
#   world [ARGS...]   flocktrack-world with flags built from FT_* variables,
#                     then ARGS
#   agent [ARGS...]   flocktrack-agent with flags from FT_* variables, then
#                     ARGS; after it ends, waits until the world has gone
#                     (see below) and exits with the agent's status
#   flocktrack ARGS   the CLI (flocktrack sim ...)
#   help              this text
#   anything else     run as a command (e.g. bash)
#
# Variables (all optional; docker/compose.yml sets them from the host's
# FT_* variables):
#   FT_SCENARIO      scenario name in /opt/flocktrack/scenarios (without
#                    .pbtxt) or a path                        [world, sine]
#   FT_LAW           nocom | single | multi                   [world, multi]
#   FT_AGENTS        agents the world waits for               [world]
#   FT_STEPS         limit the run to K steps; empty = whole scenario [world]
#   FT_JOIN_TIMEOUT  seconds the world waits for the agents   [world]
#   FT_OUT           output folder                            [world, /results]
#   FT_DDS           fastdds | cyclonedds                     [both]
#   FT_DOMAIN        DDS domain id                            [both]
#   FT_WORLD_HOST    host name of the world container         [agent, world]
#   FT_AGENT_LINGER  max seconds an agent waits for the world to go [agent, 600]
# The network itself is set by FLOCKTRACK_DDS_INTERFACE, FLOCKTRACK_DDS_PEERS,
# FLOCKTRACK_DDS_MULTICAST and FLOCKTRACK_DDS, read by the binaries; DDS
# Security by FLOCKTRACK_DDS_SECURITY (the key store), FLOCKTRACK_DDS_IDENTITY
# and FLOCKTRACK_LOCK_DIR (docker/compose.secure.yml sets them).
#
# Signals: with `init: true` docker-init is PID 1 and sends SIGTERM to this
# script's process. For the world this script has exec'd the binary, so the
# binary gets it directly; for the agent the script forwards it.
set -euo pipefail

BIN=/opt/flocktrack/bin
SCENARIOS=/opt/flocktrack/scenarios

common_args=()
[ -n "${FT_DDS:-}" ] && common_args+=(--dds "$FT_DDS")
[ -n "${FT_DOMAIN:-}" ] && common_args+=(--domain "$FT_DOMAIN")

usage() { sed -n '2,33p' "$0" | sed 's/^# \{0,1\}//'; }

# With FLOCKTRACK_DDS_SECURITY set: exit 2 with the cause when this user
# cannot read its private key or (agents) create an identity lock file,
# instead of a participant that fails later with a vaguer message; then say
# which identity the binary will take.
check_security() {
  local role=$1 store=${FLOCKTRACK_DDS_SECURITY:-}
  [ -n "$store" ] || return 0
  local identity=${FLOCKTRACK_DDS_IDENTITY:-}
  [ -n "$identity" ] || { [ "$role" = world ] && identity=world || identity=agent_0; }
  local key=$store/identities/$identity/key.pem
  if [ ! -r "$key" ]; then
    echo "flocktrack-entrypoint: DDS security: $key is not readable by uid $(id -u) gid $(id -g);" \
         "mount a key store made by flocktrack pki init (FT_KEYS) and set FT_UID/FT_GID to its owner" \
         "(see docker/README.md)" >&2
    exit 2
  fi
  local how="identity $identity"
  if [ "$role" = agent ] && [ -z "${FLOCKTRACK_DDS_IDENTITY:-}" ]; then
    local locks=${FLOCKTRACK_LOCK_DIR:-/tmp}
    if [ ! -w "$locks" ]; then
      echo "flocktrack-entrypoint: DDS security: the identity lock folder $locks is not writable by uid $(id -u)" >&2
      exit 2
    fi
    how="identity: the lowest free agent_i, claimed in $locks"
  fi
  echo "flocktrack-entrypoint: DDS security on: key store $store, $how" >&2
}

resolve_scenario() {
  local s=$1
  case "$s" in
    */*) printf '%s\n' "$s" ;;
    *.pbtxt) printf '%s\n' "$SCENARIOS/$s" ;;
    *) printf '%s\n' "$SCENARIOS/$s.pbtxt" ;;
  esac
}

role=${1:-help}
[ $# -gt 0 ] && shift

case "$role" in
  world)
    scenario=$(resolve_scenario "${FT_SCENARIO:-sine}")
    if [ ! -r "$scenario" ]; then
      echo "flocktrack-entrypoint: scenario '$scenario' not found; available:" >&2
      ls "$SCENARIOS" >&2 || true
      exit 2
    fi
    args=(--scenario "$scenario" --law "${FT_LAW:-multi}" --out "${FT_OUT:-/results}")
    [ -n "${FT_AGENTS:-}" ] && args+=(--agents "$FT_AGENTS")
    [ -n "${FT_STEPS:-}" ] && [ "${FT_STEPS}" != 0 ] && args+=(--steps "$FT_STEPS")
    [ -n "${FT_JOIN_TIMEOUT:-}" ] && args+=(--join-timeout "$FT_JOIN_TIMEOUT")
    mkdir -p "${FT_OUT:-/results}" 2>/dev/null || true
    if [ ! -w "${FT_OUT:-/results}" ]; then
      echo "flocktrack-entrypoint: ${FT_OUT:-/results} is not writable by uid $(id -u);" \
           "set FT_UID/FT_GID to the owner of the results folder (see docker/README.md)" >&2
      exit 2
    fi
    check_security world
    echo "flocktrack-entrypoint: $BIN/flocktrack-world ${args[*]} ${common_args[*]} $*" >&2
    exec "$BIN/flocktrack-world" "${args[@]}" "${common_args[@]}" "$@"
    ;;

  agent)
    check_security agent
    echo "flocktrack-entrypoint: $BIN/flocktrack-agent ${common_args[*]} $*" >&2
    "$BIN/flocktrack-agent" "${common_args[@]}" "$@" &
    child=$!
    forward() { kill -TERM "$child" 2>/dev/null || true; }
    trap forward TERM INT
    # `wait` returns early (status > 128) when a trapped signal arrives:
    # keep waiting until the agent has really exited.
    status=0
    while :; do
      wait "$child" && status=0 || status=$?
      kill -0 "$child" 2>/dev/null || break
    done
    trap - TERM INT
    # With `docker compose up --abort-on-container-exit` the first container
    # to exit stops all the others. An agent that is done must therefore not
    # exit before the world, or the world could be stopped while it writes
    # its results. Stay until the world's name no longer resolves (compose's
    # DNS drops a container that has stopped), at most FT_AGENT_LINGER s.
    world_host=${FT_WORLD_HOST:-world}
    linger=${FT_AGENT_LINGER:-600}
    if [ "$linger" != 0 ] && getent hosts "$world_host" >/dev/null 2>&1; then
      echo "flocktrack-entrypoint: agent exited ($status); waiting for $world_host to finish" >&2
      trap 'exit $status' TERM INT
      end=$((SECONDS + linger))
      while [ "$SECONDS" -lt "$end" ] && getent hosts "$world_host" >/dev/null 2>&1; do
        sleep 0.5 & wait $! || true
      done
    fi
    exit "$status"
    ;;

  flocktrack)
    exec "$BIN/flocktrack" "$@"
    ;;

  help|--help|-h)
    usage
    ;;

  *)
    exec "$role" "$@"
    ;;
esac
