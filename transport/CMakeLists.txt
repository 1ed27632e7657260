# DDS backends of the transport interface (common/include/flocktrack/transport),
# one folder each, and flocktrack::transport_select, which picks one by name.
#
# Each backend folder defines flocktrack::<name> and a header
# <flocktrack/<name>/<name>_participant.hpp> declaring
#   std::unique_ptr<flocktrack::transport::Participant>
#   create_<name>_participant(const flocktrack::transport::ParticipantConfig&);
# with no vendor header in it.
add_subdirectory(inprocess)  # not a DDS vendor, so not in FLOCKTRACK_BACKENDS: always built
set(FLOCKTRACK_BACKENDS "")
set(FLOCKTRACK_BACKENDS_WITH_RUN_SUPPORT "")
if(FLOCKTRACK_DDS STREQUAL "fastdds" OR FLOCKTRACK_DDS STREQUAL "both")
  add_subdirectory(fastdds)
  list(APPEND FLOCKTRACK_BACKENDS fastdds)
endif()
if(FLOCKTRACK_DDS STREQUAL "cyclonedds" OR FLOCKTRACK_DDS STREQUAL "both")
  add_subdirectory(cyclonedds)
  list(APPEND FLOCKTRACK_BACKENDS cyclonedds)
endif()
set(FLOCKTRACK_BACKENDS ${FLOCKTRACK_BACKENDS} PARENT_SCOPE)
# Backends that need a run-support process (e.g. a discovery server) append
# themselves here and define start_<name>_run_support().

add_subdirectory(select)
