# flocktrack::world — the flock's physics (shared by `flocktrack sim` and
# the distributed world) and the world process, flocktrack-world.
add_library(flocktrack_world
  src/simulation.cpp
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
  PUBLIC flocktrack::common flocktrack::io flocktrack::transport
  PRIVATE spdlog::spdlog flocktrack::options)

add_executable(flocktrack-world src/main.cpp)
target_link_libraries(flocktrack-world PRIVATE flocktrack::world flocktrack::io flocktrack::transport_select
  spdlog::spdlog flocktrack::options)
