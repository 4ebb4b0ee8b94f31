#pragma once
// The palm frame P of a hand (see palm_axes.hpp for the axis convention [n d s]).

#include <Eigen/Geometry>

#include "robot/kinematics_data.hpp"
#include "robot/robot_model.hpp"

namespace frogger {

/// X_LP: the palm frame in its link L, from the hand spec's palm origin, normal n and finger
/// direction d (R_LP = [n d n×d]).
Eigen::Isometry3d palm_pose_in_link(const PalmFrame& palm);

/// X_WP after forward_kinematics.
Eigen::Isometry3d palm_pose_in_world(const RobotModel& model, const KinematicsData& data);

}  // namespace frogger
