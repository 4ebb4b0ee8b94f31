#pragma once
// Von Mises–Fisher distribution on the unit sphere S² (density ∝ exp(κ μᵀx)), used to perturb
// the palm's spread axis around an object box axis (method.md §8, κ = 20).

#include <random>

#include <Eigen/Core>

namespace frogger {

/// Exact draw from vMF(μ, κ) on S². In 3-D, Wood's rejection step is not needed: the cosine
/// w = μᵀx has density ∝ exp(κ w) on [−1, 1], whose inverse CDF is closed-form; the direction
/// orthogonal to μ is uniform. `mean` must be finite and non-zero (normalized here), `kappa`
/// finite and ≥ 0 (κ = 0: uniform on the sphere). InputError otherwise.
Eigen::Vector3d sample_von_mises_fisher(const Eigen::Vector3d& mean, double kappa,
                                        std::mt19937_64& rng);

/// E[μᵀx] for vMF(μ, κ) on S²: the mean resultant length coth κ − 1/κ (0 at κ = 0).
double von_mises_fisher_mean_cosine(double kappa);

}  // namespace frogger
