// The terms of the three laws, written once and shared by control() (one
// agent, as every agent process computes it) and compute_controls() (the
// whole flock in the engine, each α-pair evaluated once). Both must produce
// the same bits, so each term is one inline function used by both.
// Private to flocktrack::common.
#pragma once

#include <cmath>
#include <span>

#include "flocktrack/common/beta_agent.hpp"
#include "flocktrack/common/control_law.hpp"
#include "flocktrack/common/flocking.hpp"
#include "flocktrack/common/repulsion.hpp"

namespace flocktrack::detail {

// One α-pair seen from i, for diff = q_j − q_i. One sqrt gives both
// z = ||q_j − q_i||_σ and n_ij, and ρ_h(z / r_α) is both φ_α's bump and a_ij.
// Seen from j the pair has the same rho and exactly −gradient: diff and
// hence n_ij only change sign, which IEEE arithmetic preserves exactly.
struct AlphaPair {
  double rho;       // a_ij
  Vec gradient;     // φ_α(z) n_ij
};

inline AlphaPair alpha_pair(const Vec& diff, const FlockParams& fp) {
  const double s = std::sqrt(1.0 + fp.epsilon * diff.squaredNorm());
  const double z = (s - 1.0) / fp.epsilon;
  const double rho = bump(z / fp.r_alpha, fp.h_alpha);
  return {rho, (rho * phi(z - fp.d_alpha, fp)) * (diff / s)};
}

// u += Σ_j f_ij, the opt-in repulsion (repulsion.hpp), over the `count`
// α-neighbours in ascending id order (neighbour(k) is the k-th). Only
// α-neighbours: the scenario keeps D <= d < r. Off, it adds nothing at all,
// so the paper's runs keep their bits.
template <class NeighbourAt>
void add_repulsion(Vec& u, const Vec& qi, const Repulsion& rep, std::size_t count, NeighbourAt neighbour) {
  if (!rep.enabled()) return;
  Vec sum = Vec::Zero();
  for (std::size_t k = 0; k < count; ++k) sum += repulsion_term(neighbour(k).q - qi, rep);
  u += sum;
}

// u += f^β, eq. (5): one β-agent per obstacle within r'.
inline void add_beta_terms(Vec& u, const Vec& qi, const Vec& pi, std::span<const Obstacle> obstacles,
                           const FlockParams& fp, const Gains& g) {
  for (const Obstacle& obstacle : obstacles) {
    // Cheap, conservative pre-test: ||q̂ − q|| = |‖q − y‖ − R|, so an agent
    // farther than R + r' + 1 from the centre is out of range; the 1 m of
    // slack dwarfs the rounding of the exact test below.
    const double far = obstacle.radius + fp.r_prime + 1.0;
    if ((qi - obstacle.centre).squaredNorm() > far * far) continue;
    const BetaAgent beta = project_onto_obstacle(qi, pi, obstacle);
    const Vec diff = beta.q - qi;
    if (diff.squaredNorm() > fp.r_prime * fp.r_prime) continue;
    const double s = std::sqrt(1.0 + fp.epsilon * diff.squaredNorm());
    const double z = (s - 1.0) / fp.epsilon;
    u += (g.c1_beta * phi_beta(z, fp)) * (diff / s);
    u += (g.c2_beta * bump(z / fp.d_beta, fp.h_beta)) * (beta.p - pi);
  }
}

// u += the tracking feedback of the law: −c1_mt(q_i − q_mt) − c2_mt(p_i − p_mt),
// plus for Single-CoM −c1_sc(q̄ − q_mt) − c2_sc(p̄ − p_mt) (eq. 13, `com` the
// flock's CoM) and for Multi-CoM −c1_mc(q̄_i − q_mt) − c2_mc(p̄_i − p_mt)
// (eq. 14, `com` the local CoM of eq. 15).
inline void add_tracking_terms(Vec& u, Law law, const AgentState& self, const TargetState& mt, const CentreOfMass& com,
                               const Gains& g) {
  u += -g.c1_mt * (self.q - mt.q) - g.c2_mt * (self.p - mt.p);
  switch (law) {
    case Law::NoCom:
      break;
    case Law::SingleCom:
      u += -g.c1_sc * (com.q - mt.q) - g.c2_sc * (com.p - mt.p);
      break;
    case Law::Consensus:  // eq. (13) with the agent's estimate as `com`
      u += -g.c1_sc * (com.q - mt.q) - g.c2_sc * (com.p - mt.p);
      break;
    case Law::MultiCom:
      u += -g.c1_mc * (com.q - mt.q) - g.c2_mc * (com.p - mt.p);
      break;
  }
}

// Eq. (15): the CoM of self and its `count` neighbours, summed in ascending
// id order (self inserted at its place). neighbour(k) is the k-th neighbour.
template <class NeighbourAt>
CentreOfMass local_com(const AgentState& self, std::size_t count, NeighbourAt neighbour) {
  CentreOfMass sum;
  bool self_added = false;
  for (std::size_t k = 0; k < count; ++k) {
    const AgentState& nb = neighbour(k);
    if (!self_added && nb.id > self.id) {
      sum.q += self.q;
      sum.p += self.p;
      self_added = true;
    }
    sum.q += nb.q;
    sum.p += nb.p;
  }
  if (!self_added) {
    sum.q += self.q;
    sum.p += self.p;
  }
  const double n = static_cast<double>(count + 1);
  return {sum.q / n, sum.p / n};
}

}  // namespace flocktrack::detail
