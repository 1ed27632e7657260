# Multi-host tests (label multihost): three network namespaces joined by a
# bridge stand for three hosts (cluster_lib.sh); world and agents are the
# real binaries with the network set as on real hosts. Need root; skip (77)
# otherwise. Domains 41..46 (inside the namespaces: they never meet the
# process tests' participants on loopback).
#   ctest --test-dir build -L multihost --output-on-failure
set(bin $<TARGET_FILE_DIR:flocktrack>)
set(work ${CMAKE_CURRENT_BINARY_DIR}/work)

# flocktrack_multihost_test(NAME SCRIPT LABEL TIMEOUT ARGS...)
function(flocktrack_multihost_test name script label timeout)
  add_test(NAME ${name} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/${script} ${ARGN})
  set_tests_properties(${name} PROPERTIES
    LABELS "${label}" TIMEOUT ${timeout} RESOURCE_LOCK dds SKIP_RETURN_CODE 77
    ENVIRONMENT "BIN=${bin};SRC=${PROJECT_SOURCE_DIR};WORK=${work}/${name}")
endfunction()

set(domain 40)
foreach(law multi single)
  foreach(b IN LISTS FLOCKTRACK_BACKENDS)
    math(EXPR domain "${domain} + 1")
    flocktrack_multihost_test(multihost.lockstep.${b}.${law} lockstep_cluster.sh multihost 900
      ${b} ${law} ${domain} 20 200)
  endforeach()
endforeach()

# An unreachable host (link down before the run, or in the middle of it)
# ends every process that waits for it within its timeout, with an error.
list(FIND FLOCKTRACK_BACKENDS fastdds has_fastdds)
list(FIND FLOCKTRACK_BACKENDS cyclonedds has_cyclonedds)
if(has_fastdds GREATER -1)
  flocktrack_multihost_test(multihost.unreachable.fastdds unreachable.sh multihost 600 fastdds 45)
endif()
if(has_cyclonedds GREATER -1)
  flocktrack_multihost_test(multihost.unreachable.cyclonedds unreachable.sh multihost 600 cyclonedds 46)
endif()

# Docker swarm mode (label swarm): docker/stack.yml on a single-node swarm of
# a private dockerd, 10 agents, bit-identical to flocktrack sim. Shares the
# docker test's engine data root (cached images) and lock; the script lives
# with the docker tests.
if(NOT DEFINED FLOCKTRACK_DOCKER_TEST_DIR)
  set(FLOCKTRACK_DOCKER_TEST_DIR "$ENV{HOME}/.cache/flocktrack/docker-test")
endif()
foreach(b IN LISTS FLOCKTRACK_BACKENDS)
  add_test(NAME swarm.stack.${b}
    COMMAND bash ${PROJECT_SOURCE_DIR}/tests/docker/swarm_test.sh ${FLOCKTRACK_DOCKER_TEST_DIR})
  set_tests_properties(swarm.stack.${b} PROPERTIES
    LABELS "swarm" SKIP_RETURN_CODE 77 TIMEOUT 3600 RUN_SERIAL TRUE ENVIRONMENT "FT_TEST_DDS=${b}")
endforeach()
