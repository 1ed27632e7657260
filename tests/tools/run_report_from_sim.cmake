# Driver of the report_from_sim test (cmake -P). Inputs:
#   FLOCKTRACK  the flocktrack CLI     PYTHON  interpreter for the report
#   SCRIPT      flocktrack_report.py   SCENARIO  a tiny scenario file
#   WORK        scratch folder (emptied first)
foreach(v FLOCKTRACK PYTHON SCRIPT SCENARIO WORK)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "run_report_from_sim.cmake: -D${v}=... not given")
  endif()
endforeach()

file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})

execute_process(COMMAND ${FLOCKTRACK} sim --scenario ${SCENARIO} --law multi --out ${WORK}/run
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "flocktrack sim failed (exit ${rc})")
endif()
foreach(f metrics.csv summary.json snapshots.csv)
  if(NOT EXISTS ${WORK}/run/${f})
    message(FATAL_ERROR "flocktrack sim wrote no ${WORK}/run/${f}")
  endif()
endforeach()

execute_process(COMMAND ${PYTHON} ${SCRIPT} ${WORK}/run --out ${WORK}/report
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "flocktrack_report.py failed (exit ${rc})")
endif()

foreach(pattern error_*.png snapshots_*.png report.md)
  file(GLOB found ${WORK}/report/${pattern})
  if(NOT found)
    message(FATAL_ERROR "report wrote no ${WORK}/report/${pattern}")
  endif()
endforeach()
file(GLOB pngs ${WORK}/report/*.png)
foreach(png ${pngs})
  file(READ ${png} sig LIMIT 8 HEX)
  if(NOT sig STREQUAL "89504e470d0a1a0a")
    message(FATAL_ERROR "${png} is not a PNG")
  endif()
endforeach()
message(STATUS "report_from_sim: ok (${pngs})")
