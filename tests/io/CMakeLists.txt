# Unit tests of flocktrack::io: scenario validation, state CSV, JSON, the
# command-line parser and the run recorder (record.pb frames).
add_executable(io_unit_tests
  scenario_test.cpp
  state_csv_test.cpp
  json_test.cpp
  cli_test.cpp
  run_recorder_test.cpp
  read_file_test.cpp
  scenario_limits_test.cpp
  record_file_test.cpp
  scenario_repulsion_test.cpp
)
target_link_libraries(io_unit_tests PRIVATE flocktrack::io flocktrack::proto GTest::gtest_main flocktrack::options)
target_compile_definitions(io_unit_tests PRIVATE FLOCKTRACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(io_unit_tests PROPERTIES LABELS "unit" DISCOVERY_TIMEOUT 60)

# Bad repulsion values through the CLI: exit 2, the field named.
if(TARGET flocktrack)
  add_test(NAME scenario_repulsion_exit_codes
           COMMAND ${CMAKE_COMMAND} -DFLOCKTRACK=$<TARGET_FILE:flocktrack>
                   -DSCENARIO=${PROJECT_SOURCE_DIR}/scenarios/sine_repulsion.pbtxt
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/scenario_repulsion_exit_codes
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/repulsion_exit_codes.cmake)
  set_tests_properties(scenario_repulsion_exit_codes PROPERTIES LABELS "unit" TIMEOUT 120)
endif()
