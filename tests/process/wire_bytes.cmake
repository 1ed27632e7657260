# Wire bytes (what crossed each host's interface, DDS overhead included): a
# run with the world and every agent in a network namespace of its own
# (bench/load/netns_run.sh, docs/wire-bytes.md).
# include()d from tests/process/CMakeLists.txt after flocktrack_process_test()
# is defined. Needs root for the namespaces; the script exits 77 (skipped)
# otherwise.
if(NOT COMMAND flocktrack_process_test)
  message(FATAL_ERROR "include wire_bytes.cmake after flocktrack_process_test() is defined (tests/process/CMakeLists.txt)")
endif()
if("fastdds" IN_LIST FLOCKTRACK_BACKENDS)
  flocktrack_process_test(process.wire_bytes.fastdds wire_bytes.sh process 900 65 fastdds)
  set_tests_properties(process.wire_bytes.fastdds PROPERTIES SKIP_RETURN_CODE 77)
endif()
