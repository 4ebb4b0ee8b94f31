#include "sampler/random_draws.hpp"

#include <cmath>
#include <numbers>

#include <Eigen/Geometry>

#include "common/error.hpp"

namespace frogger {

int sample_index_proportional(const Eigen::Ref<const Eigen::VectorXd>& weights,
                              std::mt19937_64& rng) {
  require(weights.size() > 0, "sample_index_proportional: no weights");
  double total = 0.0;
  for (const double w : weights) {
    require(std::isfinite(w) && w >= 0.0,
            "sample_index_proportional: weights must be finite and non-negative");
    total += w;
  }
  require(total > 0.0, "sample_index_proportional: weights sum to zero");
  const double u = uniform01(rng) * total;
  double cumulative = 0.0;
  int last_positive = 0;
  for (Eigen::Index i = 0; i < weights.size(); ++i) {
    if (weights[i] <= 0.0) continue;
    last_positive = static_cast<int>(i);
    cumulative += weights[i];
    if (u < cumulative) return static_cast<int>(i);
  }
  // Rounding can leave u just above the accumulated sum; the last positive weight owns it.
  return last_positive;
}

Eigen::Vector3d uniform_orthogonal_direction(const Eigen::Vector3d& axis, std::mt19937_64& rng) {
  // Any orthonormal basis (e1, e2) of the plane works: the angle is uniform.
  const Eigen::Vector3d helper =
      std::abs(axis.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d e1 = axis.cross(helper).normalized();
  const Eigen::Vector3d e2 = axis.cross(e1);
  const double angle = 2.0 * std::numbers::pi * uniform01(rng);
  return std::cos(angle) * e1 + std::sin(angle) * e2;
}

}  // namespace frogger
