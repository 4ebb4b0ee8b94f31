#pragma once
// Small SO(3) helpers for the rotation-vector parametrization of the floating base.

#include <cmath>

#include <Eigen/Core>

#include "common/skew.hpp"

namespace frogger {

/// exp([ω]×) (Rodrigues). Below θ = 1e-8 the second-order Taylor terms are exact to
/// double precision, which avoids dividing by a vanishing angle.
inline Eigen::Matrix3d so3_exp(const Eigen::Vector3d& omega) {
  const double theta_sq = omega.squaredNorm();
  const Eigen::Matrix3d K = skew(omega);
  double a, b;  // R = I + a K + b K²
  if (theta_sq < 1e-16) {
    a = 1.0 - theta_sq / 6.0;
    b = 0.5 - theta_sq / 24.0;
  } else {
    const double theta = std::sqrt(theta_sq);
    a = std::sin(theta) / theta;
    b = (1.0 - std::cos(theta)) / theta_sq;
  }
  return Eigen::Matrix3d::Identity() + a * K + b * K * K;
}

/// Left Jacobian of SO(3): exp([ω + δ]×) ≈ exp([J_l(ω) δ]×) exp([ω]×) for small δ.
/// J_l = I + (1 − cos θ)/θ² [ω]× + (θ − sin θ)/θ³ [ω]×²; singular only at θ = 2π k, k ≠ 0.
inline Eigen::Matrix3d so3_left_jacobian(const Eigen::Vector3d& omega) {
  const double theta_sq = omega.squaredNorm();
  const Eigen::Matrix3d K = skew(omega);
  double a, b;  // J_l = I + a K + b K²
  if (theta_sq < 1e-12) {
    a = 0.5 - theta_sq / 24.0;
    b = 1.0 / 6.0 - theta_sq / 120.0;
  } else {
    const double theta = std::sqrt(theta_sq);
    a = (1.0 - std::cos(theta)) / theta_sq;
    b = (theta - std::sin(theta)) / (theta_sq * theta);
  }
  return Eigen::Matrix3d::Identity() + a * K + b * K * K;
}

}  // namespace frogger
