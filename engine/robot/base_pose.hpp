#pragma once
// Conversions between a floating-base pose (position + unit quaternion) and q.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "robot/kinematics_data.hpp"
#include "robot/robot_model.hpp"

namespace frogger {

/// Pose of the base frame B (the URDF root link) in the world W.
struct BasePose {
  Eigen::Vector3d p_WB = Eigen::Vector3d::Zero();           ///< m
  Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();  ///< unit
};

/// A configuration in user terms: base pose plus the joint coordinates in canonical order
/// (size nq − num_base_coordinates). For a fixed base, `base` is the identity and ignored.
struct Configuration {
  BasePose base;
  Eigen::VectorXd joint_positions;
};

/// Makes `base` the reference: data.R_ref = R(q_WB), q[0:3] = p_WB, q[3:6] = 0. Requires a
/// floating base and a finite, non-zero quaternion (normalized here).
void set_base_pose(const RobotModel& model, KinematicsData& data, const BasePose& base,
                   Eigen::Ref<Eigen::VectorXd> q);

/// The base pose that q encodes with data.R_ref (identity for a fixed base).
BasePose base_pose(const RobotModel& model, const KinematicsData& data,
                   const Eigen::Ref<const Eigen::VectorXd>& q);

/// Folds the rotation vector into the reference (R_ref ← exp([ω]×) R_ref, ω ← 0): the same
/// pose, a fresh chart. Call between solves so that ω starts at 0.
void rebase_reference(const RobotModel& model, KinematicsData& data, Eigen::Ref<Eigen::VectorXd> q);

/// Configuration → q (sets data.R_ref to the base orientation).
Eigen::VectorXd configuration_to_q(const RobotModel& model, KinematicsData& data,
                                   const Configuration& configuration);

/// q with its base rotation vector re-expressed from the chart R_ref to the world (the API's
/// canonical form): ω_abs = log(exp([ω]×) R_ref). Joints and base position unchanged; a fixed
/// base's q is returned as it is.
Eigen::VectorXd absolute_q(const RobotModel& model, const Eigen::VectorXd& q, const Eigen::Matrix3d& R_ref);

/// The inverse of absolute_q(): the Configuration a canonical q describes (a floating base's
/// rotation vector ω gives q_WB = exp(ω)). q must have size nq (not checked beyond that).
/// Every consumer of the API's q goes through this one conversion, so that they all see the
/// same base pose to the last bit (the server, and the CLI simulating what the server would).
Configuration configuration_from_absolute_q(const RobotModel& model, const Eigen::Ref<const Eigen::VectorXd>& q);

/// q → Configuration, using data.R_ref.
Configuration q_to_configuration(const RobotModel& model, const KinematicsData& data,
                                 const Eigen::Ref<const Eigen::VectorXd>& q);

}  // namespace frogger
