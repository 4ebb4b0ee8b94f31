#include "robot/kinematics_data.hpp"

namespace frogger {

KinematicsData::KinematicsData(const RobotModel& model)
    : R_WL(model.links().size(), Eigen::Matrix3d::Identity()),
      p_WL(model.links().size(), Eigen::Vector3d::Zero()),
      axis_W(model.joints().size(), Eigen::Vector3d::UnitX()),
      origin_W(model.joints().size(), Eigen::Vector3d::Zero()) {}

Eigen::Isometry3d KinematicsData::X_WL(int link) const {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = R_WL.at(static_cast<size_t>(link));
  X.translation() = p_WL.at(static_cast<size_t>(link));
  return X;
}

}  // namespace frogger
