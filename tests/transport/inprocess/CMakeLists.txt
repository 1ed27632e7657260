# The in-process backend on its own: synchronous delivery, so every DDS
# semantic it promises is checked exactly (label unit).
add_executable(inprocess_participant_test inprocess_participant_test.cpp)
target_include_directories(inprocess_participant_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../conformance)
target_link_libraries(inprocess_participant_test PRIVATE flocktrack::inprocess GTest::gtest_main flocktrack::options)
gtest_discover_tests(inprocess_participant_test PROPERTIES LABELS unit DISCOVERY_TIMEOUT 30)
