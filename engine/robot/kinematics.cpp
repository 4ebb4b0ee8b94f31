#include "robot/kinematics.hpp"

#include <cmath>
#include <string>

#include "common/error.hpp"
#include "robot/so3.hpp"

namespace frogger {

void forward_kinematics(const RobotModel& model, KinematicsData& data,
                        const Eigen::Ref<const Eigen::VectorXd>& q) {
  // Plain `if` rather than require(): the message must not be built (allocated) on every call.
  if (q.size() != model.nq()) {
    throw InputError("forward_kinematics: q has size " + std::to_string(q.size()) + ", robot '" +
                     model.name() + "' has nq = " + std::to_string(model.nq()));
  }
  if (model.has_floating_base()) {
    const Eigen::Vector3d omega = q.segment<3>(3);
    data.p_WB = q.head<3>();
    data.R_WB = so3_exp(omega) * data.R_ref;
    data.base_left_jacobian = so3_left_jacobian(omega);
  } else {
    data.p_WB.setZero();
    data.R_WB.setIdentity();
    data.base_left_jacobian.setIdentity();
  }
  data.R_WL[0] = data.R_WB;
  data.p_WL[0] = data.p_WB;

  // Joints are stored depth-first, so each parent pose is final before its children read it.
  const auto& joints = model.joints();
  for (size_t j = 0; j < joints.size(); ++j) {
    const Joint& joint = joints[j];
    const auto parent = static_cast<size_t>(joint.parent_link);
    const auto child = static_cast<size_t>(joint.child_link);
    const Eigen::Matrix3d& R_WP = data.R_WL[parent];
    const Eigen::Vector3d& p_WP = data.p_WL[parent];
    Eigen::Vector3d p_PC = joint.X_PJ.translation();
    switch (joint.type) {
      case JointType::kRevolute:
      case JointType::kContinuous: {
        const double angle = q[joint.q_index];
        const double s = std::sin(angle);
        const double one_minus_c = 1.0 - std::cos(angle);
        const Eigen::Matrix3d R_PC = joint.R_PJ + s * joint.R_PJ_K + one_minus_c * joint.R_PJ_K2;
        data.R_WL[child].noalias() = R_WP * R_PC;
        break;
      }
      case JointType::kPrismatic:
        p_PC += q[joint.q_index] * joint.axis_P;
        data.R_WL[child].noalias() = R_WP * joint.R_PJ;
        break;
      case JointType::kFixed:
        data.R_WL[child].noalias() = R_WP * joint.R_PJ;
        break;
    }
    data.p_WL[child].noalias() = p_WP + R_WP * p_PC;
    // A rotation about the axis leaves the axis unchanged, so R_WP R_PJ a = R_WP axis_P.
    data.axis_W[j].noalias() = R_WP * joint.axis_P;
    data.origin_W[j] = data.p_WL[child];
  }
}

Eigen::Vector3d point_position(const KinematicsData& data, int link, const Eigen::Vector3d& p_LP) {
  const auto l = static_cast<size_t>(link);
  return data.p_WL[l] + data.R_WL[l] * p_LP;
}

void point_jacobian(const RobotModel& model, const KinematicsData& data, int link,
                    const Eigen::Vector3d& p_LP, Eigen::Ref<Eigen::Matrix3Xd> J_WP) {
  if (J_WP.cols() != model.nq()) {
    throw InputError("point_jacobian: J_WP has " + std::to_string(J_WP.cols()) +
                     " columns, robot '" + model.name() + "' has nq = " + std::to_string(model.nq()));
  }
  if (link < 0 || link >= static_cast<int>(model.links().size())) {
    throw InputError("point_jacobian: link index " + std::to_string(link) + " out of range");
  }
  const Eigen::Vector3d p_WP = point_position(data, link, p_LP);
  J_WP.setZero();
  if (model.has_floating_base()) {
    J_WP.block<3, 3>(0, 0).setIdentity();
    J_WP.block<3, 3>(0, 3).noalias() = -skew(p_WP - data.p_WB) * data.base_left_jacobian;
  }
  const auto& joints = model.joints();
  for (const int j : model.links()[static_cast<size_t>(link)].supporting_joints) {
    const Joint& joint = joints[static_cast<size_t>(j)];
    const Eigen::Vector3d& a = data.axis_W[static_cast<size_t>(j)];
    if (joint.type == JointType::kPrismatic) {
      J_WP.col(joint.q_index) = a;
    } else {
      J_WP.col(joint.q_index) = a.cross(p_WP - data.origin_W[static_cast<size_t>(j)]);
    }
  }
}

}  // namespace frogger
