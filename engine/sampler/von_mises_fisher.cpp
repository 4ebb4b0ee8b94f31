#include "sampler/von_mises_fisher.hpp"

#include <algorithm>
#include <cmath>

#include "common/error.hpp"
#include "sampler/random_draws.hpp"

namespace frogger {

Eigen::Vector3d sample_von_mises_fisher(const Eigen::Vector3d& mean, double kappa,
                                        std::mt19937_64& rng) {
  const double norm = mean.norm();
  require(mean.allFinite() && norm > 1e-12,
          "sample_von_mises_fisher: mean direction must be finite and non-zero");
  require(std::isfinite(kappa) && kappa >= 0.0,
          "sample_von_mises_fisher: kappa must be finite and >= 0, got " + std::to_string(kappa));
  const Eigen::Vector3d mu = mean / norm;
  const double u = uniform01(rng);
  double w;
  if (kappa < 1e-8) {
    w = 2.0 * u - 1.0;  // the κ → 0 limit: uniform cosine, i.e. uniform on the sphere
  } else {
    // Inverse CDF of p(w) ∝ exp(κ w) on [−1, 1]: F(w) = (e^{κw} − e^{−κ}) / (e^{κ} − e^{−κ}),
    // so F(w) = 1 − u gives w = 1 + log(1 − u (1 − e^{−2κ})) / κ. With log1p/expm1 it stays
    // accurate for large κ (e^{−2κ} underflows harmlessly) and for u near 0 (w near 1).
    w = 1.0 + std::log1p(u * std::expm1(-2.0 * kappa)) / kappa;
    w = std::clamp(w, -1.0, 1.0);
  }
  const Eigen::Vector3d tangent = uniform_orthogonal_direction(mu, rng);
  const Eigen::Vector3d x = w * mu + std::sqrt(std::max(0.0, 1.0 - w * w)) * tangent;
  return x.normalized();
}

double von_mises_fisher_mean_cosine(double kappa) {
  require(std::isfinite(kappa) && kappa >= 0.0,
          "von_mises_fisher_mean_cosine: kappa must be finite and >= 0");
  if (kappa < 1e-4) return kappa / 3.0;  // series of coth κ − 1/κ
  return 1.0 / std::tanh(kappa) - 1.0 / kappa;
}

}  // namespace frogger
