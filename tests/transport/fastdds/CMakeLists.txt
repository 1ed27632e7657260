# Fast DDS backend against real DDS (two participants in one process, loopback only).
add_executable(fastdds_participant_test fastdds_participant_test.cpp)
target_link_libraries(fastdds_participant_test PRIVATE flocktrack::fastdds flocktrack::transport GTest::gtest
                      flocktrack::options)
gtest_discover_tests(fastdds_participant_test
  PROPERTIES LABELS process TIMEOUT 120
  DISCOVERY_TIMEOUT 30)

# The vendor-neutral isolation pieces (domain port plan, lock files,
# DomainLease): no DDS, so a unit test. Lives here until the tests have a
# vendor-neutral transport folder.
add_executable(domain_plan_test domain_plan_test.cpp)
target_link_libraries(domain_plan_test PRIVATE flocktrack::transport GTest::gtest GTest::gtest_main flocktrack::options)
gtest_discover_tests(domain_plan_test PROPERTIES LABELS unit DISCOVERY_TIMEOUT 30)
