# flocktrack::io — the edges: scenario files, CSV states, run output folders.
add_library(flocktrack_io
  src/append_file.cpp
  src/read_file.cpp
  src/record_file.cpp
  src/scenario.cpp
  src/state_csv.cpp
  src/json.cpp
  src/run_recorder.cpp
  src/cli.cpp
  src/stop_signal.cpp
)
add_library(flocktrack::io ALIAS flocktrack_io)
target_include_directories(flocktrack_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(flocktrack_io
  PUBLIC flocktrack::common flocktrack::target
  PRIVATE flocktrack::proto flocktrack::options)
