# Unit tests of flocktrack::common: every function against values computed
# by hand from the paper's formulas (Sec. II–III), and the laws against an
# O(n²) transcription of eqs. (9), (13), (14)/(15).
add_executable(common_unit_tests
  flocking_test.cpp
  beta_agent_test.cpp
  control_law_test.cpp
  neighbour_grid_test.cpp
  flock_metrics_test.cpp
  initial_state_test.cpp
  backoff_test.cpp
  com_consensus_test.cpp
  theorem1_3d_test.cpp
  age_histogram_test.cpp
  repulsion_test.cpp
  run_model_test.cpp
)
target_link_libraries(common_unit_tests PRIVATE flocktrack::common GTest::gtest_main flocktrack::options)
gtest_discover_tests(common_unit_tests PROPERTIES LABELS "unit" DISCOVERY_TIMEOUT 60)
