#include "robot/base_pose.hpp"

#include <cmath>
#include <string>

#include "common/error.hpp"
#include "robot/so3.hpp"

namespace frogger {
namespace {

void require_q_size(const RobotModel& model, Eigen::Index size, const char* where) {
  require(size == model.nq(), std::string(where) + ": q has size " + std::to_string(size) +
                                  ", robot '" + model.name() + "' has nq = " +
                                  std::to_string(model.nq()));
}

}  // namespace

void set_base_pose(const RobotModel& model, KinematicsData& data, const BasePose& base,
                   Eigen::Ref<Eigen::VectorXd> q) {
  require(model.has_floating_base(),
          "set_base_pose: robot '" + model.name() + "' has a fixed base");
  require_q_size(model, q.size(), "set_base_pose");
  const double norm = base.q_WB.norm();
  require(base.p_WB.allFinite() && std::isfinite(norm) && norm > 1e-12,
          "set_base_pose: base pose must be finite with a non-zero quaternion");
  data.R_ref = base.q_WB.normalized().toRotationMatrix();
  q.head<3>() = base.p_WB;
  q.segment<3>(3).setZero();
}

BasePose base_pose(const RobotModel& model, const KinematicsData& data,
                   const Eigen::Ref<const Eigen::VectorXd>& q) {
  require_q_size(model, q.size(), "base_pose");
  BasePose base;
  if (!model.has_floating_base()) return base;
  base.p_WB = q.head<3>();
  const Eigen::Matrix3d R_WB = so3_exp(q.segment<3>(3)) * data.R_ref;
  base.q_WB = Eigen::Quaterniond(R_WB).normalized();
  return base;
}

void rebase_reference(const RobotModel& model, KinematicsData& data, Eigen::Ref<Eigen::VectorXd> q) {
  require_q_size(model, q.size(), "rebase_reference");
  if (!model.has_floating_base()) return;
  // Re-orthonormalize through a quaternion so repeated rebasing does not drift.
  const Eigen::Matrix3d R_WB = so3_exp(q.segment<3>(3)) * data.R_ref;
  data.R_ref = Eigen::Quaterniond(R_WB).normalized().toRotationMatrix();
  q.segment<3>(3).setZero();
}

Eigen::VectorXd configuration_to_q(const RobotModel& model, KinematicsData& data,
                                   const Configuration& configuration) {
  const int base_dofs = model.num_base_coordinates();
  const Eigen::Index expected = model.nq() - base_dofs;
  require(configuration.joint_positions.size() == expected,
          "configuration_to_q: joint_positions has size " +
              std::to_string(configuration.joint_positions.size()) + ", robot '" + model.name() +
              "' has " + std::to_string(expected) + " joint coordinates");
  Eigen::VectorXd q = Eigen::VectorXd::Zero(model.nq());
  if (model.has_floating_base()) set_base_pose(model, data, configuration.base, q);
  q.tail(expected) = configuration.joint_positions;
  return q;
}

Configuration q_to_configuration(const RobotModel& model, const KinematicsData& data,
                                 const Eigen::Ref<const Eigen::VectorXd>& q) {
  Configuration configuration;
  configuration.base = base_pose(model, data, q);
  configuration.joint_positions = q.tail(model.nq() - model.num_base_coordinates());
  return configuration;
}

Eigen::VectorXd absolute_q(const RobotModel& model, const Eigen::VectorXd& q, const Eigen::Matrix3d& R_ref) {
  Eigen::VectorXd out = q;
  if (!model.has_floating_base() || q.size() < 6) return out;
  const Eigen::Vector3d omega = q.segment<3>(3);
  const double angle = omega.norm();
  const Eigen::Matrix3d R_chart =
      angle > 0.0 ? Eigen::AngleAxisd(angle, omega / angle).toRotationMatrix()
                  : Eigen::Matrix3d::Identity();
  const Eigen::AngleAxisd R_WB(R_chart * R_ref);
  out.segment<3>(3) = R_WB.angle() * R_WB.axis();
  return out;
}

Configuration configuration_from_absolute_q(const RobotModel& model, const Eigen::Ref<const Eigen::VectorXd>& q) {
  require_q_size(model, q.size(), "configuration_from_absolute_q");
  const int nb = model.num_base_coordinates();
  Configuration configuration;
  if (model.has_floating_base()) {
    configuration.base.p_WB = q.head<3>();
    const Eigen::Vector3d omega = q.segment<3>(3);
    const double angle = omega.norm();
    configuration.base.q_WB =
        angle > 0.0 ? Eigen::Quaterniond(Eigen::AngleAxisd(angle, omega / angle)) : Eigen::Quaterniond::Identity();
  }
  configuration.joint_positions = q.tail(model.nq() - nb);
  return configuration;
}

}  // namespace frogger
