# Benchmarks: executables and scripts that print figures; never timed tests.
add_subdirectory(engine)
add_subdirectory(consensus)
add_subdirectory(udp_floor)
# Discovery probes, one per vendor (fork/exec N participants with the
# runtime's endpoint set; see docs/discovery-*.md).
if("fastdds" IN_LIST FLOCKTRACK_BACKENDS)
  add_subdirectory(fastdds_discovery)
endif()
if("cyclonedds" IN_LIST FLOCKTRACK_BACKENDS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cyclonedds_discovery/CMakeLists.txt)
  add_subdirectory(cyclonedds_discovery)
endif()
