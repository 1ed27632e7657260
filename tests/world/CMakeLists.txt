# Tests of flocktrack::world::Simulation (the in-process engine), the paper's
# Theorem 1 on the free-space scenarios and `flocktrack sim` end to end (the
# readers' fuzz harness is in tests/fuzz).
add_executable(world_unit_tests
  simulation_test.cpp
  theorem1_test.cpp
  sim_cli_test.cpp
  control_check_test.cpp
  agent_liveness_test.cpp
  realtime_world_test.cpp
  join_placement_test.cpp
  target_feed_test.cpp
)
target_include_directories(world_unit_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../io)
target_link_libraries(world_unit_tests PRIVATE flocktrack::world flocktrack::io flocktrack::proto flocktrack::inprocess
                                               GTest::gtest_main flocktrack::options)
target_compile_definitions(world_unit_tests PRIVATE FLOCKTRACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(TARGET flocktrack)
  # sim_cli_test runs the CLI binary; built before the tests run.
  target_compile_definitions(world_unit_tests PRIVATE FLOCKTRACK_BIN="$<TARGET_FILE:flocktrack>")
  add_dependencies(world_unit_tests flocktrack)
endif()
gtest_discover_tests(world_unit_tests PROPERTIES LABELS "unit" TIMEOUT 300 DISCOVERY_TIMEOUT 60)
