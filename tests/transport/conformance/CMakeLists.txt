# One conformance suite over every backend the build has: the in-process one
# (label unit: synchronous, no DDS) and each DDS vendor of FLOCKTRACK_BACKENDS
# (label process: real participants on loopback). A vendor's cases share its
# DDS domain (74 + its place in FLOCKTRACK_BACKENDS), so they run one at a time.
add_executable(transport_conformance_test conformance_test.cpp)
target_link_libraries(transport_conformance_test PRIVATE flocktrack::inprocess flocktrack::transport_select
                      GTest::gtest_main flocktrack::options)
gtest_discover_tests(transport_conformance_test TEST_FILTER "*/inprocess"
  PROPERTIES LABELS unit DISCOVERY_TIMEOUT 30)
foreach(b IN LISTS FLOCKTRACK_BACKENDS)
  gtest_discover_tests(transport_conformance_test TEST_FILTER "*/${b}"
    PROPERTIES LABELS process TIMEOUT 180 RESOURCE_LOCK conformance_${b}
    DISCOVERY_TIMEOUT 30)
endforeach()
if("fastdds" IN_LIST FLOCKTRACK_BACKENDS)
  # Fast DDS as mixed-vendor runs configure it: partition changes by
  # recreating the endpoint (FLOCKTRACK_FASTDDS_TUNING=recreate=1).
  gtest_discover_tests(transport_conformance_test TEST_FILTER "*/fastdds" TEST_SUFFIX ".recreate"
    PROPERTIES LABELS process TIMEOUT 180 RESOURCE_LOCK conformance_fastdds
    ENVIRONMENT FLOCKTRACK_FASTDDS_TUNING=recreate=1 DISCOVERY_TIMEOUT 30)
endif()
