# DDS Security for the compose flock (issue 14; docs/security.md). An
# override of compose.yml:
#
#   flocktrack pki init keys --agents 10          # on the host, once
#   FT_KEYS=$PWD/keys FT_UID=$(id -u) FT_GID=$(id -g) FT_AGENTS=10 \
#     docker compose -f docker/compose.yml -f docker/compose.secure.yml up \
#       --scale agent=10 --abort-on-container-exit --exit-code-from world
#
#   FT_KEYS      the key store (absolute path; relative ones are relative to
#                docker/), mounted read-only into every container. Its
#                private keys are 0600: FT_UID/FT_GID must be its owner.
#
# Every participant then authenticates with the store's CA, is access
# controlled by its signed permissions and encrypts discovery and data. The
# world takes the identity `world`. The agent containers are identical
# (--scale), so none can be told its own agent_i: each claims the lowest free
# one with a lock file in FLOCKTRACK_LOCK_DIR, a named volume shared by all
# agent containers (flock works across containers: one kernel). The image
# makes that folder mode 1777, and a new named volume takes the folder's mode,
# so any FT_UID can create its lock files there. The key store needs at least
# as many agent identities as --scale agent=N.
#
# Discovery stays compose.yml's multicast on the bridge (or FT_DDS_PEERS):
# Fast DDS 2.9's discovery-server client has no security, and secured
# Cyclone <-> Fast DDS handshakes fail, so FT_DDS is one vendor for all.
version: "3.8"

x-flocktrack-keys: &flocktrack-keys
  "${FT_KEYS:?set FT_KEYS to a key store made by flocktrack pki init (see docker/README.md)}:/opt/flocktrack/keys:ro"

services:
  world:
    environment:
      FLOCKTRACK_DDS_SECURITY: /opt/flocktrack/keys
    volumes:
      - *flocktrack-keys

  agent:
    environment:
      FLOCKTRACK_DDS_SECURITY: /opt/flocktrack/keys
      FLOCKTRACK_LOCK_DIR: /var/lib/flocktrack/locks
      # Only the identity claims are shared: Fast DDS's participant-index
      # lock files stay in each container's own /tmp, as without security
      # (every container has its own address, so indices may repeat).
      FLOCKTRACK_FASTDDS_TUNING: id_dir=/tmp
    volumes:
      - *flocktrack-keys
      - locks:/var/lib/flocktrack/locks

volumes:
  # Emptied by `docker compose down --volumes`; left over, its unlocked files
  # are simply claimed again by the next run.
  locks:
