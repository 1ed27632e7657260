// The scalar and vector functions of Olfati-Saber's flocking algorithm as
// the paper writes them (Sec. II). Pure, inline-friendly, no state.
#pragma once

#include <cmath>

#include "flocktrack/common/params.hpp"
#include "flocktrack/common/vec.hpp"

namespace flocktrack {

// ||z||_σ = (sqrt(1 + ε||z||²) − 1) / ε
double sigma_norm(const Vec& z, double epsilon);
// σ-norm of a scalar distance (the same map applied to ||z||)
double sigma_norm_of_length(double length, double epsilon);
// The scalar functions below are inline: they are the engine's inner loop.
// (Inlining changes no bit: no fast-math, no FMA contraction.)

// σ1(z) = z / sqrt(1 + z²)
inline double sigma1(double z) { return z / std::sqrt(1.0 + z * z); }

// ρ_h(z): 1 on [0, h), cosine fall-off on [h, 1), 0 elsewhere
inline double bump(double z, double h) {
  if (z >= 0.0 && z < h) return 1.0;
  if (z >= h && z < 1.0) return 0.5 * (1.0 + std::cos(M_PI * ((z - h) / (1.0 - h))));
  return 0.0;
}

// φ(z) = ½[(a + b)σ1(z + c) + (a − b)]
inline double phi(double z, const FlockParams& fp) {
  return 0.5 * ((fp.a + fp.b) * sigma1(z + fp.c) + (fp.a - fp.b));
}

// φ_α(z) = ρ_h(z / r_α) φ(z − d_α)
inline double phi_alpha(double z, const FlockParams& fp) {
  return bump(z / fp.r_alpha, fp.h_alpha) * phi(z - fp.d_alpha, fp);
}

// φ_β(z) = ρ_h(z / d_β)(σ1(z − d_β) − 1)
inline double phi_beta(double z, const FlockParams& fp) {
  return bump(z / fp.d_beta, fp.h_beta) * (sigma1(z - fp.d_beta) - 1.0);
}
// n_ij = (q_j − q_i) / sqrt(1 + ε||q_j − q_i||²)
Vec n_ij(const Vec& qi, const Vec& qj, double epsilon);
// a_ij = ρ_h(||q_j − q_i||_σ / r_α) (j ≠ i)
double a_ij(const Vec& qi, const Vec& qj, const FlockParams& fp);

// Eq. (1): j is an α-neighbour of i. The one definition every host uses.
inline bool within_range(const Vec& qi, const Vec& qj, double r) { return (qj - qi).squaredNorm() <= r * r; }

}  // namespace flocktrack
