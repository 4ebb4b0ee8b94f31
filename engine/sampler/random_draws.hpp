#pragma once
// Elementary random draws for the sampler, built directly on the raw bits of std::mt19937_64.
// The standard distributions (std::uniform_real_distribution, ...) are implementation-defined,
// so the same seed could give different grasps on another standard library; these do not.

#include <cstdint>
#include <random>

#include <Eigen/Core>

namespace frogger {

/// Uniform double in [0, 1) with 53 random bits.
inline double uniform01(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

/// +1 or -1 with equal probability.
inline double random_sign(std::mt19937_64& rng) { return (rng() >> 63) != 0 ? 1.0 : -1.0; }

/// Index i with probability weights[i] / sum(weights). Weights must be finite and non-negative
/// with a positive sum (InputError otherwise).
int sample_index_proportional(const Eigen::Ref<const Eigen::VectorXd>& weights,
                              std::mt19937_64& rng);

/// Unit vector uniformly distributed on the circle of directions orthogonal to unit `axis`.
Eigen::Vector3d uniform_orthogonal_direction(const Eigen::Vector3d& axis, std::mt19937_64& rng);

}  // namespace frogger
