# A rogue participant on the run's domain: each test
# starts flocktrack-rogue in one attack mode against a real 6-agent run
# (rogue_*.sh, rogue_publisher.cpp). Domains 53..59 and 64, no other test uses
# them. include()d at the end of tests/process/CMakeLists.txt, after
# flocktrack_process_test() and the flocktrack-rogue target are defined.
list(GET FLOCKTRACK_BACKENDS 0 rogue_dds)
flocktrack_process_test(process.rogue.huge_control rogue_control.sh process 600 53 ${rogue_dds} huge-control)
flocktrack_process_test(process.rogue.nan_control rogue_control.sh process 600 54 ${rogue_dds} nan-control)
flocktrack_process_test(process.rogue.future_step rogue_future_step.sh process 600 55 ${rogue_dds})
flocktrack_process_test(process.rogue.forged_status rogue_status.sh process 600 56 ${rogue_dds} forged-status)
flocktrack_process_test(process.rogue.forged_config rogue_config.sh process 600 57 ${rogue_dds})
flocktrack_process_test(process.rogue.joins_after rogue_joins.sh process 600 59 ${rogue_dds} after)
flocktrack_process_test(process.rogue.joins_before rogue_joins.sh process 600 59 ${rogue_dds} before)
# copied-status: the run's own id (public in ft_config) in a forged Aborted:
# agents take a status only from the world's participant.
flocktrack_process_test(process.rogue.copied_status rogue_status.sh process 600 64 ${rogue_dds} copied-status)

# Impostors: states and controls under real agents' ids from a
# participant that does not hold them. Forged velocities (Multi-CoM and
# Single-CoM), forged positions (once the agent waited forever: a forged q,
# kept first, made the true state "conflicting"), replayed old samples and a
# flood; the first three on every backend built, each on domain 64 (every
# process test holds the one "dds" lock, so they never overlap).
foreach(b IN LISTS FLOCKTRACK_BACKENDS)
  set(suffix "")
  if(NOT b STREQUAL rogue_dds)
    set(suffix ".${b}")
  endif()
  flocktrack_process_test(process.rogue.forged_state${suffix} rogue_impostor.sh process 600 58 ${b}
    forged-state multi --field p --offset 0.5 --ahead 1)
  flocktrack_process_test(process.rogue.forged_position${suffix} rogue_impostor.sh process 600 64 ${b}
    forged-state multi --field q --offset 0.5 --ahead 1)
  flocktrack_process_test(process.rogue.replay${suffix} rogue_impostor.sh process 600 64 ${b} replay multi)
endforeach()
flocktrack_process_test(process.rogue.forged_state_single rogue_impostor.sh process 600 64 ${rogue_dds}
  forged-state single --field p --offset 0.5 --ahead 1)
flocktrack_process_test(process.rogue.flood rogue_impostor.sh process 600 64 ${rogue_dds} flood multi --count 20)
