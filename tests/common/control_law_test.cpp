// The three laws against (a) small cases worked out by hand and (b) a plain
// O(n²) transcription of the paper's eqs. (9), (13), (14)/(15) written here
// independently of the library (own σ-norm, bump, φ, projection), on random
// states with obstacles, 2-D and 3-D.
#include "flocktrack/common/control_law.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include "flocktrack/common/flock.hpp"
#include "flocktrack/common/neighbour_grid.hpp"

namespace flocktrack {
namespace {

FlockParams reference_params() { return FlockParams::make(0.1, 5, 5, 7.5, 9, 0.2, 0.9, 10.8); }

// The reference gains (scenarios/README.md): c2 = 2·sqrt(c1).
Gains reference_gains() {
  Gains g;
  g.c1_alpha = 30, g.c2_alpha = 2 * std::sqrt(30.0);
  g.c1_beta = 1500, g.c2_beta = 2 * std::sqrt(1500.0);
  g.c1_mt = 1.1, g.c2_mt = 2 * std::sqrt(1.1);
  g.c1_sc = 10, g.c2_sc = 2 * std::sqrt(10.0);
  g.c1_mc = 1.0, g.c2_mc = 2.0;
  return g;
}

// ---------------------------------------------------------------------------
// Oracle: the paper's formulas, transcribed literally.
namespace paper {

double sigma_norm(const Vec& z, double eps) { return (std::sqrt(1 + eps * z.squaredNorm()) - 1) / eps; }
double sigma1(double z) { return z / std::sqrt(1 + z * z); }
double rho(double z, double h) {
  if (z >= 0 && z < h) return 1;
  if (z >= h && z < 1) return 0.5 * (1 + std::cos(M_PI * (z - h) / (1 - h)));
  return 0;
}
double phi(double z, double a, double b) {
  const double c = std::abs(a - b) / std::sqrt(4 * a * b);
  return 0.5 * ((a + b) * sigma1(z + c) + (a - b));
}

struct Model {
  double eps, a, b, d, r, h_a, h_b, r_prime;
  double r_alpha() const { return sigma_norm(Vec(r, 0, 0), eps); }
  double d_alpha() const { return sigma_norm(Vec(d, 0, 0), eps); }
  double d_beta() const { return sigma_norm(Vec(r_prime, 0, 0), eps); }
  double phi_alpha(double z) const { return rho(z / r_alpha(), h_a) * phi(z - d_alpha(), a, b); }
  double phi_beta(double z) const { return rho(z / d_beta(), h_b) * (sigma1(z - d_beta()) - 1); }
  Vec n(const Vec& qi, const Vec& qj) const { return (qj - qi) / std::sqrt(1 + eps * (qj - qi).squaredNorm()); }
  double a_ij(const Vec& qi, const Vec& qj) const { return rho(sigma_norm(qj - qi, eps) / r_alpha(), h_a); }
  double b_ik(const Vec& qi, const Vec& qhat) const { return rho(sigma_norm(qhat - qi, eps) / d_beta(), h_b); }
};

// u_i of eq. (9), (13) or (14), with the magnitude of its largest terms in
// `scale` (so a relative comparison is meaningful when terms cancel).
Vec u(Law law, int i, const std::vector<AgentState>& agents, const std::vector<Obstacle>& obstacles,
      const TargetState& mt, const Model& m, const Gains& g, double& scale) {
  const Vec qi = agents[i].q, pi = agents[i].p;
  Vec fa1 = Vec::Zero(), fa2 = Vec::Zero(), fb1 = Vec::Zero(), fb2 = Vec::Zero();
  Vec local_q = qi, local_p = pi;
  int count = 1;
  scale = 0;
  for (int j = 0; j < static_cast<int>(agents.size()); ++j) {
    if (j == i || (agents[j].q - qi).norm() > m.r) continue;  // N_i^α, eq. (1)
    const Vec t1 = m.phi_alpha(sigma_norm(agents[j].q - qi, m.eps)) * m.n(qi, agents[j].q);
    const Vec t2 = m.a_ij(qi, agents[j].q) * (agents[j].p - pi);
    fa1 += t1, fa2 += t2;
    scale += g.c1_alpha * t1.norm() + g.c2_alpha * t2.norm();
    local_q += agents[j].q, local_p += agents[j].p, ++count;
  }
  for (const Obstacle& o : obstacles) {
    // β-agent: q̂ = y + R(q − y)/||q − y||, p̂ = μ(p − (a·p)a)
    const Vec a = (qi - o.centre) / (qi - o.centre).norm();
    const double mu = o.radius / (qi - o.centre).norm();
    const Vec qhat = o.centre + o.radius * a;
    const Vec phat = mu * (pi - a.dot(pi) * a);
    if ((qhat - qi).norm() > m.r_prime) continue;  // N_i^β, eq. (6)
    const Vec t1 = m.phi_beta(sigma_norm(qhat - qi, m.eps)) * m.n(qi, qhat);
    const Vec t2 = m.b_ik(qi, qhat) * (phat - pi);
    fb1 += t1, fb2 += t2;
    scale += g.c1_beta * t1.norm() + g.c2_beta * t2.norm();
  }
  Vec out = g.c1_alpha * fa1 + g.c2_alpha * fa2 + g.c1_beta * fb1 + g.c2_beta * fb2 - g.c1_mt * (qi - mt.q) -
            g.c2_mt * (pi - mt.p);  // eq. (9)
  scale += g.c1_mt * (qi - mt.q).norm() + g.c2_mt * (pi - mt.p).norm();
  if (law == Law::SingleCom) {  // eq. (13) with the CoM (12)
    Vec qbar = Vec::Zero(), pbar = Vec::Zero();
    for (const AgentState& s : agents) qbar += s.q, pbar += s.p;
    qbar /= static_cast<double>(agents.size());
    pbar /= static_cast<double>(agents.size());
    out += -g.c1_sc * (qbar - mt.q) - g.c2_sc * (pbar - mt.p);
    scale += g.c1_sc * (qbar - mt.q).norm() + g.c2_sc * (pbar - mt.p).norm();
  } else if (law == Law::MultiCom) {  // eq. (14) with the local CoM (15)
    const Vec qloc = local_q / count, ploc = local_p / count;
    out += -g.c1_mc * (qloc - mt.q) - g.c2_mc * (ploc - mt.p);
    scale += g.c1_mc * (qloc - mt.q).norm() + g.c2_mc * (ploc - mt.p).norm();
  }
  return out;
}

}  // namespace paper

paper::Model oracle_model() { return {0.1, 5, 5, 7.5, 9, 0.2, 0.9, 10.8}; }

// ---------------------------------------------------------------------------
// Hand-worked cases

TEST(Control, TrackingTermOnlyByHand) {
  // One agent, no neighbours, no obstacle: q = (1,2), p = (0.5,0), q_mt = (4,6),
  // p_mt = (1,1); c1_mt = 1.1, c2_mt = 2:
  // u = −1.1·(−3,−4) − 2·(−0.5,−1) = (3.3 + 1, 4.4 + 2) = (4.3, 6.4)
  Gains g = reference_gains();
  g.c2_mt = 2.0;
  const FlockParams fp = reference_params();
  const AgentState self{0, Vec(1, 2, 0), Vec(0.5, 0, 0)};
  const TargetState mt{Vec(4, 6, 0), Vec(1, 1, 0)};
  const ControlInput in{self, {}, {}, mt, nullptr};
  const Vec u = control(Law::NoCom, in, fp, g);
  EXPECT_NEAR(u.x(), 4.3, 1e-12);
  EXPECT_NEAR(u.y(), 6.4, 1e-12);
  EXPECT_EQ(u.z(), 0.0);

  // Multi-CoM alone: the local CoM is self, so it adds −1·(−3,−4) − 2·(−0.5,−1) = (4, 6)
  const Vec um = control(Law::MultiCom, in, fp, g);
  EXPECT_NEAR(um.x(), 8.3, 1e-12);
  EXPECT_NEAR(um.y(), 12.4, 1e-12);

  // Single-CoM with q̄ = (2,2), p̄ = (0,0): adds −10·(−2,−4) − c2_sc·(−1,−1)
  const CentreOfMass com{Vec(2, 2, 0), Vec(0, 0, 0)};
  const ControlInput ins{self, {}, {}, mt, &com};
  const Vec us = control(Law::SingleCom, ins, fp, g);
  EXPECT_NEAR(us.x(), 4.3 + 20 + g.c2_sc, 1e-12);
  EXPECT_NEAR(us.y(), 6.4 + 40 + g.c2_sc, 1e-12);
}

TEST(Control, AlphaTermsOfOnePairByHand) {
  // i at (0,0) at rest, j at (3,4) with p_j = (1,0); target on i, at rest.
  // z = ||(3,4)||_σ = 8.708286933869706; ρ_0.2(z/r_α) = 0.8067238139688695;
  // φ(z − d_α) = 5·σ1(8.708286933869706 − 15.739075352467502) = −4.95018008311003;
  // n_ij = (3,4)/sqrt(3.5)
  // f^α = 30·0.8067238·(−4.9501801)·(3,4)/sqrt(3.5) + 10.954451150103322·0.8067238·(1,0)
  //     = (−183.27472573421724, −256.14925646128563)
  Gains g = reference_gains();
  g.c2_alpha = 10.954451150103322;
  const FlockParams fp = reference_params();
  const AgentState self{0, Vec(0, 0, 0), Vec(0, 0, 0)};
  const AgentState nb[] = {{1, Vec(3, 4, 0), Vec(1, 0, 0)}};
  const TargetState mt{Vec(0, 0, 0), Vec(0, 0, 0)};
  const ControlInput in{self, nb, {}, mt, nullptr};
  const Vec u = control(Law::NoCom, in, fp, g);
  EXPECT_NEAR(u.x(), -183.27472573421724, 1e-10);
  EXPECT_NEAR(u.y(), -256.14925646128563, 1e-10);
  const Vec f = flocking_terms(in, fp, g);
  EXPECT_EQ(f, u);
}

TEST(Control, SingleComWithoutFlockComThrows) {
  const AgentState self{0, Vec(1, 2, 0), Vec(0, 0, 0)};
  const TargetState mt{};
  const ControlInput in{self, {}, {}, mt, nullptr};
  EXPECT_THROW(control(Law::SingleCom, in, reference_params(), reference_gains()), std::invalid_argument);
  EXPECT_NO_THROW(control(Law::NoCom, in, reference_params(), reference_gains()));
  EXPECT_NO_THROW(control(Law::MultiCom, in, reference_params(), reference_gains()));
}

TEST(Control, ObstacleBeyondRPrimeIgnored) {
  // Obstacle surface 10.8 + 1 away: no β-agent (eq. 6), u is the tracking term only.
  const Obstacle obs[] = {{Vec(20 + 11.8, 0, 0), 20.0}};
  const AgentState self{0, Vec(0, 0, 0), Vec(1, 0, 0)};
  const TargetState mt{};
  const ControlInput with{self, {}, obs, mt, nullptr};
  const ControlInput without{self, {}, {}, mt, nullptr};
  EXPECT_EQ(control(Law::NoCom, with, reference_params(), reference_gains()),
            control(Law::NoCom, without, reference_params(), reference_gains()));
  // At 10 (within r'), it pushes away from the obstacle (−x).
  const Obstacle near[] = {{Vec(30, 0, 0), 20.0}};
  const ControlInput close{self, {}, near, mt, nullptr};
  EXPECT_LT(flocking_terms(close, reference_params(), reference_gains()).x(), 0.0);
}

TEST(CentreOfMass, LocalInsertsSelfInIdOrder) {
  // self id 5 between neighbours 2 and 7: (q2 + q5 + q7)/3
  const AgentState self{5, Vec(1, 0, 0), Vec(0, 3, 0)};
  const AgentState nb[] = {{2, Vec(0.1, 0.2, 0), Vec(1, 1, 0)}, {7, Vec(0.7, 0.3, 0), Vec(-2, 0, 0)}};
  const CentreOfMass c = local_centre_of_mass(self, nb);
  const Vec sum_q = (Vec(0.1, 0.2, 0) + Vec(1, 0, 0)) + Vec(0.7, 0.3, 0);  // ascending id order
  const Vec sum_p = (Vec(1, 1, 0) + Vec(0, 3, 0)) + Vec(-2, 0, 0);
  EXPECT_EQ(c.q, (sum_q / 3.0).eval());
  EXPECT_EQ(c.p, (sum_p / 3.0).eval());
  EXPECT_NEAR(c.q.x(), 1.8 / 3, 1e-15);
  EXPECT_NEAR(c.p.y(), 4.0 / 3, 1e-15);
  // self with no neighbours: itself
  const CentreOfMass alone = local_centre_of_mass(self, {});
  EXPECT_EQ(alone.q, self.q);
  EXPECT_EQ(alone.p, self.p);
  // self last (largest id)
  const AgentState last{9, Vec(3, 3, 0), Vec(0, 0, 0)};
  EXPECT_EQ(local_centre_of_mass(last, nb).q, (((Vec(0.1, 0.2, 0) + Vec(0.7, 0.3, 0)) + Vec(3, 3, 0)) / 3.0).eval());
}

TEST(CentreOfMass, Flock) {
  // eq. (12): ((0,0) + (2,0) + (1,3))/3 = (1, 1); p: ((1,0) + (0,1) + (2,2))/3 = (1, 1)
  const AgentState agents[] = {{0, Vec(0, 0, 0), Vec(1, 0, 0)}, {1, Vec(2, 0, 0), Vec(0, 1, 0)},
                               {2, Vec(1, 3, 0), Vec(2, 2, 0)}};
  const CentreOfMass c = flock_centre_of_mass(agents);
  EXPECT_EQ(c.q, Vec(1, 1, 0));
  EXPECT_EQ(c.p, Vec(1, 1, 0));
}

TEST(NeighbourChecksum, OrderIndependentSetFingerprint) {
  // splitmix64 finaliser of id + 0x9e3779b97f4a7c15: the first splitmix64
  // output for state 0 is the well-known 0xe220a8397b1dcdaf.
  EXPECT_EQ(id_fingerprint(0), 0xe220a8397b1dcdafULL);
  EXPECT_EQ(id_fingerprint(1), 0x910a2dec89025cc1ULL);
  const AgentState a{3, Vec::Zero(), Vec::Zero()}, b{8, Vec::Zero(), Vec::Zero()}, c{11, Vec::Zero(), Vec::Zero()};
  const AgentState abc[] = {a, b, c}, cab[] = {c, a, b}, ab[] = {a, b};
  EXPECT_EQ(neighbour_checksum(abc), neighbour_checksum(cab));
  EXPECT_EQ(neighbour_checksum(abc), state_fingerprint(a) + state_fingerprint(b) + state_fingerprint(c));
  EXPECT_NE(neighbour_checksum(abc), neighbour_checksum(ab));
  EXPECT_EQ(neighbour_checksum({}), 0u);
}

TEST(NeighbourChecksum, CoversTheValuesNotOnlyTheIds) {
  // A forged state with the right id but other values must not pass the
  // world's recall check (issue: a state 0.5 m off passed as correct).
  const AgentState a{3, Vec(1, 2, 0), Vec(0.5, 0, 0)};
  AgentState moved = a, faster = a, tiny = a;
  moved.q.x() += 0.5;
  faster.p.y() += 0.5;
  tiny.q.x() = std::nextafter(tiny.q.x(), 2.0);
  EXPECT_NE(state_fingerprint(a), state_fingerprint(moved));
  EXPECT_NE(state_fingerprint(a), state_fingerprint(faster));
  EXPECT_NE(state_fingerprint(a), state_fingerprint(tiny));
  EXPECT_EQ(state_fingerprint(a), state_fingerprint(AgentState{3, Vec(1, 2, 0), Vec(0.5, 0, 0)}));
}

// ---------------------------------------------------------------------------
// Random states against the oracle

struct RandomCase {
  std::vector<AgentState> agents;
  std::vector<Obstacle> obstacles;
  TargetState target;
};

RandomCase random_case(std::uint64_t seed, int n, int dims, double box) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> pos(0, box), vel(-3, 3), rad(2, 8);
  RandomCase c;
  for (int k = 0; k < 3; ++k) {
    Obstacle o;
    for (int d = 0; d < dims; ++d) o.centre[d] = pos(rng);
    o.radius = rad(rng);
    c.obstacles.push_back(o);
  }
  while (static_cast<int>(c.agents.size()) < n) {
    AgentState a;
    a.id = static_cast<int>(c.agents.size());
    for (int d = 0; d < dims; ++d) a.q[d] = pos(rng), a.p[d] = vel(rng);
    bool inside = false;
    for (const Obstacle& o : c.obstacles) inside |= (a.q - o.centre).norm() <= o.radius + 0.05;
    if (!inside) c.agents.push_back(a);
  }
  for (int d = 0; d < dims; ++d) c.target.q[d] = pos(rng), c.target.p[d] = vel(rng);
  return c;
}

void expect_matches_oracle(Law law, const RandomCase& c, int dims) {
  FlockModel model;
  model.law = law;
  model.params = reference_params();
  model.gains = reference_gains();
  model.obstacles = c.obstacles;
  model.dimensions = dims;

  NeighbourGrid grid;
  NeighbourLists lists;
  grid.find(c.agents, model.params.r, dims, lists);
  std::vector<Vec> u;
  std::vector<AgentState> scratch;
  compute_controls(model, c.agents, lists, c.target, u, scratch);
  ASSERT_EQ(u.size(), c.agents.size());

  int with_beta = 0, with_alpha = 0;
  for (int i = 0; i < static_cast<int>(c.agents.size()); ++i) {
    double scale = 0;
    const Vec ref = paper::u(law, i, c.agents, c.obstacles, c.target, oracle_model(), model.gains, scale);
    EXPECT_LE((u[i] - ref).norm(), 1e-9 * std::max(1.0, scale))
        << law_name(law) << " agent " << i << ": " << u[i].transpose() << " vs " << ref.transpose();
    with_alpha += lists.count(i) > 0;
    for (const Obstacle& o : c.obstacles) with_beta += (c.agents[i].q - o.centre).norm() - o.radius <= 10.8;
  }
  // the random states exercise every term
  EXPECT_GT(with_alpha, static_cast<int>(c.agents.size()) / 2);
  EXPECT_GT(with_beta, 0);
}

TEST(ControlVsPaper, RandomStates2D) {
  for (Law law : {Law::NoCom, Law::SingleCom, Law::MultiCom})
    for (std::uint64_t seed : {1u, 2u, 3u}) {
      SCOPED_TRACE(seed);
      expect_matches_oracle(law, random_case(seed, 150, 2, 60.0), 2);
    }
}

TEST(ControlVsPaper, RandomStates3D) {
  for (Law law : {Law::NoCom, Law::SingleCom, Law::MultiCom})
    for (std::uint64_t seed : {11u, 12u}) {
      SCOPED_TRACE(seed);
      expect_matches_oracle(law, random_case(seed, 200, 3, 30.0), 3);
    }
}

TEST(ControlVsPaper, DirectCallWithBruteForceNeighbours) {
  // control() itself, fed the brute-force lists, equals compute_controls' result bitwise.
  const RandomCase c = random_case(7, 80, 2, 40.0);
  const NeighbourLists lists = brute_force_neighbours(c.agents, 9.0);
  const CentreOfMass com = flock_centre_of_mass(c.agents);
  FlockModel model{Law::SingleCom, reference_params(), reference_gains(), c.obstacles, 2};
  std::vector<Vec> u;
  std::vector<AgentState> scratch;
  compute_controls(model, c.agents, lists, c.target, u, scratch);
  for (int i = 0; i < static_cast<int>(c.agents.size()); ++i) {
    std::vector<AgentState> nbs;
    for (int j : lists.of(i)) nbs.push_back(c.agents[j]);
    const ControlInput in{c.agents[i], nbs, c.obstacles, c.target, &com};
    EXPECT_EQ(control(Law::SingleCom, in, model.params, model.gains), u[i]) << i;
  }
}

}  // namespace
}  // namespace flocktrack
