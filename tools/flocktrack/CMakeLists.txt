# The `flocktrack` CLI (sim, run, report, record).
add_executable(flocktrack
  main.cpp
  progress.cpp
  sim_command.cpp
  run_command.cpp
  run_options.cpp
  run_network.cpp
  launch.cpp
  world_output.cpp
  launcher_faults.cpp
  follow_run.cpp
  run_summary.cpp
  child_processes.cpp
  delay_queue.cpp
  process_memory.cpp
  report_command.cpp
  record_command.cpp
  target_command.cpp
  pki_command.cpp
)
target_link_libraries(flocktrack PRIVATE flocktrack::world flocktrack::agent flocktrack::io flocktrack::transport_select flocktrack::options)
target_compile_definitions(flocktrack PRIVATE
  FLOCKTRACK_REPORT_SCRIPT="${PROJECT_SOURCE_DIR}/tools/report/flocktrack_report.py")
