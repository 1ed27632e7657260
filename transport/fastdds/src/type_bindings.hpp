// The mapping between the neutral messages (messages.hpp) and the
// fastddsgen types generated at build time from idl/flocktrack.idl.
#pragma once

#include <cstdint>

#include "flocktrack.h"
#include "flocktrackPubSubTypes.h"
#include "flocktrack/transport/message_fields.hpp"
#include "flocktrack/transport/messages.hpp"
#include "flocktrack/transport/topics.hpp"

namespace flocktrack::transport::fastdds_impl {

namespace gen = ::flocktrack_idl;

template <Topic T>
struct Binding;

#define FLOCKTRACK_BIND(TOPIC, MSG, DDS)      \
  template <>                                 \
  struct Binding<Topic::TOPIC> {              \
    using Msg = MSG;                          \
    using Dds = gen::DDS;                     \
    using PubSub = gen::DDS##PubSubType;      \
  };
FLOCKTRACK_BIND(Join, JoinRequest, JoinRequest)
FLOCKTRACK_BIND(Assignment, Assignment, Assignment)
FLOCKTRACK_BIND(Config, RunConfig, RunConfig)
FLOCKTRACK_BIND(Status, RunStatus, RunStatus)
FLOCKTRACK_BIND(Body, Body, Body)
FLOCKTRACK_BIND(State, NeighbourState, NeighbourState)
FLOCKTRACK_BIND(Control, Control, Control)
FLOCKTRACK_BIND(Target, TargetSample, TargetSample)
FLOCKTRACK_BIND(Roster, Roster, Roster)
#undef FLOCKTRACK_BIND

// ---- neutral <-> generated, from the one field list (message_fields.hpp) ------
// fastddsgen names each accessor after its IDL member: d.q() is the member q,
// by reference, so one line per direction serves every field.

template <class T>
void copy_field(const T& from, T& to) {
  to = from;
}
inline void copy_field(RunPhase from, std::uint8_t& to) { to = static_cast<std::uint8_t>(from); }
inline void copy_field(std::uint8_t from, RunPhase& to) { to = static_cast<RunPhase>(from); }
inline void copy_field(const StepLoad& from, gen::StepLoad& to);
inline void copy_field(const gen::StepLoad& from, StepLoad& to);

#define FLOCKTRACK_TO_DDS(f) copy_field(m.f, d.f());
#define FLOCKTRACK_FROM_DDS(f) copy_field(d.f(), m.f);
#define FLOCKTRACK_MAP(Type, FIELDS)                                                \
  inline void to_dds(const Type& m, gen::Type& d) { FIELDS(FLOCKTRACK_TO_DDS) }     \
  inline void from_dds(const gen::Type& d, Type& m) { FIELDS(FLOCKTRACK_FROM_DDS) }
FLOCKTRACK_FOR_EACH_MESSAGE(FLOCKTRACK_MAP)
#undef FLOCKTRACK_MAP
#undef FLOCKTRACK_FROM_DDS
#undef FLOCKTRACK_TO_DDS

inline void copy_field(const StepLoad& from, gen::StepLoad& to) { to_dds(from, to); }
inline void copy_field(const gen::StepLoad& from, StepLoad& to) { from_dds(from, to); }

}  // namespace flocktrack::transport::fastdds_impl
