#!/usr/bin/env bash
# Runs a command in the network namespace this script is started in (by
# `unshare -n`, so the namespace is new and ours alone) with loopback up and
# PROBABILITY of every UDP datagram into lo dropped (iptables, statistic
# match: discovery, heartbeats and data alike). Writes the command's PID to
# PID_FILE at once and, when it ends, the INPUT chain's counters to
# COUNTERS_FILE; exits with the command's code.
# usage: unshare -n bash lossy_netns.sh PROBABILITY PID_FILE COUNTERS_FILE CMD...
set -uo pipefail
PROBABILITY=$1 PID_FILE=$2 COUNTERS_FILE=$3
shift 3
[ "$(readlink /proc/self/ns/net)" != "$(readlink /proc/1/ns/net)" ] ||
  { echo "lossy_netns.sh: not in a network namespace of its own (start it with unshare -n)" >&2; exit 2; }
ip link set lo up || exit 2
iptables -A INPUT -i lo -p udp -m statistic --mode random --probability "$PROBABILITY" -j DROP || exit 2
"$@" &
child=$!
echo "$child" > "$PID_FILE"
trap 'kill -TERM $child 2> /dev/null' TERM INT HUP
wait "$child"
rc=$?
# A signal interrupted the first wait: wait for the command itself.
kill -0 "$child" 2> /dev/null && { wait "$child"; rc=$?; }
iptables -n -v -x -L INPUT > "$COUNTERS_FILE" 2>&1
exit $rc
