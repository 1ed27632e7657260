// Field-by-field mapping between the neutral messages (messages.hpp) and the
// fastddsgen types generated at build time from idl/flocktrack.idl.
#pragma once

#include "flocktrack.h"
#include "flocktrackPubSubTypes.h"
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
FLOCKTRACK_BIND(State, NeighborState, NeighborState)
FLOCKTRACK_BIND(Control, Control, Control)
FLOCKTRACK_BIND(Target, TargetSample, TargetSample)
#undef FLOCKTRACK_BIND

// ---- neutral -> generated ----------------------------------------------------

inline void to_dds(const JoinRequest& m, gen::JoinRequest& d) {
  d.token(m.token);
  d.pid(m.pid);
  d.host(m.host);
}
inline void to_dds(const Assignment& m, gen::Assignment& d) {
  d.token(m.token);
  d.id(m.id);
}
inline void to_dds(const RunConfig& m, gen::RunConfig& d) {
  d.run_id(m.run_id);
  d.scenario_text(m.scenario_text);
  d.law(m.law);
  d.agents(m.agents);
}
inline void to_dds(const RunStatus& m, gen::RunStatus& d) {
  d.run_id(m.run_id);
  d.phase(static_cast<uint8_t>(m.phase));
  d.step(m.step);
  d.reason(m.reason);
}
inline void to_dds(const Body& m, gen::Body& d) {
  d.id(m.id);
  d.step(m.step);
  d.t(m.t);
  d.q(m.q);
  d.p(m.p);
  d.target_q(m.target_q);
  d.target_p(m.target_p);
  d.expected_neighbours(m.expected_neighbours);
  d.alive(m.alive);
}
inline void to_dds(const NeighborState& m, gen::NeighborState& d) {
  d.id(m.id);
  d.step(m.step);
  d.q(m.q);
  d.p(m.p);
  d.estimate_q(m.estimate_q);
  d.estimate_p(m.estimate_p);
  d.degree(m.degree);
}
inline void to_dds(const Control& m, gen::Control& d) {
  d.id(m.id);
  d.step(m.step);
  d.u(m.u);
  d.neighbour_count(m.neighbour_count);
  d.neighbour_checksum(m.neighbour_checksum);
  gen::StepLoad& l = d.load();
  l.state_rx_samples(m.load.state_rx_samples);
  l.state_rx_in_range(m.load.state_rx_in_range);
  l.rx_bytes(m.load.rx_bytes);
  l.tx_samples(m.load.tx_samples);
  l.tx_bytes(m.load.tx_bytes);
  l.discovery_events(m.load.discovery_events);
  l.rejected_samples(m.load.rejected_samples);
}

inline void to_dds(const TargetSample& m, gen::TargetSample& d) {
  d.run_id(m.run_id);
  d.step(m.step);
  d.t(m.t);
  d.q(m.q);
  d.p(m.p);
}

// ---- generated -> neutral ----------------------------------------------------

inline void from_dds(const gen::JoinRequest& d, JoinRequest& m) {
  m.token = d.token();
  m.pid = d.pid();
  m.host = d.host();
}
inline void from_dds(const gen::Assignment& d, Assignment& m) {
  m.token = d.token();
  m.id = d.id();
}
inline void from_dds(const gen::RunConfig& d, RunConfig& m) {
  m.run_id = d.run_id();
  m.scenario_text = d.scenario_text();
  m.law = d.law();
  m.agents = d.agents();
}
inline void from_dds(const gen::RunStatus& d, RunStatus& m) {
  m.run_id = d.run_id();
  m.phase = static_cast<RunPhase>(d.phase());
  m.step = d.step();
  m.reason = d.reason();
}
inline void from_dds(const gen::Body& d, Body& m) {
  m.id = d.id();
  m.step = d.step();
  m.t = d.t();
  m.q = d.q();
  m.p = d.p();
  m.target_q = d.target_q();
  m.target_p = d.target_p();
  m.expected_neighbours = d.expected_neighbours();
  m.alive = d.alive();
}
inline void from_dds(const gen::NeighborState& d, NeighborState& m) {
  m.id = d.id();
  m.step = d.step();
  m.q = d.q();
  m.p = d.p();
  m.estimate_q = d.estimate_q();
  m.estimate_p = d.estimate_p();
  m.degree = d.degree();
}
inline void from_dds(const gen::Control& d, Control& m) {
  m.id = d.id();
  m.step = d.step();
  m.u = d.u();
  m.neighbour_count = d.neighbour_count();
  m.neighbour_checksum = d.neighbour_checksum();
  const gen::StepLoad& l = d.load();
  m.load.state_rx_samples = l.state_rx_samples();
  m.load.state_rx_in_range = l.state_rx_in_range();
  m.load.rx_bytes = l.rx_bytes();
  m.load.tx_samples = l.tx_samples();
  m.load.tx_bytes = l.tx_bytes();
  m.load.discovery_events = l.discovery_events();
  m.load.rejected_samples = l.rejected_samples();
}

inline void from_dds(const gen::TargetSample& d, TargetSample& m) {
  m.run_id = d.run_id();
  m.step = d.step();
  m.t = d.t();
  m.q = d.q();
  m.p = d.p();
}

}  // namespace flocktrack::transport::fastdds_impl
