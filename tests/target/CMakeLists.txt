# Unit tests of flocktrack::target (the moving target's motion models).
add_executable(target_unit_tests motion_test.cpp)
target_link_libraries(target_unit_tests PRIVATE flocktrack::target GTest::gtest_main flocktrack::options)
gtest_discover_tests(target_unit_tests PROPERTIES LABELS "unit" DISCOVERY_TIMEOUT 60)
