#pragma once

#include <Eigen/Core>

namespace frogger {

/// Skew-symmetric cross-product matrix: skew(v) * x == v.cross(x).
inline Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return S;
}

}  // namespace frogger
