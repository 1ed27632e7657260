# Fast DDS backend against real DDS where it is Fast DDS's own (configuration,
# child processes; loopback only). The shared semantics: transport_conformance_test.
add_executable(fastdds_participant_test fastdds_participant_test.cpp)
target_link_libraries(fastdds_participant_test PRIVATE flocktrack::fastdds flocktrack::transport GTest::gtest
                      flocktrack::options)
gtest_discover_tests(fastdds_participant_test
  PROPERTIES LABELS process TIMEOUT 120
  DISCOVERY_TIMEOUT 30)


# The mapping and serialized_size() against Fast DDS's encoder (no network).
add_executable(fastdds_encoding_test fastdds_encoding_test.cpp)
target_include_directories(fastdds_encoding_test PRIVATE ${PROJECT_SOURCE_DIR}/transport/fastdds/src)
target_link_libraries(fastdds_encoding_test PRIVATE flocktrack_fastdds_types flocktrack::transport GTest::gtest_main
                      flocktrack::options)
gtest_discover_tests(fastdds_encoding_test PROPERTIES LABELS unit DISCOVERY_TIMEOUT 30)

# libfastrtps's syscall(SYS_gettid) answered from a per-thread cache (no network).
add_executable(thread_id_cache_test thread_id_cache_test.cpp)
target_include_directories(thread_id_cache_test PRIVATE ${PROJECT_SOURCE_DIR}/transport/fastdds/src)
target_link_libraries(thread_id_cache_test PRIVATE flocktrack::fastdds GTest::gtest_main)
gtest_discover_tests(thread_id_cache_test PROPERTIES LABELS unit DISCOVERY_TIMEOUT 30)
