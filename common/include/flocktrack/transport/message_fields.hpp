// The one field list of every message (messages.hpp), in the order of
// idl/flocktrack.idl. Everything that walks a message field by field is
// derived from these lists: the serialized size (serialized_size.cpp), both
// vendors' mappings onto their generated types, and the tests' equality. A new
// field is written in three places, all checked: the struct, the IDL and the
// list here (the tests compare serialized_size with each vendor's encoder, so
// a list that misses an IDL field fails them).
//
// Each list is an X-macro: FIELDS(X) expands X(name) once per field. C++ has
// no reflection, and the vendors' generated types name their members after
// the IDL, so a list of names is what lets one line reach `m.q`, `c.q` and
// `d.q()` alike.
#pragma once

#define FLOCKTRACK_JOIN_REQUEST_FIELDS(X) X(token) X(pid) X(host)
#define FLOCKTRACK_ASSIGNMENT_FIELDS(X) X(token) X(id)
#define FLOCKTRACK_RUN_CONFIG_FIELDS(X) X(run_id) X(scenario_text) X(law) X(agents)
#define FLOCKTRACK_ROSTER_FIELDS(X) X(run_id) X(participants)
#define FLOCKTRACK_RUN_STATUS_FIELDS(X) X(run_id) X(phase) X(step) X(reason)
#define FLOCKTRACK_BODY_FIELDS(X) \
  X(id) X(step) X(t) X(q) X(p) X(target_q) X(target_p) X(expected_neighbours) X(alive) X(cell_origin) X(repeat) X(first_repeat_us)
#define FLOCKTRACK_NEIGHBOUR_STATE_FIELDS(X) X(id) X(step) X(q) X(p) X(estimate_q) X(estimate_p) X(degree) X(repeat)
#define FLOCKTRACK_STEP_LOAD_FIELDS(X) \
  X(state_rx_samples) X(state_rx_in_range) X(rx_bytes) X(tx_samples) X(tx_bytes) X(discovery_events) X(rejected_samples)
#define FLOCKTRACK_CONTROL_FIELDS(X) X(id) X(step) X(u) X(neighbour_count) X(neighbour_checksum) X(load) X(repaired)
#define FLOCKTRACK_TARGET_SAMPLE_FIELDS(X) X(run_id) X(step) X(t) X(q) X(p)

// Every message (and the nested StepLoad) with its list: M(Type, FIELDS).
#define FLOCKTRACK_FOR_EACH_MESSAGE(M)                 \
  M(JoinRequest, FLOCKTRACK_JOIN_REQUEST_FIELDS)       \
  M(Assignment, FLOCKTRACK_ASSIGNMENT_FIELDS)          \
  M(RunConfig, FLOCKTRACK_RUN_CONFIG_FIELDS)           \
  M(RunStatus, FLOCKTRACK_RUN_STATUS_FIELDS)           \
  M(Roster, FLOCKTRACK_ROSTER_FIELDS)                  \
  M(Body, FLOCKTRACK_BODY_FIELDS)                      \
  M(NeighbourState, FLOCKTRACK_NEIGHBOUR_STATE_FIELDS) \
  M(StepLoad, FLOCKTRACK_STEP_LOAD_FIELDS)             \
  M(Control, FLOCKTRACK_CONTROL_FIELDS)                \
  M(TargetSample, FLOCKTRACK_TARGET_SAMPLE_FIELDS)
