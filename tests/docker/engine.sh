# shellcheck shell=bash
# A private Docker engine for tests: Debian's dockerd (docker.io) started by
# the test itself, with its own data root, exec root, socket, pid file,
# bridge and containerd namespace, stopped by PID afterwards. It never talks
# to, or stops, a system dockerd.
#
# Source this file, then:
#   ft_engine_start DATA_ROOT    starts dockerd, exports DOCKER_HOST
#   ft_engine_stop               stops it and undoes what it changed on the
#                                host (bridge, iptables, ip_forward, mounts)
# DATA_ROOT persists (images, build cache); everything else lives in a short
# temporary folder (unix socket paths are limited to 108 bytes).
#
# Host changes dockerd makes, and how they are undone:
#   - bridge ftdock0 (created here, --bridge): deleted
#   - iptables rules/chains and the FORWARD policy: the tables are restored
#     from a dump taken before start, when no other docker engine had rules
#     in them (otherwise left alone, with a warning)
#   - net.ipv4.ip_forward: restored
#   - overlay/netns mounts under DATA_ROOT and the exec root: unmounted

FT_BRIDGE=${FT_BRIDGE:-ftdock0}
FT_BRIDGE_CIDR=${FT_BRIDGE_CIDR:-10.213.0.1/24}
FT_ADDRESS_POOL=${FT_ADDRESS_POOL:-base=10.213.128.0/17,size=24}
FT_ENGINE_TIMEOUT=${FT_ENGINE_TIMEOUT:-60}

ft_log() { printf '[%(%H:%M:%S)T] %s\n' -1 "$*" >&2; }

FT_ENGINE_PID=
FT_ENGINE_RUN=
FT_ENGINE_DATA=
FT_IPT_DUMP=
FT_IPV4_FORWARD=
FT_BRIDGE_MADE=0
FT_CONTAINERD_PID=

ft_engine_start() {
  FT_ENGINE_DATA=$1
  mkdir -p "$FT_ENGINE_DATA"
  FT_ENGINE_RUN=$(mktemp -d /tmp/ftdock.XXXXXX)
  local sock=$FT_ENGINE_RUN/docker.sock

  FT_IPV4_FORWARD=$(cat /proc/sys/net/ipv4/ip_forward)
  if command -v iptables-save >/dev/null; then
    local dump
    dump=$(iptables-save 2>/dev/null || true)
    if grep -q '^:DOCKER' <<<"$dump"; then
      ft_log "engine: iptables already has DOCKER chains (another engine?): will not restore iptables afterwards"
    else
      FT_IPT_DUMP=$FT_ENGINE_RUN/iptables.before
      printf '%s\n' "$dump" >"$FT_IPT_DUMP"
    fi
  fi

  if ! ip link show "$FT_BRIDGE" >/dev/null 2>&1; then
    ip link add "$FT_BRIDGE" type bridge
    ip addr add "$FT_BRIDGE_CIDR" dev "$FT_BRIDGE"
    ip link set "$FT_BRIDGE" up
    FT_BRIDGE_MADE=1
  fi

  ft_log "engine: starting dockerd (data $FT_ENGINE_DATA, run $FT_ENGINE_RUN)"
  setsid dockerd \
    --data-root "$FT_ENGINE_DATA" \
    --exec-root "$FT_ENGINE_RUN/exec" \
    --pidfile "$FT_ENGINE_RUN/dockerd.pid" \
    -H "unix://$sock" \
    --containerd-namespace flocktrack-test \
    --containerd-plugins-namespace flocktrack-test-plugins \
    --bridge "$FT_BRIDGE" \
    --default-address-pool "$FT_ADDRESS_POOL" \
    --userland-proxy=false \
    --log-level warn \
    </dev/null >"$FT_ENGINE_RUN/dockerd.log" 2>&1 &
  FT_ENGINE_PID=$!
  export DOCKER_HOST=unix://$sock

  local end=$((SECONDS + FT_ENGINE_TIMEOUT))
  until "$DOCKER" version >/dev/null 2>&1; do
    if ! kill -0 "$FT_ENGINE_PID" 2>/dev/null; then
      ft_log "engine: dockerd exited during start-up:"; tail -n 30 "$FT_ENGINE_RUN/dockerd.log" >&2
      FT_ENGINE_PID=; return 1
    fi
    if [ "$SECONDS" -ge "$end" ]; then
      ft_log "engine: dockerd not ready after ${FT_ENGINE_TIMEOUT}s:"; tail -n 30 "$FT_ENGINE_RUN/dockerd.log" >&2
      return 1
    fi
    sleep 0.5
  done
  FT_CONTAINERD_PID=$(cat "$FT_ENGINE_RUN/exec/containerd/containerd.pid" 2>/dev/null || true)
  ft_log "engine: dockerd $FT_ENGINE_PID ready ($("$DOCKER" version --format '{{.Server.Version}}' 2>/dev/null))"
}

