# flocktrack::common — the flocking math, pure C++ over Eigen (no I/O).
add_library(flocktrack_common
  src/flocking.cpp
  src/beta_agent.cpp
  src/control_law.cpp
  src/neighbour_grid.cpp
  src/flock.cpp
  src/flock_metrics.cpp
  src/initial_state.cpp
  src/com_consensus.cpp
)
add_library(flocktrack::common ALIAS flocktrack_common)
target_include_directories(flocktrack_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(flocktrack_common PUBLIC Eigen3::Eigen PRIVATE flocktrack::options)

add_subdirectory(transport)
