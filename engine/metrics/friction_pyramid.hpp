#pragma once
// Linearized Coulomb friction cone: an ns-sided pyramid inscribed in the cone of coefficient mu.

#include <Eigen/Core>

namespace frogger {

/// Immutable friction pyramid. Edge k (k = 0..ns-1) is the unit primitive force, in the contact
/// frame C (z = inward normal),
///     f_k = (mu cos(2 pi k / ns), mu sin(2 pi k / ns), 1) / sqrt(1 + mu^2).
class FrictionPyramid {
 public:
  /// Throws InputError naming `mu` unless 0 < mu < inf, naming `num_sides` unless ns >= 3.
  FrictionPyramid(double mu, int num_sides);

  double mu() const { return mu_; }
  int num_sides() const { return static_cast<int>(edges_C_.cols()); }

  /// 3 x ns matrix whose column k is the unit edge force f_k, expressed in the contact frame.
  const Eigen::Matrix3Xd& edges_C() const { return edges_C_; }

 private:
  double mu_;
  Eigen::Matrix3Xd edges_C_;
};

}  // namespace frogger