# Waits up to $2 seconds for PID $1 to go away (it need not be our child).
ft_wait_gone() {
  local pid=$1 end=$((SECONDS + $2))
  while kill -0 "$pid" 2>/dev/null; do
    [ "$SECONDS" -ge "$end" ] && return 1
    sleep 0.2
  done
}

ft_engine_stop() {
  if [ -n "$FT_ENGINE_PID" ] && kill -0 "$FT_ENGINE_PID" 2>/dev/null; then
    ft_log "engine: stopping dockerd $FT_ENGINE_PID"
    kill -TERM "$FT_ENGINE_PID" 2>/dev/null || true
    if ! ft_wait_gone "$FT_ENGINE_PID" 45; then
      ft_log "engine: dockerd did not stop, killing it"
      kill -KILL "$FT_ENGINE_PID" 2>/dev/null || true
      ft_wait_gone "$FT_ENGINE_PID" 10 || true
    fi
    wait "$FT_ENGINE_PID" 2>/dev/null || true
  fi
  # dockerd stops the containerd it started; if it was killed, do it here.
  if [ -n "$FT_CONTAINERD_PID" ] && kill -0 "$FT_CONTAINERD_PID" 2>/dev/null \
     && [ "$(cat /proc/"$FT_CONTAINERD_PID"/comm 2>/dev/null)" = containerd ]; then
    kill -TERM "$FT_CONTAINERD_PID" 2>/dev/null || true
    ft_wait_gone "$FT_CONTAINERD_PID" 15 || kill -KILL "$FT_CONTAINERD_PID" 2>/dev/null || true
  fi
  FT_ENGINE_PID=
  FT_CONTAINERD_PID=

  # Unmount whatever is still mounted under our roots, deepest first.
  local roots=() m
  [ -n "$FT_ENGINE_DATA" ] && roots+=("$(realpath -m "$FT_ENGINE_DATA")")
  [ -n "$FT_ENGINE_RUN" ] && roots+=("$(realpath -m "$FT_ENGINE_RUN")")
  if [ "${#roots[@]}" -gt 0 ]; then
    for r in "${roots[@]}"; do
      awk -v r="$r" '$2 == r || index($2, r "/") == 1 {print $2}' /proc/mounts | sort -r | while read -r m; do
        umount "$m" 2>/dev/null || umount -l "$m" 2>/dev/null || true
      done
    done
  fi

  if [ "$FT_BRIDGE_MADE" = 1 ]; then
    ip link del "$FT_BRIDGE" 2>/dev/null || true
    FT_BRIDGE_MADE=0
  fi
  if [ -n "$FT_IPT_DUMP" ] && [ -f "$FT_IPT_DUMP" ]; then
    # Tables docker created that did not exist before get an empty dump, so
    # iptables-restore flushes them and deletes docker's chains.
    local restore=$FT_ENGINE_RUN/iptables.restore
    cp "$FT_IPT_DUMP" "$restore"
    grep -q '^\*filter' "$FT_IPT_DUMP" || printf '*filter\n:INPUT ACCEPT [0:0]\n:FORWARD ACCEPT [0:0]\n:OUTPUT ACCEPT [0:0]\nCOMMIT\n' >>"$restore"
    grep -q '^\*nat' "$FT_IPT_DUMP" || printf '*nat\n:PREROUTING ACCEPT [0:0]\n:INPUT ACCEPT [0:0]\n:OUTPUT ACCEPT [0:0]\n:POSTROUTING ACCEPT [0:0]\nCOMMIT\n' >>"$restore"
    iptables-restore <"$restore" 2>/dev/null || ft_log "engine: iptables-restore failed; check iptables-save"
    FT_IPT_DUMP=
  fi
  if [ -n "$FT_IPV4_FORWARD" ]; then
    echo "$FT_IPV4_FORWARD" >/proc/sys/net/ipv4/ip_forward 2>/dev/null || true
    FT_IPV4_FORWARD=
  fi
  if [ -n "$FT_ENGINE_RUN" ] && [ -d "$FT_ENGINE_RUN" ]; then
    [ -f "$FT_ENGINE_RUN/dockerd.log" ] && cp "$FT_ENGINE_RUN/dockerd.log" "${FT_ENGINE_LOG_COPY:-/dev/null}" 2>/dev/null || true
    rm -rf "$FT_ENGINE_RUN" 2>/dev/null || true
    FT_ENGINE_RUN=
  fi
}
