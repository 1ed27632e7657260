#include "flocktrack/common/control_law.hpp"

#include <cmath>
#include <cstring>
#include <stdexcept>

#include "law_terms.hpp"

namespace flocktrack {

Vec flocking_terms(const ControlInput& in, const FlockParams& fp, const Gains& g) {
  const Vec& qi = in.self.q;
  const Vec& pi = in.self.p;

  // f^α, eq. (4), neighbours in ascending id order.
  Vec gradient = Vec::Zero();
  Vec consensus = Vec::Zero();
  for (const AgentState& nb : in.neighbours) {
    const detail::AlphaPair pair = detail::alpha_pair(nb.q - qi, fp);
    gradient += pair.gradient;
    consensus += pair.rho * (nb.p - pi);
  }
  Vec u = g.c1_alpha * gradient + g.c2_alpha * consensus;
  detail::add_repulsion(u, qi, fp.repulsion, in.neighbours.size(),
                        [&](std::size_t k) -> const AgentState& { return in.neighbours[k]; });
  detail::add_beta_terms(u, qi, pi, in.obstacles, fp, g);  // f^β, eq. (5)
  return u;
}

Vec control(Law law, const ControlInput& in, const FlockParams& fp, const Gains& g) {
  if (law == Law::SingleCom && in.flock_com == nullptr)
    throw std::invalid_argument("Single-CoM control needs the flock's CoM");
  if (law == Law::Consensus && in.com_estimate == nullptr)
    throw std::invalid_argument("consensus control needs the agent's CoM estimate");
  Vec u = flocking_terms(in, fp, g);
  const CentreOfMass com = law == Law::SingleCom   ? *in.flock_com
                           : law == Law::Consensus ? *in.com_estimate
                           : law == Law::MultiCom  ? local_centre_of_mass(in.self, in.neighbours)
                                                   : CentreOfMass{};
  detail::add_tracking_terms(u, law, in.self, in.target, com, g);
  return u;
}

CentreOfMass local_centre_of_mass(const AgentState& self, std::span<const AgentState> neighbours) {
  return detail::local_com(self, neighbours.size(), [&](std::size_t k) -> const AgentState& { return neighbours[k]; });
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

namespace {
std::uint64_t splitmix64(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}
std::uint64_t bits_of(double x) {
  std::uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}
}  // namespace

std::uint64_t id_fingerprint(std::int32_t id) {
  // splitmix64 finaliser: well spread, so a sum of fingerprints identifies a set.
  return splitmix64(static_cast<std::uint64_t>(static_cast<std::uint32_t>(id)));
}

std::uint64_t state_fingerprint(const AgentState& a) {
  // Chained over the id and the exact bits of q and p: a state 1 ulp off
  // has another fingerprint.
  std::uint64_t h = id_fingerprint(a.id);
  for (int d = 0; d < 3; ++d) h = splitmix64(h ^ bits_of(a.q[d]));
  for (int d = 0; d < 3; ++d) h = splitmix64(h ^ bits_of(a.p[d]));
  return h;
}

std::uint64_t neighbour_checksum(std::span<const AgentState> neighbours) {
  std::uint64_t sum = 0;
  for (const AgentState& nb : neighbours) sum += state_fingerprint(nb);
  return sum;
}

}  // namespace flocktrack
