# flocktrack::agent — one sensor as a process; flocktrack-agent.
add_library(flocktrack_agent
  src/cells.cpp
  src/state_exchange.cpp
  src/neighbour_inbox.cpp
  src/agent_node.cpp
  src/fresh_states.cpp
  src/realtime_agent.cpp
)
add_library(flocktrack::agent ALIAS flocktrack_agent)
target_include_directories(flocktrack_agent PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(flocktrack_agent
  PUBLIC flocktrack::common flocktrack::transport
  PRIVATE flocktrack::io spdlog::spdlog flocktrack::options)

add_executable(flocktrack-agent src/main.cpp)
target_link_libraries(flocktrack-agent PRIVATE flocktrack::agent flocktrack::io flocktrack::transport_select
  spdlog::spdlog flocktrack::options)
