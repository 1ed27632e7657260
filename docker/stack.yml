# flocktrack on docker swarm mode: one world task pinned to a node, N agent
# tasks spread over the swarm, a Fast DDS discovery server, all on one
# overlay network.
#
#   docker node update --label-add flocktrack.world=true <node of the world>
#   mkdir -p /srv/flocktrack/results      # on that node; owned by FT_UID:FT_GID
#   FT_AGENTS=10 FT_RESULTS=/srv/flocktrack/results FT_UID=$(id -u) FT_GID=$(id -g) \
#     docker stack deploy -c docker/stack.yml flocktrack
#   docker service ps flocktrack_world     # Complete (exit 0) when the run is done
#   docker stack rm flocktrack
#
# An overlay network carries no multicast, so discovery is unicast:
#   fastdds    every participant is a client of the `discovery` service
#              (fast-discovery-server; the runtime image does not ship it, so
#              FT_DS_IMAGE names an image that does, e.g. the Dockerfile's
#              `deps` stage: docker build --target deps -t flocktrack:deps .)
#   cyclonedds FT_DDS=cyclonedds; the `discovery` service then idles, and
#              FT_DDS_PEERS lists the tasks' addresses: with endpoint_mode
#              dnsrr the overlay has no virtual IPs, so the tasks take the
#              subnet's first addresses, e.g. for 10 agents
#              FT_DDS_PEERS=$(seq -f '10.214.7.%g' -s, 2 18)
# The network is `internal`: the tasks get no gateway bridge and cannot
# reach anything outside the overlay (not even a DNS forwarder, see dns).
#
# Variables (the deploying shell's environment):
#   FT_AGENTS    agent tasks, and the number the world waits for      [10]
#   FT_STEPS     limit the run to K steps, empty = the whole scenario  []
#   FT_SCENARIO  scenario name in the image's /opt/flocktrack/scenarios [sine]
#   FT_LAW       nocom | single | multi                                [multi]
#   FT_DDS       fastdds | cyclonedds                                  [fastdds]
#   FT_DOMAIN    DDS domain id (0..82)                                 [0]
#   FT_RESULTS   folder on the world's node for the results   [/srv/flocktrack/results]
#   FT_UID/FT_GID  user of the tasks; make it the owner of FT_RESULTS  [10001]
#   FT_IMAGE     image of world and agents                    [flocktrack:latest]
#   FT_DS_IMAGE  image with /usr/bin/fast-discovery-server     [flocktrack:deps]
#   FT_DS_PORT   the server's port: 7400 + 700 * FT_DOMAIN + 698  [8098, domain 0]
#   FT_SUBNET    the overlay's subnet                          [10.214.7.0/24]
#   FT_JOIN_TIMEOUT  seconds the world and agents wait to join [120]
#   FT_MAX_PARTICIPANTS  agents' --max-participants (Cyclone: indices probed per peer) [40]
# On a multi-node swarm every node needs both images (a registry, or
# docker save | docker load), the overlay's ports open between the nodes
# (TCP 2377, TCP/UDP 7946, UDP 4789), and FT_RESULTS on the world's node.
version: "3.8"

x-flocktrack-environment: &flocktrack-environment
  FT_DDS: ${FT_DDS:-fastdds}
  FT_DOMAIN: ${FT_DOMAIN:-0}
  FT_WORLD_HOST: world
  # An agent that is done exits at once: in swarm the world's name resolves
  # for as long as the service exists, and tasks do not stop each other.
  FT_AGENT_LINGER: "0"
  FLOCKTRACK_DDS: ${FT_DDS:-fastdds}
  # Any interface of the task: it has only lo and the overlay.
  FLOCKTRACK_DDS_INTERFACE: ""
  FLOCKTRACK_DDS_MULTICAST: "0"
  FLOCKTRACK_DDS_PEERS: ${FT_DDS_PEERS:-}

x-flocktrack-service: &flocktrack-service
  image: ${FT_IMAGE:-flocktrack:latest}
  # Tasks start in any order: wait (at most 60 s) until the discovery
  # service's name resolves, then the image's own entrypoint with `command`.
  entrypoint:
    - /bin/sh
    - -c
    - 'i=0; until getent hosts discovery >/dev/null || [ $$i -ge 120 ]; do i=$$((i + 1)); sleep 0.5; done;
       exec /usr/local/bin/flocktrack-entrypoint "$$@"'
    - flocktrack-entrypoint
  user: "${FT_UID:-10001}:${FT_GID:-10001}"
  networks:
    - flock
  dns: 127.0.0.1
  stop_grace_period: 30s

services:
  discovery:
    image: ${FT_DS_IMAGE:-flocktrack:deps}
    user: "${FT_UID:-10001}:${FT_GID:-10001}"
    networks:
      - flock
    dns: 127.0.0.1
    hostname: discovery
    # Its own address on the overlay (the only non-loopback one); exec, so
    # the server gets the stop signal.
    entrypoint:
      - /bin/sh
      - -c
      - 'if [ "$$FT_DDS" != fastdds ]; then exec sleep infinity; fi;
         a=$$(getent hosts "$$(hostname)" | awk "{print \$$1; exit}");
         echo "fast-discovery-server on $$a:$$FT_DS_PORT";
         exec /usr/bin/fast-discovery-server -i 0 -l "$$a" -p "$$FT_DS_PORT"'
    environment:
      FT_DDS: ${FT_DDS:-fastdds}
      FT_DS_PORT: ${FT_DS_PORT:-8098}
    deploy:
      # Tasks' own addresses in DNS (no virtual IP): the clients talk to the
      # server's address, and its answers come from that address.
      endpoint_mode: dnsrr
      placement:
        constraints: [node.labels.flocktrack.world == true]
      restart_policy:
        condition: none

  world:
    <<: *flocktrack-service
    hostname: world
    command: ["world"]
    environment:
      <<: *flocktrack-environment
      FT_SCENARIO: ${FT_SCENARIO:-sine}
      FT_LAW: ${FT_LAW:-multi}
      FT_AGENTS: ${FT_AGENTS:-10}
      FT_STEPS: ${FT_STEPS:-}
      FT_JOIN_TIMEOUT: ${FT_JOIN_TIMEOUT:-120}
      FT_OUT: /results
      FLOCKTRACK_FASTDDS_DISCOVERY_SERVER: discovery:${FT_DS_PORT:-8098}
    volumes:
      - ${FT_RESULTS:-/srv/flocktrack/results}:/results
    deploy:
      endpoint_mode: dnsrr
      placement:
        constraints: [node.labels.flocktrack.world == true]
      restart_policy:
        condition: none

  agent:
    <<: *flocktrack-service
    command: ["agent", "--max-participants", "${FT_MAX_PARTICIPANTS:-40}", "--join-timeout", "${FT_JOIN_TIMEOUT:-120}"]
    environment:
      <<: *flocktrack-environment
      FLOCKTRACK_FASTDDS_DISCOVERY_SERVER: discovery:${FT_DS_PORT:-8098}
    deploy:
      mode: replicated
      replicas: ${FT_AGENTS:-10}
      endpoint_mode: dnsrr
      restart_policy:
        condition: none

networks:
  flock:
    driver: overlay
    internal: true
    ipam:
      config:
        - subnet: ${FT_SUBNET:-10.214.7.0/24}
