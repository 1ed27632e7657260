// The samples that cross the wire between world and agents. Plain structs with
// no vendor types; each backend maps them 1:1 onto its IDL-generated types
// (idl/flocktrack.idl). Vectors are always 3 doubles: 2-D runs leave z = 0.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace flocktrack::transport {

using Vec3 = std::array<double, 3>;

// Who sent a sample: the sending participant's RTPS GUID prefix. Every DDS
// vendor puts it in the GUID of each of a participant's writers, so the
// world and the agents can tell which participant wrote a sample, whatever
// id the sample claims (the in-process backend gives each participant one
// of its own). All zero: not known.
inline constexpr std::size_t kParticipantKeyBytes = 12;
using ParticipantKey = std::array<std::uint8_t, kParticipantKeyBytes>;

// agent -> world: "I exist, give me an id". token is random per agent process.
struct JoinRequest {
  std::uint64_t token = 0;
  std::int32_t pid = 0;
  std::string host;
};

// world -> agents (all agents read it; each keeps the one with its token).
struct Assignment {
  std::uint64_t token = 0;
  std::int32_t id = -1;
};

// world -> agents: everything an agent needs to compute its control.
// scenario_text is the protobuf text of the validated scenario (gains,
// lattice, obstacles, ...); law is "nocom", "single", "multi" or "consensus".
struct RunConfig {
  std::uint64_t run_id = 0;
  std::string scenario_text;
  std::string law;
  std::int32_t agents = 0;
};

// world -> agents: which participant the world gave each id (the one whose
// join request it answered), so that an agent takes id j's state only from
// that participant. participants holds kParticipantKeyBytes per id, id j at
// [j * 12, j * 12 + 12); a key of zeros is an id not (yet) given.
struct Roster {
  std::uint64_t run_id = 0;
  std::vector<std::uint8_t> participants;
};

enum class RunPhase : std::uint8_t { Running = 0, Done = 1, Aborted = 2 };

// world -> agents: run start/stop.
struct RunStatus {
  std::uint64_t run_id = 0;
  RunPhase phase = RunPhase::Running;
  std::uint32_t step = 0;
  std::string reason;
};

// world -> agent `id` only (O(1) per agent per step): its own state at `step`,
// the target, and how many in-range neighbours the lock-step barrier waits for.
struct Body {
  std::int32_t id = -1;
  std::uint32_t step = 0;
  double t = 0.0;
  Vec3 q{};
  Vec3 p{};
  Vec3 target_q{};
  Vec3 target_p{};
  std::int32_t expected_neighbours = 0;  // true |N_i| at this step
  std::int32_t alive = 0;                // agents in the flock at this step
  // Where the agents' discovery cells are laid out from at this step: the
  // flock's centre of mass, the same for every agent of the step. It orders
  // only the transport (cells.hpp), never a control law.
  Vec3 cell_origin{};
  // Repair timing (Karn's rule): `repeat` marks a timed re-send, so that a
  // step that waited for one is not taken as the time a healthy step takes;
  // `first_repeat_us` is the world's first-repeat interval of this step,
  // which the agents use for their own repeats: one estimate, at the one
  // process that sees every step whole.
  bool repeat = false;
  std::uint32_t first_repeat_us = 0;
};

// agent -> agents in range: the state it used for `step`. Law consensus adds
// its consensus share (common/.../com_consensus.hpp): z_i(k) of the flock's
// CoM and its α-degree |N_i(k)|; the other laws leave them zero.
struct NeighbourState {
  std::int32_t id = -1;
  std::uint32_t step = 0;
  Vec3 q{};
  Vec3 p{};
  Vec3 estimate_q{};
  Vec3 estimate_p{};
  std::int32_t degree = 0;
  bool repeat = false;  // a timed repeat (a late-match re-send is not one)
};

// What an agent's transport did during one step, reported to the world.
struct StepLoad {
  std::uint32_t state_rx_samples = 0;   // distinct NeighbourState samples received (not repeats of one held)
  std::uint32_t state_rx_in_range = 0;  // ... of which within r (used)
  std::uint64_t rx_bytes = 0;           // serialized payload bytes, all topics
  std::uint32_t tx_samples = 0;         // all topics
  std::uint64_t tx_bytes = 0;
  std::uint32_t discovery_events = 0;   // endpoint matches/unmatches, partition changes
  std::uint32_t rejected_samples = 0;   // NaN/inf/absurd samples dropped
};

// agent -> world: the control for `step` and proof of which neighbours it used.
struct Control {
  std::int32_t id = -1;
  std::uint32_t step = 0;
  Vec3 u{};
  std::int32_t neighbour_count = 0;
  std::uint64_t neighbour_checksum = 0;  // see neighbour_checksum() in common
  StepLoad load;
  // This copy is a timed repeat, or the agent's body or a neighbour state it
  // used first arrived as one: the step's length then says how long the
  // repair waited, not how long a step takes, and the world leaves it out.
  bool repaired = false;
};

// external target source -> world: the target's state at `step` (t = step·dt),
// for a world that takes its target from the topic (--target-from-topic)
// instead of the scenario's motion. run_id is the RunStatus's: a sample
// stamped for another run is ignored.
struct TargetSample {
  std::uint64_t run_id = 0;
  std::uint32_t step = 0;
  double t = 0.0;
  Vec3 q{};
  Vec3 p{};
};

}  // namespace flocktrack::transport
