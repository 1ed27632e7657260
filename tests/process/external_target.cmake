# The target from outside: a world with
# --target-from-topic fed by `flocktrack target`. Domains 10 and 11; no other
# test uses them. include()d from tests/process/CMakeLists.txt.
list(GET FLOCKTRACK_BACKENDS 0 external_target_dds)
flocktrack_process_test(process.external_target.equal external_target.sh process 900
  equal 10 ${external_target_dds} 20 200)
flocktrack_process_test(process.external_target.killed external_target.sh process 600
  killed 11 ${external_target_dds} 20 200)
