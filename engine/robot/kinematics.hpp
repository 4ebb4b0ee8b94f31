#pragma once
// Forward kinematics and point Jacobians, free functions over (model, data, q).

#include <Eigen/Core>

#include "robot/kinematics_data.hpp"
#include "robot/robot_model.hpp"

namespace frogger {

/// Computes every link pose X_WL (and the world joint axes and origins) at q (size nq).
/// Throws InputError if q has the wrong size.
void forward_kinematics(const RobotModel& model, KinematicsData& data,
                        const Eigen::Ref<const Eigen::VectorXd>& q);

/// Position p_WP of a point P fixed on `link` (p_LP in the link frame), after
/// forward_kinematics.
Eigen::Vector3d point_position(const KinematicsData& data, int link, const Eigen::Vector3d& p_LP);

/// Translational Jacobian J_WP = ∂p_WP/∂q (3 × nq, world frame) of a point P fixed on `link`,
/// valid after forward_kinematics at the same q. Floating base columns: ∂p/∂p_WB = I and
/// ∂p/∂ω = −[p_WP − p_WB]× J_l(ω). Mimic joints are independent coordinates here; the coupling
/// lives in RobotModel::coupling_A(). J_WP must be 3 × nq.
void point_jacobian(const RobotModel& model, const KinematicsData& data, int link,
                    const Eigen::Vector3d& p_LP, Eigen::Ref<Eigen::Matrix3Xd> J_WP);

}  // namespace frogger
