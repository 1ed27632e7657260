# Tests of the report tool (tools/report/flocktrack_report.py). It needs
# Debian's python3 with python3-matplotlib and python3-numpy (scripts/setup.sh);
# /usr/bin/python3 is preferred over a python3 earlier on PATH (pyenv, venv)
# that lacks them.
set(FLOCKTRACK_REPORT_SCRIPT ${PROJECT_SOURCE_DIR}/tools/report/flocktrack_report.py)
find_program(FLOCKTRACK_REPORT_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT FLOCKTRACK_REPORT_PYTHON)
  find_program(FLOCKTRACK_REPORT_PYTHON NAMES python3)
endif()
if(NOT FLOCKTRACK_REPORT_PYTHON)
  message(WARNING "tests/tools: no python3 found; report tests not registered")
  return()
endif()
execute_process(COMMAND ${FLOCKTRACK_REPORT_PYTHON} -c "import matplotlib, numpy"
                RESULT_VARIABLE _report_py_rc OUTPUT_QUIET ERROR_QUIET)
if(NOT _report_py_rc EQUAL 0)
  # Registered anyway: a missing package must fail the test, not hide it.
  message(WARNING "tests/tools: ${FLOCKTRACK_REPORT_PYTHON} cannot import matplotlib/numpy "
                  "(run scripts/setup.sh); report tests will fail")
endif()

add_test(NAME report_synthetic
         COMMAND ${FLOCKTRACK_REPORT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_report.py)
set_tests_properties(report_synthetic PROPERTIES
  LABELS "unit"
  TIMEOUT 120
  ENVIRONMENT "FLOCKTRACK_REPORT_SCRIPT=${FLOCKTRACK_REPORT_SCRIPT}")

# End to end: a tiny in-process sim, then the report on its output folder.
# Registered once the `flocktrack` CLI target and tests/data/tiny.pbtxt exist.
set(_tiny_scenario ${PROJECT_SOURCE_DIR}/tests/data/tiny.pbtxt)
if(TARGET flocktrack AND EXISTS ${_tiny_scenario})
  add_test(NAME report_from_sim
           COMMAND ${CMAKE_COMMAND}
                   -DFLOCKTRACK=$<TARGET_FILE:flocktrack>
                   -DPYTHON=${FLOCKTRACK_REPORT_PYTHON}
                   -DSCRIPT=${FLOCKTRACK_REPORT_SCRIPT}
                   -DSCENARIO=${_tiny_scenario}
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/report_from_sim
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/run_report_from_sim.cmake)
  set_tests_properties(report_from_sim PROPERTIES LABELS "unit" TIMEOUT 300)
endif()
