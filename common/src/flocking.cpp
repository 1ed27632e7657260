#include "flocktrack/common/flocking.hpp"

#include <cmath>

namespace flocktrack {

double sigma_norm_of_length(double length, double epsilon) {
  return (std::sqrt(1.0 + epsilon * length * length) - 1.0) / epsilon;
}

double sigma_norm(const Vec& z, double epsilon) {
  return (std::sqrt(1.0 + epsilon * z.squaredNorm()) - 1.0) / epsilon;
}

Vec n_ij(const Vec& qi, const Vec& qj, double epsilon) {
  const Vec diff = qj - qi;
  return diff / std::sqrt(1.0 + epsilon * diff.squaredNorm());
}

double a_ij(const Vec& qi, const Vec& qj, const FlockParams& fp) {
  return bump(sigma_norm(qj - qi, fp.epsilon) / fp.r_alpha, fp.h_alpha);
}

FlockParams FlockParams::make(double epsilon, double a, double b, double d, double r, double h_alpha,
                              double h_beta, double r_prime) {
  FlockParams fp;
  fp.epsilon = epsilon;
  fp.a = a;
  fp.b = b;
  fp.d = d;
  fp.r = r;
  fp.h_alpha = h_alpha;
  fp.h_beta = h_beta;
  fp.r_prime = r_prime;
  fp.r_alpha = sigma_norm_of_length(r, epsilon);
  fp.d_alpha = sigma_norm_of_length(d, epsilon);
  fp.d_beta = sigma_norm_of_length(r_prime, epsilon);
  fp.c = std::abs(a - b) / std::sqrt(4.0 * a * b);
  return fp;
}

std::string_view law_name(Law law) {
  switch (law) {
    case Law::NoCom: return "nocom";
    case Law::SingleCom: return "single";
    case Law::MultiCom: return "multi";
    case Law::Consensus: return "consensus";
  }
  return "unknown";
}

std::optional<Law> parse_law(std::string_view name) {
  if (name == "nocom") return Law::NoCom;
  if (name == "single") return Law::SingleCom;
  if (name == "multi") return Law::MultiCom;
  if (name == "consensus") return Law::Consensus;
  return std::nullopt;
}

}  // namespace flocktrack
