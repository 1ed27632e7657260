# Unit tests of flocktrack::agent: discovery cells, the state exchange (over
# the in-process transport backend, no DDS) and the neighbour inbox.
add_executable(agent_unit_tests
  cells_test.cpp
  state_exchange_test.cpp
  neighbour_inbox_test.cpp
  fresh_states_test.cpp
  renewal_test.cpp
)
target_link_libraries(agent_unit_tests PRIVATE flocktrack::agent flocktrack::inprocess GTest::gtest_main flocktrack::options)
gtest_discover_tests(agent_unit_tests PROPERTIES LABELS "unit" DISCOVERY_TIMEOUT 60)
