# flocktrack::cyclonedds — the Cyclone DDS 0.10 (C API) backend of the
# transport interface. The C types are generated from idl/flocktrack.idl by
# idlc at build time into the build tree; generated code is never committed.
find_package(CycloneDDS 0.10 REQUIRED)
# Debian's CycloneDDS package exports no idlc target; idlc comes from cyclonedds-tools.
find_program(FLOCKTRACK_IDLC idlc REQUIRED DOC "Cyclone DDS IDL compiler (cyclonedds-tools)")

set(flocktrack_idl ${CMAKE_CURRENT_SOURCE_DIR}/../../idl/flocktrack.idl)
set(gen_dir ${CMAKE_CURRENT_BINARY_DIR}/generated)
# -x final: the IDL marks every type @final anyway; say it so a new type
#    without an annotation stays XCDR1-compatible with Fast DDS 2.9.
# -t: no XTypes type information in discovery. Endpoints then match on topic
#    and type name ("flocktrack_idl::Body"), as Fast DDS 2.9 does without
#    type objects, and no TypeLookup round trip can hold a match back.
add_custom_command(
  OUTPUT ${gen_dir}/flocktrack.c ${gen_dir}/flocktrack.h
  COMMAND ${CMAKE_COMMAND} -E make_directory ${gen_dir}
  COMMAND ${FLOCKTRACK_IDLC} -t -x final -o ${gen_dir} ${flocktrack_idl}
  DEPENDS ${flocktrack_idl}
  COMMENT "idlc: generating Cyclone DDS C types from flocktrack.idl"
  VERBATIM)
# Generated code builds without the project warnings (it is not ours).
add_library(flocktrack_cyclonedds_types OBJECT ${gen_dir}/flocktrack.c ${gen_dir}/flocktrack.h)
set_target_properties(flocktrack_cyclonedds_types PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(flocktrack_cyclonedds_types PUBLIC ${gen_dir})
target_link_libraries(flocktrack_cyclonedds_types PUBLIC CycloneDDS::ddsc)
target_compile_options(flocktrack_cyclonedds_types PRIVATE -w)

add_library(flocktrack_cyclonedds
  src/cyclonedds_participant.cpp
  src/cyclonedds_config.cpp
  src/cyclonedds_security.cpp
  src/bind_pin.cpp
  $<TARGET_OBJECTS:flocktrack_cyclonedds_types>
)
add_library(flocktrack::cyclonedds ALIAS flocktrack_cyclonedds)
target_include_directories(flocktrack_cyclonedds
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${gen_dir})
target_link_libraries(flocktrack_cyclonedds
  PUBLIC flocktrack::transport
  PRIVATE CycloneDDS::ddsc flocktrack::options)
