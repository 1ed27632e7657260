# Discovery / lock-step probe for the Fast DDS backend (docs/discovery-fastdds.md).
# Spawns N agent processes + 1 world process (fork/exec of itself), each a
# real backend Participant with the flocktrack endpoint set.
add_executable(fastdds_discovery_probe fastdds_discovery_probe.cpp)
target_link_libraries(fastdds_discovery_probe PRIVATE flocktrack::fastdds flocktrack::transport flocktrack::options)
