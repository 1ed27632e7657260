# Process-level tests: real world and agent processes over real DDS.
# They share the CPU and DDS ports, so they run one at a time (RESOURCE_LOCK).
add_executable(flocktrack-rogue rogue_publisher.cpp)
target_link_libraries(flocktrack-rogue PRIVATE flocktrack::io flocktrack::transport_select flocktrack::options)

set(bin $<TARGET_FILE_DIR:flocktrack>)
set(work ${CMAKE_CURRENT_BINARY_DIR}/work)

# flocktrack_process_test(NAME SCRIPT LABELS TIMEOUT ARGS...)
function(flocktrack_process_test name script labels timeout)
  add_test(NAME ${name} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/${script} ${ARGN})
  set_tests_properties(${name} PROPERTIES
    LABELS "${labels}" TIMEOUT ${timeout} RESOURCE_LOCK dds
    ENVIRONMENT "BIN=${bin};SRC=${PROJECT_SOURCE_DIR};WORK=${work}/${name}")
endfunction()

list(GET FLOCKTRACK_BACKENDS 0 first_dds)
flocktrack_process_test(process.scenario_error scenario_error.sh process 60)
set(domain 40)
foreach(b IN LISTS FLOCKTRACK_BACKENDS)
  foreach(law nocom single multi)
    math(EXPR domain "${domain} + 1")
    flocktrack_process_test(process.lockstep_equal.${b}.${law} lockstep_equal.sh process 1500
      ${law} ${domain} 30 300 ${b} ${b})
  endforeach()
  # Law consensus on the domains 35.. (its own range).
  list(FIND FLOCKTRACK_BACKENDS ${b} backend_index)
  math(EXPR consensus_domain "35 + ${backend_index}")
  flocktrack_process_test(process.lockstep_equal.${b}.consensus lockstep_equal.sh process 1500
    consensus ${consensus_domain} 30 300 ${b} ${b})
  math(EXPR domain "${domain} + 1")
  flocktrack_process_test(process.loopback_only.${b} loopback_only.sh process 600 ${domain} ${b})
  math(EXPR domain "${domain} + 1")
  flocktrack_process_test(process.load_counters.${b} load_counters.sh process 900 ${domain} ${b})
endforeach()
if("fastdds" IN_LIST FLOCKTRACK_BACKENDS AND "cyclonedds" IN_LIST FLOCKTRACK_BACKENDS)
  # Agents of both vendors in one run. Cyclone 0.10 ignores a remote
  # endpoint's live partition change, so in mixed runs the launcher has Fast
  # DDS recreate its endpoints on a partition change too (Multi-CoM moves
  # between cells; Single-CoM never does).
  flocktrack_process_test(process.lockstep_equal.mixed lockstep_equal.sh process 1500
    single 60 16 300 fastdds fastdds,cyclonedds)
  flocktrack_process_test(process.lockstep_equal.mixed_multi lockstep_equal.sh process 1500
    multi 65 16 300 fastdds fastdds,cyclonedds)
  flocktrack_process_test(process.lockstep_equal.cyclone_world lockstep_equal.sh process 1500
    multi 61 12 200 cyclonedds fastdds)
  # Law consensus: the share in NeighbourState crosses vendors unchanged.
  flocktrack_process_test(process.lockstep_equal.mixed_consensus lockstep_equal.sh process 1500
    consensus 37 16 300 fastdds fastdds,cyclonedds)
endif()
if("cyclonedds" IN_LIST FLOCKTRACK_BACKENDS)
  # Every cell on one topic (--cells ...,0), the launcher's default when
  # every process is Cyclone: Cyclone has no discovery server, so region
  # topics only multiply its endpoints; one topic is still range-limited by
  # the cell partitions.
  flocktrack_process_test(process.lockstep_equal.cyclonedds.one_topic lockstep_equal.sh process 1500
    multi 61 16 200 cyclonedds cyclonedds =3,0,1,0)
endif()
flocktrack_process_test(process.agent_killed agent_killed.sh process 900 62)
flocktrack_process_test(process.rogue_participant rogue_participant.sh process 900 63)
# The paper's full sine run (4250 steps) with its 120 agent processes,
# against flocktrack sim (label slow, run in CI: ~10 min on a quiet 2-core
# machine, docs/discovery-fastdds.md).
flocktrack_process_test(slow.paper_sine_120 paper_sine.sh slow 3600 66 ${first_dds} 120)
include(${CMAKE_CURRENT_SOURCE_DIR}/wire_bytes.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/isolation.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/lockstep_faults.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/rogue.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/realtime.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/threed.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/external_target.cmake)
