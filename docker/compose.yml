# flocktrack with docker compose: one world container, N agent containers,
# all from one image, talking DDS over the compose bridge only.
#
#   FT_AGENTS=10 docker compose -f docker/compose.yml up \
#       --scale agent=10 --abort-on-container-exit --exit-code-from world
#
# (docker-compose v1.29 takes the same arguments.) Keep FT_AGENTS equal to
# --scale agent=N: the world waits for FT_AGENTS agents to join.
#
# Variables (host environment or a .env file next to this file):
#   FT_SCENARIO  scenario name in the image's /opt/flocktrack/scenarios [sine]
#   FT_LAW       nocom | single | multi                                 [multi]
#   FT_AGENTS    number of agents the world waits for                   [10]
#   FT_STEPS     limit the run to K steps, empty = the whole scenario   []
#   FT_DDS       fastdds | cyclonedds                                   [fastdds]
#   FT_RESULTS   host folder the world writes into     [./results, next to this file]
#   FT_UID/FT_GID  user the containers run as; make it the owner of
#                FT_RESULTS, e.g. FT_UID=$(id -u) FT_GID=$(id -g)   [10001]
#   FT_IMAGE     image name                                [flocktrack:latest]
# and, rarely: FT_DOMAIN, FT_JOIN_TIMEOUT, FT_DDS_MULTICAST (1),
# FT_DDS_PEERS (comma-separated host names for unicast discovery, e.g. world),
# FT_SHM_SIZE (512m).
#
# Format: compose file version 3.8 (init and shm_size per service) with
# extension fields and YAML merge keys; docker-compose v1.29 validates it, and
# compose v2 reads it as the Compose Specification (it may warn that
# `version` is obsolete).
version: "3.8"

x-flocktrack-environment: &flocktrack-environment
  FT_DDS: ${FT_DDS:-fastdds}
  FT_DOMAIN: ${FT_DOMAIN:-}
  FT_WORLD_HOST: world
  # Read by the binaries: any interface inside the container (it has only
  # lo and the flock bridge), multicast discovery on the bridge.
  FLOCKTRACK_DDS: ${FT_DDS:-fastdds}
  FLOCKTRACK_DDS_INTERFACE: ""
  FLOCKTRACK_DDS_MULTICAST: ${FT_DDS_MULTICAST:-1}
  FLOCKTRACK_DDS_PEERS: ${FT_DDS_PEERS:-}

x-flocktrack-service: &flocktrack-service
  image: ${FT_IMAGE:-flocktrack:latest}
  init: true
  # Docker gives /dev/shm 64 MiB; Fast DDS shared-memory segments (one per
  # participant, plus ports) need more once several participants share a
  # container or an IPC namespace.
  shm_size: ${FT_SHM_SIZE:-512m}
  user: "${FT_UID:-10001}:${FT_GID:-10001}"
  networks:
    - flock
  stop_grace_period: 30s
  # Names of the other containers are answered by the engine's embedded DNS;
  # anything else it would forward from the container to the host's
  # resolvers. Forward to the container's own loopback instead, so not even
  # a DNS query leaves the bridge (and failed look-ups fail at once).
  dns: 127.0.0.1

services:
  world:
    <<: *flocktrack-service
    build:
      context: ..
      dockerfile: docker/Dockerfile
    hostname: world
    command: ["world"]
    environment:
      <<: *flocktrack-environment
      FT_SCENARIO: ${FT_SCENARIO:-sine}
      FT_LAW: ${FT_LAW:-multi}
      FT_AGENTS: ${FT_AGENTS:-10}
      FT_STEPS: ${FT_STEPS:-}
      FT_JOIN_TIMEOUT: ${FT_JOIN_TIMEOUT:-}
      FT_OUT: /results
    volumes:
      - ${FT_RESULTS:-./results}:/results

  agent:
    <<: *flocktrack-service
    command: ["agent"]
    # Start order only (the agents wait for the world themselves); it also
    # makes compose build/find the image through `world` first.
    depends_on:
      - world
    environment:
      <<: *flocktrack-environment

networks:
  # A plain bridge network. Not `internal: true`: with br_netfilter (which
  # dockerd turns on) an internal network's isolation rules drop every
  # packet whose destination is outside the subnet, multicast included, so
  # multicast discovery would fail. DDS still stays on the bridge: its
  # locators are the containers' own addresses and the multicast group, and
  # the host does not route multicast. tests/docker/compose_test.sh checks
  # that no packet from the compose network leaves through another interface.
  flock:
    driver: bridge
