# flocktrack image: one image for the world, the agents and the CLI.
#
#   docker build -f docker/Dockerfile -t flocktrack:latest .     (from the repo root)
#
# Stages:
#   deps     debian:bookworm + every Debian package of scripts/setup.sh
#   build    compiles flocktrack-world, flocktrack-agent, flocktrack (Release,
#            both DDS vendors) and works out which Debian packages own the
#            shared libraries they load
#   runtime  (default) debian:bookworm + those runtime library packages +
#            the three binaries + the scenarios, run as a non-root user
#
# Needs nothing but Debian's packages: works with the legacy builder (Debian's
# docker.io 20.10) and BuildKit alike, on the official debian:bookworm image
# or a local one (debootstrap --variant=minbase + docker import, see
# tests/docker/compose_test.sh).

ARG BASE_IMAGE=debian:bookworm

# ---------------------------------------------------------------- deps
FROM ${BASE_IMAGE} AS deps
ENV DEBIAN_FRONTEND=noninteractive
COPY scripts/setup.sh /tmp/flocktrack-setup.sh
RUN bash /tmp/flocktrack-setup.sh \
 && apt-get clean && rm -rf /var/lib/apt/lists/* /tmp/flocktrack-setup.sh

# ---------------------------------------------------------------- build
FROM deps AS build
ARG JOBS=2
ARG FLOCKTRACK_DDS=both
WORKDIR /src
COPY . /src
RUN cmake -S /src -B /build -G Ninja \
      -DCMAKE_BUILD_TYPE=Release -DFLOCKTRACK_DDS=${FLOCKTRACK_DDS} \
 && cmake --build /build -j ${JOBS} --target flocktrack-world flocktrack-agent flocktrack
# Collect the binaries, the scenarios, and the list of Debian packages that
# own every shared library the binaries load (the runtime stage installs
# exactly those, on top of its fixed list).
RUN set -eu; \
    mkdir -p /opt/flocktrack/bin /opt/flocktrack/scenarios; \
    for t in flocktrack-world flocktrack-agent flocktrack; do \
      f=$(find /build -type f -name "$t" -perm -u+x | head -n 1); \
      [ -n "$f" ] || { echo "binary $t not found under /build" >&2; exit 1; }; \
      install -m 0755 "$f" /opt/flocktrack/bin/"$t"; \
      strip --strip-unneeded /opt/flocktrack/bin/"$t"; \
    done; \
    if [ -d /src/scenarios ]; then cp -r /src/scenarios/. /opt/flocktrack/scenarios/; fi; \
    for b in /opt/flocktrack/bin/*; do ldd "$b"; done \
      | awk '$2 == "=>" && $3 ~ /^\// {print $3}' | sort -u > /tmp/libs.txt; \
    : > /tmp/pkgs.txt; \
    while read -r lib; do \
      p=$(dpkg -S "$lib" 2>/dev/null || dpkg -S "$(realpath "$lib")" 2>/dev/null \
          || dpkg -S "${lib#/usr}" 2>/dev/null || true); \
      [ -n "$p" ] || { echo "no Debian package owns $lib" >&2; exit 1; }; \
      echo "$p" | head -n 1 | cut -d: -f1 >> /tmp/pkgs.txt; \
    done < /tmp/libs.txt; \
    sort -u /tmp/pkgs.txt > /opt/flocktrack/runtime-packages.txt; \
    echo "runtime packages:"; cat /opt/flocktrack/runtime-packages.txt

# ---------------------------------------------------------------- runtime
FROM ${BASE_IMAGE} AS runtime
ENV DEBIAN_FRONTEND=noninteractive
# Fixed list (what the code is known to link) plus whatever the build stage
# found with ldd, so a new dependency cannot be forgotten.
ARG RUNTIME_PACKAGES="libfastrtps2.9 libfastcdr1 libddsc0debian libprotobuf32 libspdlog1.10 libfmt9 libstdc++6"
COPY --from=build /opt/flocktrack/runtime-packages.txt /tmp/runtime-packages.txt
RUN apt-get update -qq \
 && apt-get install -y -qq --no-install-recommends ${RUNTIME_PACKAGES} $(cat /tmp/runtime-packages.txt) \
 && apt-get clean && rm -rf /var/lib/apt/lists/* /tmp/runtime-packages.txt
RUN groupadd --system --gid 10001 flocktrack \
 && useradd --system --uid 10001 --gid 10001 --home-dir /home/flocktrack \
      --create-home --shell /usr/sbin/nologin flocktrack \
 && mkdir -p /results && chown 10001:10001 /results
# DDS Security (compose.secure.yml): the key store is mounted at
# /opt/flocktrack/keys; the agents' identity lock files go to a named volume
# at /var/lib/flocktrack/locks. A new named volume takes this folder's owner
# and mode, so 1777 (like /tmp) lets whatever FT_UID the containers run as
# create its lock files there.
RUN mkdir -p /opt/flocktrack/keys /var/lib/flocktrack/locks \
 && chmod 1777 /var/lib/flocktrack/locks
COPY --from=build /opt/flocktrack /opt/flocktrack
COPY docker/entrypoint.sh /usr/local/bin/flocktrack-entrypoint
RUN chmod 0755 /usr/local/bin/flocktrack-entrypoint \
 && if ldd /opt/flocktrack/bin/* | grep 'not found'; then echo "missing runtime libraries" >&2; exit 1; fi
ENV PATH=/opt/flocktrack/bin:${PATH} \
    FLOCKTRACK_DDS_INTERFACE= \
    FLOCKTRACK_DDS_MULTICAST=1
USER 10001:10001
WORKDIR /home/flocktrack
# Exec form, no shell in between: under `init: true` (docker-init as PID 1)
# SIGTERM reaches the entrypoint, which execs the world or forwards the
# signal to the agent.
ENTRYPOINT ["/usr/local/bin/flocktrack-entrypoint"]
CMD ["help"]
