# flocktrack::engine — the flock's physics and the in-process engine
# (Simulation), shared by `flocktrack sim` and the distributed world; no
# transport, so whatever runs the engine alone links no DDS.
add_library(flocktrack_engine src/simulation.cpp src/join_placement.cpp)
add_library(flocktrack::engine ALIAS flocktrack_engine)
target_include_directories(flocktrack_engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(flocktrack_engine
  PUBLIC flocktrack::common flocktrack::io
  PRIVATE flocktrack::options)

# flocktrack::world — the world process's node (lock-step and real-time) on
# the engine and the transport, and flocktrack-world.
add_library(flocktrack_world
  src/load_accounting.cpp
  src/control_check.cpp
  src/agent_liveness.cpp
  src/world_node.cpp
  src/realtime_world.cpp
  src/target_feed.cpp
)
add_library(flocktrack::world ALIAS flocktrack_world)
target_include_directories(flocktrack_world PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(flocktrack_world
  PUBLIC flocktrack::engine flocktrack::common flocktrack::io flocktrack::transport
  PRIVATE spdlog::spdlog flocktrack::options)

add_executable(flocktrack-world src/main.cpp)
target_link_libraries(flocktrack-world PRIVATE flocktrack::world flocktrack::io flocktrack::transport_select
  spdlog::spdlog flocktrack::options)
