// Parameters of the flocking model (paper Sec. II–III) and the three laws.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "flocktrack/common/repulsion.hpp"
#include "flocktrack/common/vec.hpp"

namespace flocktrack {

// Consensus: eq. (13) with each agent's consensus estimate of the flock's
// CoM (com_consensus.hpp) in place of the true mean; Single-CoM's gains.
enum class Law { NoCom, SingleCom, MultiCom, Consensus };

std::string_view law_name(Law law);  // "nocom", "single", "multi", "consensus"
std::optional<Law> parse_law(std::string_view name);
// For help texts and errors: "nocom, single, multi or consensus".
inline constexpr std::string_view kLawChoices = "nocom, single, multi or consensus";

// Lattice and σ-norm parameters. Derived σ-values are computed once by
// FlockParams::make so every host uses the very same doubles.
struct FlockParams {
  double epsilon = 0.1;  // σ-norm ε
  double a = 5.0;        // φ: 0 < a <= b
  double b = 5.0;
  double d = 7.5;        // desired inter-agent distance
  double r = 9.0;        // interaction range
  double h_alpha = 0.2;  // bump for φ_α and a_ij
  double h_beta = 0.9;   // bump for φ_β and b_ik
  double r_prime = 10.8; // β neighbourhood range r'
  // Opt-in short-range barrier added to the α-term (repulsion.hpp); off in
  // the paper's model. Set after make(), by the scenario's `repulsion`.
  Repulsion repulsion;

  // derived
  double r_alpha = 0.0;  // ||r||_σ
  double d_alpha = 0.0;  // ||d||_σ
  double d_beta = 0.0;   // ||r'||_σ (the paper's d_β)
  double c = 0.0;        // |a − b| / sqrt(4ab), so φ(0) = 0

  static FlockParams make(double epsilon, double a, double b, double d, double r, double h_alpha,
                          double h_beta, double r_prime);
};

// Gains c1/c2 of every term. c2 values are stored, not derived, so a
// scenario may set them freely (the reference sets c2 = 2·sqrt(c1)).
struct Gains {
  double c1_alpha = 30, c2_alpha = 0;
  double c1_beta = 1500, c2_beta = 0;
  double c1_mt = 1.1, c2_mt = 0;
  double c1_sc = 10, c2_sc = 0;
  double c1_mc = 1.0, c2_mc = 0;
};

// A circular (2-D) or spherical (3-D) obstacle.
struct Obstacle {
  Vec centre = Vec::Zero();
  double radius = 0.0;
};

}  // namespace flocktrack
