# flocktrack::inprocess — the transport interface over a Bus in this process
# instead of DDS: world and agents in one test process. Always built (it has
# no vendor dependency), whatever FLOCKTRACK_DDS says.
add_library(flocktrack_inprocess
  src/sample_type.cpp
  src/bus_core.cpp
  src/bus.cpp
  src/inprocess_participant.cpp
)
add_library(flocktrack::inprocess ALIAS flocktrack_inprocess)
target_include_directories(flocktrack_inprocess PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(flocktrack_inprocess PUBLIC flocktrack::transport PRIVATE flocktrack::options)
