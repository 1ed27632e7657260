# Lock-step under faults: starved and paused agents, a killed agent, UDP
# loss, a late joiner, orphans of a killed launcher or world, a foreign
# world on the domain. Domains 67..79 (69 unused); no other test uses them.
# include()d at the end of tests/process/CMakeLists.txt.
foreach(b IN LISTS FLOCKTRACK_BACKENDS)
  if(b STREQUAL "fastdds")
    set(offset 0)
  elseif(b STREQUAL "cyclonedds")
    set(offset 1)
  else()
    continue()
  endif()
  math(EXPR paused_domain "67 + ${offset}")
  math(EXPR loss_domain "70 + ${offset}")
  flocktrack_process_test(process.faults.paused.${b} lockstep_paused.sh process 1500 ${paused_domain} ${b} 30 300 15)
  flocktrack_process_test(process.faults.loss.${b} lockstep_loss.sh process 1500 ${loss_domain} ${b} 20 200 0.05)
endforeach()
# process.agent_killed (CMakeLists.txt, domain 62) is the Fast DDS one.
if("cyclonedds" IN_LIST FLOCKTRACK_BACKENDS)
  flocktrack_process_test(process.agent_killed.cyclonedds agent_killed.sh process 900 72 cyclonedds)
endif()
foreach(b IN LISTS FLOCKTRACK_BACKENDS)
  if(b STREQUAL "fastdds")
    flocktrack_process_test(process.faults.late_joiner.${b} late_joiner.sh process 900 73 ${b} 20 200 8)
  elseif(b STREQUAL "cyclonedds")
    flocktrack_process_test(process.faults.late_joiner.${b} late_joiner.sh process 900 74 ${b} 20 200 8)
  endif()
endforeach()
