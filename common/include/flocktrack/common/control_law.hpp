// The three tracking laws of the paper, for one agent:
//   No-CoM      eq. (9)
//   Single-CoM  eq. (13): adds −c_sc(q̄ − q_mt) − c_sc(p̄ − p_mt), CoM of all
//   Multi-CoM   eq. (14): adds the same with the CoM of i and its α-neighbours (15)
//   Consensus   eq. (13) with i's consensus estimate of the CoM (com_consensus.hpp)
// Neighbour terms are summed in ascending id order in every host, so the
// engine and the distributed agents produce identical bits.
#pragma once

#include <cstdint>
#include <span>

#include "flocktrack/common/params.hpp"
#include "flocktrack/common/vec.hpp"

namespace flocktrack {

struct AgentState {
  std::int32_t id = -1;
  Vec q = Vec::Zero();
  Vec p = Vec::Zero();
};

struct TargetState {
  Vec q = Vec::Zero();
  Vec p = Vec::Zero();
};

struct CentreOfMass {
  Vec q = Vec::Zero();
  Vec p = Vec::Zero();
};

struct ControlInput {
  const AgentState& self;
  // α-neighbours: every agent within r of self, sorted by ascending id,
  // self excluded.
  std::span<const AgentState> neighbours;
  std::span<const Obstacle> obstacles;
  const TargetState& target;
  // Single-CoM only: the CoM of the whole flock (see flock_centre_of_mass).
  const CentreOfMass* flock_com = nullptr;
  // Consensus only: this agent's estimate of the flock's CoM (com_consensus.hpp).
  const CentreOfMass* com_estimate = nullptr;
};

// f_i^α + f_i^β: the flocking part shared by all three laws.
Vec flocking_terms(const ControlInput& in, const FlockParams& fp, const Gains& g);

// u_i for the given law. Throws std::invalid_argument for Single-CoM
// without flock_com and for Consensus without com_estimate.
Vec control(Law law, const ControlInput& in, const FlockParams& fp, const Gains& g);

// CoM of self and its neighbours, summed in ascending id order (eq. 15).
CentreOfMass local_centre_of_mass(const AgentState& self, std::span<const AgentState> neighbours);

// CoM of a flock given in ascending id order (eq. 12).
CentreOfMass flock_centre_of_mass(std::span<const AgentState> agents_by_id);

// An order-independent fingerprint of the neighbour states an agent used
// (ids and the exact values of q and p), so the world can check that an
// agent used exactly the true neighbours' true states without the list.
std::uint64_t neighbour_checksum(std::span<const AgentState> neighbours);
std::uint64_t state_fingerprint(const AgentState& a);
std::uint64_t id_fingerprint(std::int32_t id);

}  // namespace flocktrack
