# bench_consensus_error: the consensus law's estimate error against the true
# CoM over time (CSV); plot_estimate_error.py draws docs/figures/consensus_estimate_error.png.
add_executable(bench_consensus_error consensus_error.cpp)
target_link_libraries(bench_consensus_error PRIVATE flocktrack::engine flocktrack::io flocktrack::options)
