#pragma once
// Conversions between frogger.v1 messages and engine/server types. Every to_* function
// validates its input and throws InputError whose message starts with the offending field's
// path (e.g. "candidates[3].q: expected 22 values, got 21"); the service maps it to
// INVALID_ARGUMENT verbatim.

#include <string>

#include <Eigen/Geometry>

#include "frogger/v1/frogger.pb.h"
#include "model_registry.hpp"
#include "refine_settings.hpp"
#include "robot/base_pose.hpp"
#include "robot/robot_model.hpp"

namespace frogger::server {

/// A pose X_AB; an unset orientation is the identity. Position finite; quaternion finite with
/// norm within 1e-3 of 1 (normalized here).
Eigen::Isometry3d to_isometry(const frogger::v1::Pose& pose, const std::string& field);
BasePose to_base_pose(const frogger::v1::Pose& pose, const std::string& field);
void fill_pose(const Eigen::Isometry3d& X_AB, frogger::v1::Pose* pose);
void fill_pose(const BasePose& base, frogger::v1::Pose* pose);

/// Validates the options and applies the documented defaults.
RefineSettings to_refine_settings(const frogger::v1::RefineOptions& options,
                                  const std::string& field);

/// A candidate for `robot`: q with exactly nq finite values (a floating base's rotation vector
/// becomes the base orientation), or named joints (each a non-fixed joint, at most once; the
/// others nominal) with a base pose (required for a floating base, forbidden for a fixed one).
Configuration to_configuration(const RobotModel& robot, const frogger::v1::Candidate& candidate,
                               const std::string& field);

RobotSource to_robot_source(const frogger::v1::RegisterRobotRequest& request);
/// Mesh bytes (non-empty, scale finite > 0) or a primitive (dimensions finite > 0).
ObjectSource to_object_source(const frogger::v1::RegisterObjectRequest& request);

void fill_robot_info(const CachedRobot& robot, frogger::v1::RobotInfo* info);
void fill_object_info(const CachedObject& object, frogger::v1::ObjectInfo* info);

}  // namespace frogger::server
