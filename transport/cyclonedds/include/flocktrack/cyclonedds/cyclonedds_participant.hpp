// Cyclone DDS 0.10 backend of the transport interface. No Cyclone header is
// included here: callers see only the vendor-neutral Participant.
#pragma once

#include <memory>
#include <string>

#include "flocktrack/transport/participant.hpp"

namespace flocktrack::transport {

// Creates a participant in config.domain_id. The Cyclone domain of a process
// is configured from `config` by the first participant created in it (see
// cyclonedds_config_xml); later participants of the same process and domain
// share that domain and its network settings.
std::unique_ptr<Participant> create_cyclonedds_participant(const ParticipantConfig& config);

// The Cyclone XML configuration the backend uses for `config`, exactly as
// passed to dds_create_domain (without the optional user fragment from
// $FLOCKTRACK_CYCLONEDDS_XML, which is appended after it and overrides it).
// Exposed for tests, logs and the discovery probe.
std::string cyclonedds_config_xml(const ParticipantConfig& config);

}  // namespace flocktrack::transport
