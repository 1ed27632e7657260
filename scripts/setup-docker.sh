#!/usr/bin/env bash
# Installs the Debian packages the docker test and docker/README.md need:
# Debian's docker engine (docker.io, 20.10), docker-compose v1 (1.29) and
# debootstrap (to build the debian:bookworm base image locally; there is no
# registry). Idempotent: apt-get skips what is already installed.
#
# Installing docker.io must not start a system dockerd: tests start their own
# engine (tests/docker/compose_test.sh). Where no /usr/sbin/policy-rc.d
# forbids service starts, one is put in place for the install only.
set -euo pipefail

PACKAGES=(
  docker.io docker-compose debootstrap
  iptables ca-certificates xz-utils
)

if [ "$(id -u)" -ne 0 ]; then SUDO=sudo; else SUDO=; fi

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ "${#missing[@]}" -eq 0 ]; then
  echo "setup-docker: all ${#PACKAGES[@]} packages already installed"
  exit 0
fi

POLICY=/usr/sbin/policy-rc.d
added_policy=0
if [ ! -e "$POLICY" ]; then
  printf '#!/bin/sh\nexit 101\n' | $SUDO tee "$POLICY" >/dev/null
  $SUDO chmod 755 "$POLICY"
  added_policy=1
fi
cleanup() { if [ "$added_policy" -eq 1 ]; then $SUDO rm -f "$POLICY"; fi; }
trap cleanup EXIT

echo "setup-docker: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "setup-docker: done"
