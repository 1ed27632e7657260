# World and agents as threads of one test process on the in-process
# transport: whole lock-step runs compared with flocktrack sim byte for byte,
# and the protocol's edge cases (late joiner, dropped agent, lost samples,
# reader renewal). No DDS, no processes (label unit).
add_executable(runtime_unit_tests
  inprocess_run.cpp
  run_outputs.cpp
  lockstep_inprocess_test.cpp
  realtime_inprocess_test.cpp
)
target_include_directories(runtime_unit_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../io)
target_link_libraries(runtime_unit_tests PRIVATE flocktrack::world flocktrack::agent flocktrack::inprocess
  flocktrack::io flocktrack::proto spdlog::spdlog GTest::gtest_main flocktrack::options)
target_compile_definitions(runtime_unit_tests PRIVATE FLOCKTRACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(TARGET flocktrack)
  # The reference loop is checked once against the CLI's own output.
  target_compile_definitions(runtime_unit_tests PRIVATE FLOCKTRACK_BIN="$<TARGET_FILE:flocktrack>")
  add_dependencies(runtime_unit_tests flocktrack)
endif()
gtest_discover_tests(runtime_unit_tests PROPERTIES LABELS unit TIMEOUT 120 DISCOVERY_TIMEOUT 60)
