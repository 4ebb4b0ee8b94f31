#pragma once
// One URDF joint as the robot model stores it.

#include <optional>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace frogger {

/// The URDF joint types frogger accepts. `floating` and `planar` URDF joints are rejected: a
/// floating base is declared in the hand spec instead.
enum class JointType { kRevolute, kContinuous, kPrismatic, kFixed };

/// "revolute", "continuous", "prismatic" or "fixed".
const char* to_string(JointType type);

/// URDF `<mimic>`: q_follower = multiplier · q_leader + offset. Both joints keep their own
/// coordinate; RobotModel turns this into a row of the coupling constraint A q + b = 0.
struct JointMimic {
  int leader_joint = -1;  ///< index into RobotModel::joints()
  double multiplier = 1.0;
  double offset = 0.0;  ///< rad or m
};

/// A joint between a parent link P and a child link C. The joint frame J is the child link
/// frame: X_PC(q) = X_PJ · motion(q), with motion a rotation about `axis` by q (revolute,
/// continuous) or a translation q·axis (prismatic).
struct Joint {
  std::string name;
  JointType type = JointType::kFixed;
  int parent_link = -1;  ///< index into RobotModel::links()
  int child_link = -1;
  Eigen::Isometry3d X_PJ = Eigen::Isometry3d::Identity();  ///< URDF <origin>
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();         ///< unit, in J (= child frame)
  /// Position limits (rad or m). Continuous joints get ±2π (a full turn either way is all a
  /// grasp ever needs and keeps the optimizer's box finite); fixed joints 0.
  double lower = 0.0;
  double upper = 0.0;
  double velocity_limit = 0.0;  ///< URDF <limit velocity> (rad/s or m/s), 0 when absent
  int q_index = -1;             ///< coordinate in q, -1 for fixed joints
  std::optional<JointMimic> mimic;

  // Derived once at load for forward kinematics (all expressed in the parent frame P):
  // for revolute joints R_PC(q) = R_PJ + sin q · R_PJ [a]× + (1 − cos q) · R_PJ [a]×².
  Eigen::Matrix3d R_PJ = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d R_PJ_K = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d R_PJ_K2 = Eigen::Matrix3d::Zero();
  Eigen::Vector3d axis_P = Eigen::Vector3d::UnitX();  ///< R_PJ · axis

  bool is_actuated_coordinate() const { return type != JointType::kFixed; }
  bool is_rotational() const {
    return type == JointType::kRevolute || type == JointType::kContinuous;
  }
};

}  // namespace frogger
