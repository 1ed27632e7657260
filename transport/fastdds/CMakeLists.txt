# flocktrack::fastdds — the Fast DDS 2.9 backend of the transport interface.
# The IDL types are generated at build time by fastddsgen into the build tree
# (never committed). No -typeobject: Cyclone DDS 0.10 matches only when no
# type information is sent. @final + XCDR1 (Fast CDR 1.x only speaks XCDR1).
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_program(FASTDDSGEN_EXECUTABLE fastddsgen REQUIRED)

get_filename_component(idl_file ${CMAKE_CURRENT_SOURCE_DIR}/../../idl/flocktrack.idl ABSOLUTE)
set(gen_dir ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(gen_sources ${gen_dir}/flocktrack.cxx ${gen_dir}/flocktrackPubSubTypes.cxx)
set(gen_headers ${gen_dir}/flocktrack.h ${gen_dir}/flocktrackPubSubTypes.h)
add_custom_command(
  OUTPUT ${gen_sources} ${gen_headers}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${gen_dir}/tmp
  COMMAND ${FASTDDSGEN_EXECUTABLE} -replace -d ${gen_dir} -t ${gen_dir}/tmp ${idl_file}
  DEPENDS ${idl_file}
  COMMENT "fastddsgen ${idl_file}"
  VERBATIM)

# Generated code builds without the project warnings (it is not ours).
add_library(flocktrack_fastdds_types OBJECT ${gen_sources} ${gen_headers})
set_target_properties(flocktrack_fastdds_types PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(flocktrack_fastdds_types PUBLIC ${gen_dir})
target_link_libraries(flocktrack_fastdds_types PUBLIC fastcdr fastrtps)
target_compile_options(flocktrack_fastdds_types PRIVATE -w)

add_library(flocktrack_fastdds
  src/fastdds_participant.cpp
  src/fastdds_settings.cpp
  src/fastdds_security.cpp
  src/discovery_server.cpp
  src/run_support.cpp
  src/thread_id_cache.cpp
  $<TARGET_OBJECTS:flocktrack_fastdds_types>
)
add_library(flocktrack::fastdds ALIAS flocktrack_fastdds)
target_include_directories(flocktrack_fastdds
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${gen_dir})
add_dependencies(flocktrack_fastdds flocktrack_fastdds_types)
target_link_libraries(flocktrack_fastdds
  PUBLIC flocktrack::transport
  PRIVATE fastrtps fastcdr flocktrack::options)

set(FLOCKTRACK_BACKENDS_WITH_RUN_SUPPORT ${FLOCKTRACK_BACKENDS_WITH_RUN_SUPPORT} fastdds PARENT_SCOPE)
