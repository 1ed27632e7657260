# A rogue participant on the run's domain (issue 17, items 4-7): each test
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
# Forged velocities, Multi-CoM: the values checksum turns each use into a counted miss.
flocktrack_process_test(process.rogue.forged_state rogue_forged_state.sh process 600 58 ${rogue_dds} multi p 1)

# Attacks the runtime does not withstand yet: they need identities bound to
# participants (issue 14: DDS Security, the world binding ids to GUIDs).
#  - copied-status: run_id is public (ft_config); Aborted with the run's own
#    id ends the agents, which exit 0; the world drops them and "completes".
#  - forged_position: a forged q that moves a true neighbour beyond r, kept
#    first, makes the real state "conflicting": the agent waits forever.
flocktrack_process_test(process.rogue.joins_after rogue_joins.sh process 600 59 ${rogue_dds} after)
flocktrack_process_test(process.rogue.joins_before rogue_joins.sh process 600 59 ${rogue_dds} before)
flocktrack_process_test(process.rogue.copied_status rogue_status.sh process 600 64 ${rogue_dds} copied-status)
flocktrack_process_test(process.rogue.forged_state_single rogue_forged_state.sh process 600 64 ${rogue_dds} single p 1)
flocktrack_process_test(process.rogue.forged_position rogue_forged_state.sh process 600 64 ${rogue_dds} multi q 1)
set_tests_properties(process.rogue.copied_status process.rogue.forged_position PROPERTIES DISABLED TRUE)
