# Discovery + lock-step probe for the Cyclone DDS backend (docs/discovery-cyclonedds.md).
# Needs the cyclonedds backend in the build (FLOCKTRACK_DDS=cyclonedds or both).
if(TARGET flocktrack::cyclonedds)
  add_executable(cyclonedds_discovery_probe cyclonedds_discovery_probe.cpp)
  target_link_libraries(cyclonedds_discovery_probe PRIVATE flocktrack::cyclonedds flocktrack::options)
endif()
