#include "flocktrack/common/control_law.hpp"

#include <cmath>
#include <stdexcept>

#include "flocktrack/common/beta_agent.hpp"
#include "flocktrack/common/flocking.hpp"

namespace flocktrack {

Vec flocking_terms(const ControlInput& in, const FlockParams& fp, const Gains& g) {
  const Vec& qi = in.self.q;
  const Vec& pi = in.self.p;

  // f^α, eq. (4). One sqrt gives both ||q_j − q_i||_σ and n_ij, and
  // ρ_h(z / r_α) is both φ_α's bump and a_ij.
  Vec gradient = Vec::Zero();
  Vec consensus = Vec::Zero();
  for (const AgentState& nb : in.neighbours) {
    const Vec diff = nb.q - qi;
    const double s = std::sqrt(1.0 + fp.epsilon * diff.squaredNorm());
    const double z = (s - 1.0) / fp.epsilon;
    const double rho = bump(z / fp.r_alpha, fp.h_alpha);
    gradient += (rho * phi(z - fp.d_alpha, fp)) * (diff / s);
    consensus += rho * (nb.p - pi);
  }
  Vec u = g.c1_alpha * gradient + g.c2_alpha * consensus;

  // f^β, eq. (5): one β-agent per obstacle within r'.
  for (const Obstacle& obstacle : in.obstacles) {
    const BetaAgent beta = project_onto_obstacle(qi, pi, obstacle);
    const Vec diff = beta.q - qi;
    if (diff.squaredNorm() > fp.r_prime * fp.r_prime) continue;
    const double s = std::sqrt(1.0 + fp.epsilon * diff.squaredNorm());
    const double z = (s - 1.0) / fp.epsilon;
    u += (g.c1_beta * phi_beta(z, fp)) * (diff / s);
    u += (g.c2_beta * bump(z / fp.d_beta, fp.h_beta)) * (beta.p - pi);
  }
  return u;
}

Vec control(Law law, const ControlInput& in, const FlockParams& fp, const Gains& g) {
  const TargetState& mt = in.target;
  Vec u = flocking_terms(in, fp, g);
  u += -g.c1_mt * (in.self.q - mt.q) - g.c2_mt * (in.self.p - mt.p);
  switch (law) {
    case Law::NoCom:
      break;
    case Law::SingleCom: {
      if (in.flock_com == nullptr) throw std::invalid_argument("Single-CoM control needs the flock's CoM");
      u += -g.c1_sc * (in.flock_com->q - mt.q) - g.c2_sc * (in.flock_com->p - mt.p);
      break;
    }
    case Law::MultiCom: {
      const CentreOfMass local = local_centre_of_mass(in.self, in.neighbours);
      u += -g.c1_mc * (local.q - mt.q) - g.c2_mc * (local.p - mt.p);
      break;
    }
  }
  return u;
}

CentreOfMass local_centre_of_mass(const AgentState& self, std::span<const AgentState> neighbours) {
  CentreOfMass sum;
  bool self_added = false;
  for (const AgentState& nb : neighbours) {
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
  const double count = static_cast<double>(neighbours.size() + 1);
  return {sum.q / count, sum.p / count};
}

CentreOfMass flock_centre_of_mass(std::span<const AgentState> agents_by_id) {
  CentreOfMass sum;
  for (const AgentState& a : agents_by_id) {
    sum.q += a.q;
    sum.p += a.p;
  }
  const double count = static_cast<double>(agents_by_id.size());
  return {sum.q / count, sum.p / count};
}

std::uint64_t id_fingerprint(std::int32_t id) {
  // splitmix64 finaliser: well spread, so a sum of fingerprints identifies a set.
  std::uint64_t z = static_cast<std::uint64_t>(static_cast<std::uint32_t>(id)) + 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

std::uint64_t neighbour_checksum(std::span<const AgentState> neighbours) {
  std::uint64_t sum = 0;
  for (const AgentState& nb : neighbours) sum += id_fingerprint(nb.id);
  return sum;
}

}  // namespace flocktrack
