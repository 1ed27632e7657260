# DDS backends of the transport interface (common/include/flocktrack/transport),
# one folder each, and flocktrack::transport_select, which picks one by name.
#
# Each backend folder defines flocktrack::<name> and a header
# <flocktrack/<name>/<name>_participant.hpp> declaring
#   std::unique_ptr<flocktrack::transport::Participant>
#   create_<name>_participant(const flocktrack::transport::ParticipantConfig&);
# with no vendor header in it.
set(FLOCKTRACK_BACKENDS "")
if(FLOCKTRACK_DDS STREQUAL "fastdds" OR FLOCKTRACK_DDS STREQUAL "both")
  add_subdirectory(fastdds)
  list(APPEND FLOCKTRACK_BACKENDS fastdds)
endif()
if(FLOCKTRACK_DDS STREQUAL "cyclonedds" OR FLOCKTRACK_DDS STREQUAL "both")
  add_subdirectory(cyclonedds)
  list(APPEND FLOCKTRACK_BACKENDS cyclonedds)
endif()
set(FLOCKTRACK_BACKENDS ${FLOCKTRACK_BACKENDS} PARENT_SCOPE)

add_subdirectory(select)
