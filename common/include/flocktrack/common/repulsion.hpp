// Opt-in short-range repulsion (scenario field `repulsion`): a barrier added to the
// α-term of every law, so that two agents cannot merge.
//
// Why: the paper's pairwise force c1_α φ_α(‖q_j − q_i‖_σ) n_ij has the bounded
// magnitude c1_α·a·‖n_ij‖, and n_ij = (q_j − q_i)/sqrt(1 + ε‖q_j − q_i‖²) → 0 as
// the agents meet, so the obstacles' squeeze (c1_β = 1500) can push a pair
// onto one point (minimum pair distance 0 on sine, Multi-CoM).
//
// The term, for s = ‖q_j − q_i‖ and x̂ = (q_j − q_i)/s:
//   f_ij = −g(s) x̂,   g(s) = c·((D/s)² − 1) for 0 < s < D,   0 for s ≥ D.
// g is continuous (g(D) = 0), decreasing, and unbounded as s → 0. It is
// −∇_{q_i} of the pair potential Ψ(s) = ∫_s^D g = c·(D²/s − 2D + s), which
// is 0 for s ≥ D and → ∞ as s → 0: a barrier.
//
// Symmetry: f_ji is the same formula with q_i − q_j = −(q_j − q_i), and IEEE
// negation is exact, so f_ji = −f_ij bit for bit. Pairwise forces that are
// equal and opposite cancel in Σ_i u_i, so the centre of mass dynamics of
// Theorem 1 (free space, No-CoM: d/dt p̄ = −c1_mt(q̄ − q_mt) − c2_mt(p̄ − p_mt))
// are unchanged, to the rounding of the sum.
//
// Bound (continuous time, one pair): let every other term of u_i and u_j
// (everything but f_ij, f_ji) be bounded in norm by A, and let the pair enter
// s < D with closing speed v0 = −ṡ ≥ 0. With x = q_j − q_i, ẍ = 2g(s)x̂ + w,
// ‖w‖ ≤ 2A, and s̈ = x̂·ẍ + (‖ẋ‖² − ṡ²)/s ≥ 2g(s) − 2A. While ṡ < 0,
//   d/dt [½ṡ² + 2Ψ(s) − 2A(D − s)] = ṡ(s̈ − 2g(s) + 2A) ≤ 0,
// so at the closest approach (ṡ = 0): Ψ(s_min) ≤ v0²/4 + A·D =: E, and since
// Ψ(s) > c(D²/s − 2D):
//   s_min > D / (2 + E/(c·D))                       (guaranteed_separation)
// Bound (discrete time, one step of the semi-implicit Euler of flock.hpp,
// p ← p + u·dt, q ← q + p·dt): with the same x, w and s = ‖x_k‖ < D,
//   x̂·x_{k+1} = s + (x̂·ẋ_k)dt + 2g(s)dt² + (x̂·w)dt²
//             ≥ s + 2cD²dt²/s² − 2c·dt² − v_c·dt − 2A·dt²,   v_c = max(0, −x̂·ẋ_k),
// and s + K/s² (K = 2cD²dt²) is smallest at s* = (2K)^⅓, where it is 1.5·s*. So
//   ‖x_{k+1}‖ ≥ 1.5·(4cD²dt²)^⅓ − 2(c + A)dt² − v_c·dt      (one_step_separation)
// whatever s_k in (0, D) was (the worst case meets it); a pair at s_k ≥ D ends ≥ D − v_c·dt − 2A·dt².
// This one holds for the integrator the engine runs, at its dt, but again
// only with A bounding the rest of each agent's control.
// Not covered, stated honestly: (1) A must bound the *other* agents'
// repulsion too, which is itself unbounded, so with three or more agents in
// one another's D neither bound is a proof; (2) the continuous-time bound
// is not the engine's (fixed dt): a pair can overshoot between two samples,
// which the one-step bound accounts for; (3) a pair that *starts* deep
// inside D is thrown apart by the barrier's stored energy Ψ(s_0), huge for
// small s_0, and the integrator's first kick 2g(s_0)·dt is larger still. What the discrete
// runs achieve is measured (README, "The collision the model allows").
#pragma once

#include <algorithm>
#include <cmath>

#include "flocktrack/common/vec.hpp"

namespace flocktrack {

struct Repulsion {
  double distance = 0.0;  // D (m): the term is zero at and beyond it
  double gain = 0.0;      // c (m/s²): g(D/2) = 3c
  // Off (the paper's model) unless both are positive; off adds nothing, so
  // the paper's runs keep their bits.
  bool enabled() const { return distance > 0.0 && gain > 0.0; }
};

// f_ij = −g(‖diff‖)·diff/‖diff‖ for diff = q_j − q_i (the force on i from j).
// Zero for ‖diff‖ ≥ D, and zero for diff = 0 (two agents on one point: no
// direction to push in; the barrier is there to keep that from happening).
inline Vec repulsion_term(const Vec& diff, const Repulsion& rep) {
  const double s2 = diff.squaredNorm();
  if (!(s2 < rep.distance * rep.distance) || s2 == 0.0) return Vec::Zero();
  const double s = std::sqrt(s2);
  const double ratio = rep.distance / s;
  return (-rep.gain * (ratio * ratio - 1.0) / s) * diff;
}

// g(s), the magnitude of repulsion_term at distance s.
inline double repulsion_magnitude(double s, const Repulsion& rep) {
  if (!(s < rep.distance) || s <= 0.0) return 0.0;
  const double ratio = rep.distance / s;
  return rep.gain * (ratio * ratio - 1.0);
}

// Ψ(s) = ∫_s^D g = c(D²/s − 2D + s) for 0 < s < D, 0 beyond.
inline double repulsion_potential(double s, const Repulsion& rep) {
  if (!(s < rep.distance)) return 0.0;
  return rep.gain * (rep.distance * rep.distance / s - 2.0 * rep.distance + s);
}

// The continuous-time lower bound above: a pair entering D at closing speed
// v0 (m/s), every other term of each agent's control bounded by A (m/s²),
// stays farther apart than D / (2 + (v0²/4 + A·D)/(c·D)).
inline double guaranteed_separation(const Repulsion& rep, double closing_speed, double other_accel_bound) {
  const double e = closing_speed * closing_speed / 4.0 + other_accel_bound * rep.distance;
  return rep.distance / (2.0 + e / (rep.gain * rep.distance));
}

// The discrete-time one-step bound above: after one step of length dt from
// any distance, a pair closing at v_c (m/s) with every other term of each
// agent's control bounded by A (m/s²) is at least this far apart (it may be
// <= 0 for a weak barrier or a coarse dt: no guarantee then).
inline double one_step_separation(const Repulsion& rep, double dt, double closing_speed, double other_accel_bound) {
  const double d = rep.distance, c = rep.gain;
  const double s_star = std::min(std::cbrt(4.0 * c * d * d * dt * dt), d);
  const double at_s_star = s_star + 2.0 * c * d * d * dt * dt / (s_star * s_star);  // s + K/s²
  return at_s_star - 2.0 * (c + other_accel_bound) * dt * dt - closing_speed * dt;
}

}  // namespace flocktrack
