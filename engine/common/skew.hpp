#pragma once
// The cross-product matrix, shared by kinematics (SO(3) helpers) and the wrench derivatives.

#include <Eigen/Core>

namespace frogger {

/// [v]×: the skew-symmetric matrix with [v]× u = v × u.
inline Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return S;
}

}  // namespace frogger
