# Isolation between runs (an agent on domain D - 1 once joined a world on D):
# a world and its agent on one DDS domain, agents of every built vendor on
# the domains either side, for a world of each vendor. Domains 80..82 (the last of the plan, so its top
# ports are exercised too); no other test uses them. include()d at the end of
# tests/process/CMakeLists.txt.
string(REPLACE ";" "," all_vendors "${FLOCKTRACK_BACKENDS}")
foreach(b IN LISTS FLOCKTRACK_BACKENDS)
  flocktrack_process_test(process.isolation.${b} isolation.sh process 300 81 ${b} ${all_vendors})
endforeach()
