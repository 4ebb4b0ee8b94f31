#pragma once
// First-order dependence of the contacts on the robot configuration q, supplied by the caller
// (robot kinematics + object SDF), used to chain metric derivatives down to q.

#include <Eigen/Core>

namespace frogger {

/// For nc contacts and n generalized positions. All quantities in the object frame O.
struct ContactKinematics {
  /// 3 x 3nc; block i (columns 3i..3i+2) is dn_i/dp_i, e.g. -(I - n n^T) Hess(s) / ||grad s||.
  Eigen::Matrix3Xd dn_dp;
  /// 3nc x n; rows 3i..3i+2 are J_i = dp_i/dq, the translational Jacobian of contact point i.
  Eigen::MatrixXd J;
};

}  // namespace frogger
