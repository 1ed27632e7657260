# Fast DDS backend against real DDS (two participants in one process, loopback only).
add_executable(fastdds_participant_test fastdds_participant_test.cpp)
target_link_libraries(fastdds_participant_test PRIVATE flocktrack::fastdds flocktrack::transport GTest::gtest
                      flocktrack::options)
gtest_discover_tests(fastdds_participant_test
  PROPERTIES LABELS process TIMEOUT 120
  DISCOVERY_TIMEOUT 30)

