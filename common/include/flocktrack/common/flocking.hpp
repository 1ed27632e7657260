// The scalar and vector functions of Olfati-Saber's flocking algorithm as
// the paper writes them (Sec. II). Pure, inline-friendly, no state.
#pragma once

#include "flocktrack/common/params.hpp"
#include "flocktrack/common/vec.hpp"

namespace flocktrack {

// ||z||_σ = (sqrt(1 + ε||z||²) − 1) / ε
double sigma_norm(const Vec& z, double epsilon);
// σ-norm of a scalar distance (the same map applied to ||z||)
double sigma_norm_of_length(double length, double epsilon);
// σ1(z) = z / sqrt(1 + z²)
double sigma1(double z);
// ρ_h(z): 1 on [0, h), cosine fall-off on [h, 1), 0 elsewhere
double bump(double z, double h);
// φ(z) = ½[(a + b)σ1(z + c) + (a − b)]
double phi(double z, const FlockParams& fp);
// φ_α(z) = ρ_h(z / r_α) φ(z − d_α)
double phi_alpha(double z, const FlockParams& fp);
// φ_β(z) = ρ_h(z / d_β)(σ1(z − d_β) − 1)
double phi_beta(double z, const FlockParams& fp);
// n_ij = (q_j − q_i) / sqrt(1 + ε||q_j − q_i||²)
Vec n_ij(const Vec& qi, const Vec& qj, double epsilon);
// a_ij = ρ_h(||q_j − q_i||_σ / r_α) (j ≠ i)
double a_ij(const Vec& qi, const Vec& qj, const FlockParams& fp);

// Eq. (1): j is an α-neighbour of i. The one definition every host uses.
inline bool within_range(const Vec& qi, const Vec& qj, double r) { return (qj - qi).squaredNorm() <= r * r; }

}  // namespace flocktrack
