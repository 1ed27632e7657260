# flocktrack::world — the flock's physics (shared by `flocktrack sim` and
# the distributed world) and the world process.
add_library(flocktrack_world
  src/simulation.cpp
)
add_library(flocktrack::world ALIAS flocktrack_world)
target_include_directories(flocktrack_world PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(flocktrack_world PUBLIC flocktrack::common flocktrack::io PRIVATE flocktrack::options)
