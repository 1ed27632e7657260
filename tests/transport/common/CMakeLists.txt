# The vendor-neutral transport pieces (domain port plan, lock files,
# DomainLease): no DDS, so a unit test built whatever FLOCKTRACK_BACKENDS says.
add_executable(domain_plan_test domain_plan_test.cpp)
target_link_libraries(domain_plan_test PRIVATE flocktrack::transport GTest::gtest GTest::gtest_main flocktrack::options)
gtest_discover_tests(domain_plan_test PROPERTIES LABELS unit DISCOVERY_TIMEOUT 30)

add_executable(id_owners_test id_owners_test.cpp)
target_link_libraries(id_owners_test PRIVATE flocktrack::transport GTest::gtest GTest::gtest_main flocktrack::options)
gtest_discover_tests(id_owners_test PROPERTIES LABELS unit DISCOVERY_TIMEOUT 30)
