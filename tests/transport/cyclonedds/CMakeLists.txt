# Cyclone DDS backend against real DDS where it is Cyclone's own (configuration,
# a child process). The shared semantics: transport_conformance_test.
# Each test case uses its own domain id (9..20) so that they run in parallel.
add_executable(cyclonedds_participant_test cyclonedds_participant_test.cpp)
target_link_libraries(cyclonedds_participant_test PRIVATE flocktrack::cyclonedds GTest::gtest flocktrack::options)
gtest_discover_tests(cyclonedds_participant_test
  PROPERTIES LABELS process TIMEOUT 120
  DISCOVERY_TIMEOUT 30)

# The mapping and serialized_size() against Cyclone's stream writer (no network).
add_executable(cyclonedds_encoding_test cyclonedds_encoding_test.cpp)
target_include_directories(cyclonedds_encoding_test PRIVATE ${PROJECT_SOURCE_DIR}/transport/cyclonedds/src)
target_link_libraries(cyclonedds_encoding_test PRIVATE flocktrack_cyclonedds_types flocktrack::transport GTest::gtest_main
                      flocktrack::options)
gtest_discover_tests(cyclonedds_encoding_test PROPERTIES LABELS unit DISCOVERY_TIMEOUT 30)
