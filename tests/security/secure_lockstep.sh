#!/usr/bin/env bash
# A secured lock-step run (FLOCKTRACK_DDS_SECURITY: authenticated, access
# controlled, encrypted) gives exactly the trajectories of `flocktrack sim`,
# and its discovery is not readable on the wire: no type name of the IDL
# ("flocktrack_idl::") appears in any datagram of the domain's ports (an
# unsecured run shows them in every endpoint announcement).
# usage: secure_lockstep.sh DOMAIN DDS [AGENTS] [STEPS] [LAW]
# SECURITY=off: the same run unsecured, which must show the type names (the
# check's own control, and the baseline figures of docs/security.md).
source "$SRC/tests/process/lib.sh"
source "$(dirname "$0")/lib.sh"
DOMAIN=$1 DDS=$2 AGENTS=${3:-30} STEPS=${4:-300} LAW=${5:-single}
fresh_work
make_store "$AGENTS"
secure_sim "$LAW" "$AGENTS" "$STEPS"
# Datagrams *to* the domain's slice of ports (domain_ports.hpp: base 7400,
# gain 700), where every participant of the run listens: all of the run's
# traffic. Not "portrange": other runs' sockets on ephemeral ports that fall
# into the slice send from it (seen: a domain-77 agent sending from 40477).
lo_port=$((7400 + 700 * DOMAIN)) hi_port=$((7400 + 700 * DOMAIN + 699))
tcpdump -i lo -n -p -w "$WORK/wire.pcap" "udp dst portrange $lo_port-$hi_port" 2> "$WORK/tcpdump.err" &
capture=$!
trap 'kill $capture 2>/dev/null || true' EXIT
sleep 1
secure_run "$LAW" "$AGENTS" "$STEPS" "$DOMAIN" "$DDS" "$WORK/run"
sleep 1
kill $capture 2>/dev/null || true
wait $capture 2>/dev/null || true
trap - EXIT
expect_equal_to_sim "$WORK/run"
packets=$(tcpdump -r "$WORK/wire.pcap" -n 2>/dev/null | wc -l)
[ "$packets" -gt 1000 ] || fail "only $packets datagrams captured on ports $lo_port-$hi_port ($(cat "$WORK/tcpdump.err"))"
plain=$(tcpdump -r "$WORK/wire.pcap" -n -A 2>/dev/null | grep -c 'flocktrack_idl::' || true)
if [ "${SECURITY:-on}" = off ]; then
  [ "$plain" -gt 0 ] || fail "unsecured, yet no datagram shows an IDL type name: the wire check proves nothing"
else
  [ "$plain" = 0 ] || fail "$plain datagrams show IDL type names in plaintext: discovery is not encrypted"
fi
bytes=$(tcpdump -r "$WORK/wire.pcap" -n 2>/dev/null | awk '{ for (i = 1; i < NF; i++) if ($i == "length") s += $(i + 1) } END { print s + 0 }')
echo "PASS: security ${SECURITY:-on}, $DDS, $LAW, $AGENTS agents x $STEPS steps: bit-identical to flocktrack sim," \
  "steps/s $(json "$WORK/run/summary.json" "round(d['steps_per_s'],1)"), $packets datagrams," \
  "$((bytes / (AGENTS * STEPS))) UDP payload bytes per agent-step, $plain with a plaintext type name;" \
  "$(tail -1 "$WORK/run.launcher.txt")"
