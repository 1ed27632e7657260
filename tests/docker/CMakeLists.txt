# Docker end-to-end test (label "docker"): a private dockerd, a local
# debian:bookworm base, the image from docker/Dockerfile and a compose run.
# Needs root and scripts/setup-docker.sh; skips (exit 77) otherwise.
#   ctest --test-dir build -L docker --output-on-failure
# The engine's data root (images, build cache) lives outside the build tree
# so a fresh clone on the same machine reuses the images a cold build took
# ~30 minutes to make; override with -DFLOCKTRACK_DOCKER_TEST_DIR=...
find_program(FLOCKTRACK_BASH bash REQUIRED)
set(FLOCKTRACK_DOCKER_TEST_DIR "$ENV{HOME}/.cache/flocktrack/docker-test" CACHE PATH
    "dockerd data root of the docker test")
add_test(NAME docker.compose
  COMMAND ${FLOCKTRACK_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/compose_test.sh ${FLOCKTRACK_DOCKER_TEST_DIR})
set_tests_properties(docker.compose PROPERTIES
  LABELS "docker"
  SKIP_RETURN_CODE 77
  TIMEOUT 3000
  RUN_SERIAL TRUE)

# The same run secured (docker/compose.secure.yml): a key store made by the
# host build's `flocktrack pki init`, and the checks of FT_TEST_SECURE=1 in
# compose_test.sh (encrypted wire, distinct agent identities, equal to sim).
add_test(NAME docker.compose_secure
  COMMAND ${FLOCKTRACK_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/compose_test.sh ${FLOCKTRACK_DOCKER_TEST_DIR})
set_tests_properties(docker.compose_secure PROPERTIES
  LABELS "docker"
  SKIP_RETURN_CODE 77
  TIMEOUT 3000
  RUN_SERIAL TRUE
  ENVIRONMENT "FT_TEST_SECURE=1;BIN=$<TARGET_FILE_DIR:flocktrack>")
