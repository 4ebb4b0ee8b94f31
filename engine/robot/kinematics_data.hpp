#pragma once
// KinematicsData: the mutable buffers of kinematics computations on one RobotModel. Sized once
// from the model; forward_kinematics and point_jacobian never allocate. One per thread.

#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "robot/robot_model.hpp"

namespace frogger {

struct KinematicsData {
  explicit KinematicsData(const RobotModel& model);

  /// Reference rotation of the floating base: R_WB = exp([ω]×) R_ref. Set it to the base
  /// orientation of the initial guess (set_base_pose) so ω stays small during a solve.
  Eigen::Matrix3d R_ref = Eigen::Matrix3d::Identity();

  // Outputs of forward_kinematics, indexed like RobotModel::links() / joints().
  std::vector<Eigen::Matrix3d> R_WL;  ///< link orientations in the world
  std::vector<Eigen::Vector3d> p_WL;  ///< link origins in the world (m)
  std::vector<Eigen::Vector3d> axis_W;    ///< joint axes in the world (unit)
  std::vector<Eigen::Vector3d> origin_W;  ///< joint origins (= child link origins) in the world
  Eigen::Vector3d p_WB = Eigen::Vector3d::Zero();      ///< base position
  Eigen::Matrix3d R_WB = Eigen::Matrix3d::Identity();  ///< base orientation
  Eigen::Matrix3d base_left_jacobian = Eigen::Matrix3d::Identity();  ///< J_l(ω)

  /// X_WL of a link, assembled from R_WL / p_WL.
  Eigen::Isometry3d X_WL(int link) const;
};

}  // namespace frogger
