# The in-process backend on its own: what the conformance suite does not
# check (the bus's inspection and loss model, lifetimes, threads) and what
# synchronous delivery makes exact (label unit).
add_executable(inprocess_participant_test inprocess_participant_test.cpp)
target_include_directories(inprocess_participant_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../conformance)
target_link_libraries(inprocess_participant_test PRIVATE flocktrack::inprocess GTest::gtest_main flocktrack::options)
gtest_discover_tests(inprocess_participant_test PROPERTIES LABELS unit DISCOVERY_TIMEOUT 30)
