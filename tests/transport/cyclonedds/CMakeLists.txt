# Cyclone DDS backend against real DDS (several participants, a child process).
# Each test case uses its own domain id (9..20) so that they run in parallel.
add_executable(cyclonedds_participant_test cyclonedds_participant_test.cpp)
target_link_libraries(cyclonedds_participant_test PRIVATE flocktrack::cyclonedds GTest::gtest flocktrack::options)
gtest_discover_tests(cyclonedds_participant_test
  PROPERTIES LABELS process TIMEOUT 120
  DISCOVERY_TIMEOUT 30)
