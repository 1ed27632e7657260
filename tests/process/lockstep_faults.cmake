# Lock-step under faults (real processes, real DDS): starved and paused
# agents, a killed agent, UDP loss, a late joiner, --join, orphans of a killed
# launcher or world, a dropped remote agent coming back, a stalled step, a foreign world on
# the domain. Domains 67..79, no other test uses them; tests that share one
# never run at once (RESOURCE_LOCK dds). include()d at the end of
# tests/process/CMakeLists.txt.
foreach(b IN LISTS FLOCKTRACK_BACKENDS)
  if(b STREQUAL "fastdds")
    set(i 0)
  elseif(b STREQUAL "cyclonedds")
    set(i 1)
  else()
    continue()
  endif()
  math(EXPR paused "67 + ${i}")
  math(EXPR loss "70 + ${i}")
  math(EXPR late "73 + ${i}")
  math(EXPR orphans "75 + ${i}")
  math(EXPR silent "77 + ${i}")
  # 30 agents x 300 steps on two busy cores, one agent stopped 15 s mid-run.
  flocktrack_process_test(process.faults.paused.${b} lockstep_paused.sh process 1500 ${paused} ${b} 30 300 15)
  # 10% of every UDP datagram dropped, in a network namespace of the test's own (needs iptables): in lock-step,
  # loss must cost time, never correctness.
  flocktrack_process_test(process.faults.loss.${b} lockstep_loss.sh process 1500 ${loss} ${b} 20 200 0.10)
  flocktrack_process_test(process.faults.late_joiner.${b} late_joiner.sh process 900 ${late} ${b} 20 200 8)
  # --join K@T in lock-step: bit-identical to flocktrack sim --join (Single-CoM: every agent hears the joiners).
  flocktrack_process_test(process.faults.join.${b} lockstep_join.sh process 600 ${late} ${b} multi 20 300 3 0.3)
  flocktrack_process_test(process.faults.join_single.${b} lockstep_join.sh process 600 ${late} ${b} single 12 300 2 0.25
    front)
  # Fast DDS with its discovery server, so that the server is checked too.
  flocktrack_process_test(process.faults.launcher_killed.${b} launcher_killed.sh process 900 ${orphans} ${b} 30 server)
  flocktrack_process_test(process.faults.world_killed.${b} world_killed.sh process 600 ${silent} ${b} 4)
  flocktrack_process_test(process.faults.agent_revoked.${b} agent_revoked.sh process 600 79 ${b} 8)
  flocktrack_process_test(process.faults.foreign_world.${b} foreign_world.sh process 600 69 ${b})
  flocktrack_process_test(process.faults.world_aborted.${b} world_aborted.sh process 300 69 ${b})
  # A paused agent is waited for; a running one that sends nothing (its traffic cut in the test's own network
  # namespace) ends the run as failed after --stall-timeout.
  flocktrack_process_test(process.faults.stalled.${b} lockstep_stalled.sh process 300 69 ${b} 4 4)
endforeach()
# process.agent_killed (CMakeLists.txt, domain 62) is the Fast DDS one.
if("cyclonedds" IN_LIST FLOCKTRACK_BACKENDS)
  flocktrack_process_test(process.agent_killed.cyclonedds agent_killed.sh process 900 72 cyclonedds)
endif()
