#pragma once
// Chain rule from a scalar metric's gradient with respect to G (or W) down to the contact
// positions, normals and the configuration q. Cheaper than forming dW/dq: one 6x3 inner product
// per contact coordinate, then a single J^T product.

#include <Eigen/Core>

#include "metrics/contact_kinematics.hpp"
#include "metrics/friction_pyramid.hpp"
#include "metrics/grasp_map.hpp"

namespace frogger {

/// Gradient of a scalar h, all in the object frame O.
struct ContactGradient {
  Eigen::Matrix3Xd dh_dp;  ///< 3 x nc, column i = dh/dp_i (normal held fixed)
  Eigen::Matrix3Xd dh_dn;  ///< 3 x nc, column i = dh/dn_i (position held fixed)
  Eigen::VectorXd
      dh_dq;  ///< n, sum_i (dh/dp_i + dn_i/dp_i^T dh/dn_i)^T J_i; empty without kinematics
  Eigen::VectorXd total_dh_dp;  ///< 3nc scratch: surface-total dh/dp_i stacked
};

/// From dh/dG (6 x 3nc). `kinematics` may be null (then dh_dq is left empty).
/// Needs `grasp` computed with derivatives. Throws InputError on size mismatch.
void chain_grasp_map_gradient(const GraspMapData& grasp, const Eigen::Ref<const Matrix6X>& dh_dG,
                              const ContactKinematics* kinematics, ContactGradient& out);

/// From dh/dW (6 x nc*ns), using W_i = G_i F so that dh/dG_i = dh/dW_i F^T. `dh_dG_scratch` is
/// resized to 6 x 3nc (pass the same buffer each call to avoid allocation).
void chain_wrench_gradient(const FrictionPyramid& pyramid, const GraspMapData& grasp,
                           const Eigen::Ref<const Matrix6X>& dh_dW,
                           const ContactKinematics* kinematics, Matrix6X& dh_dG_scratch,
                           ContactGradient& out);

}  // namespace frogger
