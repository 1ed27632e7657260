# Real-time mode: real processes on their own clocks, the world on
# its scaled wall clock; the launcher's faults. Domains 20..29 and 36..39, no
# other test uses them (RESOURCE_LOCK dds runs these one at a time, so the
# join tests reuse 20..21). include()d at the end of tests/process/CMakeLists.txt.
foreach(b IN LISTS FLOCKTRACK_BACKENDS)
  if(b STREQUAL "fastdds")
    set(i 0)
  elseif(b STREQUAL "cyclonedds")
    set(i 1)
  else()
    continue()
  endif()
  math(EXPR clean "20 + ${i}")
  math(EXPR lossy "22 + ${i}")
  math(EXPR killed "24 + ${i}")
  math(EXPR world_killed "26 + ${i}")
  math(EXPR paused "28 + ${i}")
  math(EXPR delayed "36 + ${i}")
  math(EXPR delayed_lockstep "38 + ${i}")
  # 30 agents x 300 steps, no fault: final positions and error within 25 % of lock-step's.
  flocktrack_process_test(process.realtime.clean.${b} realtime.sh process 600 ${clean} ${b} 30 300 0 0.25)
  # 10 % of every UDP datagram dropped in the launcher's own network namespace (needs root and iptables).
  flocktrack_process_test(process.realtime.loss.${b} realtime.sh process 600 ${lossy} ${b} 30 300 0.1 0.25)
  # 3 of 30 agents SIGKILLed at t = 0.3 s.
  flocktrack_process_test(process.realtime.killed.${b} realtime_killed.sh process 600 ${killed} ${b} 30 300 0.3)
  # The world SIGKILLed mid-run: its 4 agents leave by themselves within 5 s + 3 s slack.
  flocktrack_process_test(process.realtime.world_killed.${b} realtime_world_killed.sh process 300 ${world_killed} ${b} 4)
  # 2 of 20 agents stopped at t = 0.3 s for 4 s with --agent-timeout 2 s: held, dropped, exit 1 on resuming.
  flocktrack_process_test(process.realtime.paused.${b} realtime_paused.sh process 600 ${paused} ${b} 20 600 2 0.3 4 2)
  # 2 agents join a running flock of 20 at t = 0.2 s (domain of the clean test); lock-step refuses --join.
  flocktrack_process_test(process.realtime.join.${b} realtime_join.sh process 600 ${clean} ${b} 20 600 2 0.2)
  # --delay 20 (the samples 20 simulated ms, discovery 20 wall ms; NFQUEUE in the launcher's namespace): p05 control age >= 40 ms.
  flocktrack_process_test(process.realtime.delay.${b} realtime_delay.sh process 600 ${delayed} ${b} realtime 20 300 20 0)
  # Lock-step with --delay 5,2 (wall ms): bit-identical to flocktrack sim, 0 misses.
  flocktrack_process_test(process.lockstep.delay.${b} realtime_delay.sh process 600 ${delayed_lockstep} ${b} lockstep 10 100 5 2)
endforeach()
if("fastdds" IN_LIST FLOCKTRACK_BACKENDS)
  # Agents starved of CPU under --delay 5: none dropped (bench/faults' failed
  # point: a control already due was pushed back by every newer body). Cyclone
  # passed with the old agent too, so only Fast DDS.
  flocktrack_process_test(process.realtime.delay_starved.fastdds realtime_delay_nocom.sh process 600 80 fastdds)
endif()
