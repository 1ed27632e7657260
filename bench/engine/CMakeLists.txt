# bench_engine: wall time of the in-process engine (world::Simulation::step()
# plus metrics() every step, no file output) for the three laws, on the
# reference sine scenario (120 agents, 4250 steps) and on 10,000 agents ×
# 1000 steps. A plain executable, not a test: run build/.../bench_engine.
add_executable(bench_engine engine_bench.cpp)
target_link_libraries(bench_engine PRIVATE flocktrack::engine flocktrack::io flocktrack::options)
target_compile_definitions(bench_engine PRIVATE FLOCKTRACK_SCENARIOS_DIR="${PROJECT_SOURCE_DIR}/scenarios")
