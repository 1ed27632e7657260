# DDS Security (docs/security.md): the key store of `flocktrack pki
# init` and secured runs on each vendor. Real processes over real DDS: label
# process, one at a time (RESOURCE_LOCK dds). Domains 47..52, no other test
# uses them.
set(security_bin $<TARGET_FILE_DIR:flocktrack>)
set(security_work ${CMAKE_CURRENT_BINARY_DIR}/work)

# flocktrack_security_test(NAME SCRIPT TIMEOUT ARGS...)
function(flocktrack_security_test name script timeout)
  add_test(NAME ${name} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/${script} ${ARGN})
  set_tests_properties(${name} PROPERTIES
    LABELS process TIMEOUT ${timeout} RESOURCE_LOCK dds
    ENVIRONMENT "BIN=${security_bin};SRC=${PROJECT_SOURCE_DIR};WORK=${security_work}/${name}")
endfunction()

flocktrack_security_test(process.security.pki_init pki_init.sh 120)
flocktrack_security_test(process.security.errors secure_errors.sh 120 52 ${FLOCKTRACK_BACKENDS})
set(security_domain 46)
foreach(b IN LISTS FLOCKTRACK_BACKENDS)
  math(EXPR security_domain "${security_domain} + 1")
  flocktrack_security_test(process.security.lockstep_equal.${b} secure_lockstep.sh 1500 ${security_domain} ${b} 30 300)
  math(EXPR security_domain "${security_domain} + 1")
  flocktrack_security_test(process.security.outsiders.${b} secure_outsiders.sh 900 ${security_domain} ${b})
endforeach()
