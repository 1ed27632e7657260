# Docker end-to-end test (label "docker"): a private dockerd, a local
# debian:bookworm base, the image from docker/Dockerfile and a compose run.
# Needs root and scripts/setup-docker.sh; skips (exit 77) otherwise.
#   ctest --test-dir build -L docker --output-on-failure
find_program(FLOCKTRACK_BASH bash REQUIRED)
add_test(NAME docker.compose
  COMMAND ${FLOCKTRACK_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/compose_test.sh
          ${CMAKE_BINARY_DIR}/docker-test)
set_tests_properties(docker.compose PROPERTIES
  LABELS "docker"
  SKIP_RETURN_CODE 77
  TIMEOUT 3000
  RUN_SERIAL TRUE)
