#include "flocktrack/common/flock.hpp"

#include <stdexcept>
#include <string>

#include "law_terms.hpp"

namespace flocktrack {

void compute_controls(const FlockModel& model, std::span<const AgentState> agents, const NeighbourLists& neighbours,
                      const TargetState& target, std::vector<Vec>& u, std::vector<AgentState>& scratch,
                      std::span<const CentreOfMass> com_estimates) {
  const std::size_t n = agents.size();
  if (model.law == Law::Consensus && com_estimates.size() != n)
    throw std::invalid_argument("compute_controls: " + std::to_string(com_estimates.size()) +
                                " CoM estimates for " + std::to_string(n) + " agents");
  const FlockParams& fp = model.params;
  const Gains& g = model.gains;

  // f^α sums of every agent, each pair evaluated once. Agent i's sums must
  // add its neighbours in ascending id order, as control() does: visiting i
  // in ascending order, i adds its pairs with j > i to itself and j; so when
  // j's turn comes its pairs with all i < j are already in, in ascending i.
  // scratch[i].q holds Σ φ_α(‖q_j − q_i‖_σ) n_ij, scratch[i].p Σ a_ij (p_j − p_i).
  scratch.assign(n, AgentState{-1, Vec::Zero(), Vec::Zero()});
  for (std::size_t i = 0; i < n; ++i) {
    const AgentState& self = agents[i];
    for (int j : neighbours.of(static_cast<int>(i))) {
      if (static_cast<std::size_t>(j) < i) continue;  // added by j already
      const AgentState& other = agents[j];
      const detail::AlphaPair pair = detail::alpha_pair(other.q - self.q, fp);
      scratch[i].q += pair.gradient;
      scratch[i].p += pair.rho * (other.p - self.p);
      scratch[j].q += -pair.gradient;  // exactly j's own φ_α(·) n_ji
      scratch[j].p += pair.rho * (self.p - other.p);
    }
  }

  u.resize(n);
  const CentreOfMass flock_com = model.law == Law::SingleCom ? flock_centre_of_mass(agents) : CentreOfMass{};
  for (std::size_t i = 0; i < n; ++i) {
    const AgentState& self = agents[i];
    const auto list = neighbours.of(static_cast<int>(i));
    const auto neighbour = [&](std::size_t k) -> const AgentState& { return agents[list[k]]; };
    Vec ui = g.c1_alpha * scratch[i].q + g.c2_alpha * scratch[i].p;
    // Repulsion per agent in ascending neighbour order, as control() adds it
    // (not per pair like f^α: its sum must have control()'s bits).
    detail::add_repulsion(ui, self.q, fp.repulsion, list.size(), neighbour);
    detail::add_beta_terms(ui, self.q, self.p, model.obstacles, fp, g);
    CentreOfMass com = model.law == Law::Consensus ? com_estimates[i] : flock_com;
    if (model.law == Law::MultiCom) com = detail::local_com(self, list.size(), neighbour);
    detail::add_tracking_terms(ui, model.law, self, target, com, g);
    u[i] = ui;
  }
}

}  // namespace flocktrack
