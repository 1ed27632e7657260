# `flocktrack sim` on a scenario whose repulsion block is bad exits 2 with a
# message naming the field, and on the good *_repulsion file exits 0.
# -DFLOCKTRACK=<binary> -DSCENARIO=<scenarios/sine_repulsion.pbtxt> -DWORK=<dir>
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
file(READ ${SCENARIO} good)
set(block "repulsion { distance: 3 gain: 3000 }")
string(FIND "${good}" "${block}" at)
if(at EQUAL -1)
  message(FATAL_ERROR "'${block}' not in ${SCENARIO}")
endif()

# each case: replacement block | text the error must contain
set(cases
  "repulsion { distance: 0 gain: 1000 }|repulsion.distance must be > 0 and <= lattice.d (7.5), got 0"
  "repulsion { distance: 8 gain: 1000 }|repulsion.distance must be > 0 and <= lattice.d (7.5), got 8"
  "repulsion { distance: 3 gain: -1 }|repulsion.gain must be > 0"
  "repulsion { distance: 3 }|repulsion.gain is required"
  "repulsion { distance: 3 gain: nan }|repulsion.gain must be a finite number")
set(i 0)
foreach(case IN LISTS cases)
  string(FIND "${case}" "|" bar)
  string(SUBSTRING "${case}" 0 ${bar} replacement)
  math(EXPR after "${bar} + 1")
  string(SUBSTRING "${case}" ${after} -1 expected)
  string(REPLACE "${block}" "${replacement}" bad "${good}")
  set(file ${WORK}/bad${i}.pbtxt)
  file(WRITE ${file} "${bad}")
  execute_process(COMMAND ${FLOCKTRACK} sim --scenario ${file} --steps 1 --out ${WORK}/out${i}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 60)
  if(NOT rc EQUAL 2)
    message(FATAL_ERROR "'${replacement}': exit ${rc}, expected 2\n${out}${err}")
  endif()
  string(FIND "${err}" "${expected}" found)
  if(found EQUAL -1)
    message(FATAL_ERROR "'${replacement}': stderr lacks '${expected}':\n${err}")
  endif()
  math(EXPR i "${i} + 1")
endforeach()

execute_process(COMMAND ${FLOCKTRACK} sim --scenario ${SCENARIO} --steps 10 --out ${WORK}/good
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 60)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "good scenario: exit ${rc}\n${out}${err}")
endif()
