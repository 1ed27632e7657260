# flocktrack::transport_select — create_participant(vendor, config) over the
# backends this build has. The table is generated from FLOCKTRACK_BACKENDS so
# that no vendor #ifdef exists in the sources.
set(includes "")
set(rows "")
foreach(b IN LISTS FLOCKTRACK_BACKENDS)
  string(APPEND includes "#include \"flocktrack/${b}/${b}_participant.hpp\"\n")
  if(b IN_LIST FLOCKTRACK_BACKENDS_WITH_RUN_SUPPORT)
    string(APPEND rows "    {\"${b}\", &create_${b}_participant, &start_${b}_run_support},\n")
  else()
    string(APPEND rows "    {\"${b}\", &create_${b}_participant, nullptr},\n")
  endif()
endforeach()
configure_file(backends.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/backends.cpp @ONLY)

add_library(flocktrack_transport_select ${CMAKE_CURRENT_BINARY_DIR}/backends.cpp)
add_library(flocktrack::transport_select ALIAS flocktrack_transport_select)
target_include_directories(flocktrack_transport_select PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(flocktrack_transport_select PUBLIC flocktrack::transport PRIVATE flocktrack::options)
foreach(b IN LISTS FLOCKTRACK_BACKENDS)
  target_link_libraries(flocktrack_transport_select PRIVATE flocktrack::${b})
endforeach()
