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

// The sane ranges of request numbers (beyond finiteness): values outside them are refused with
// INVALID_ARGUMENT naming the field, before any engine code or time conversion sees them.
/// |p| per coordinate of every position (object pose, base pose), m.
inline constexpr double kMaxPosition = 1e3;
/// |q_i| of every configuration coordinate (candidate q, named joints), m or rad.
inline constexpr double kMaxCoordinate = 1e3;
/// Primitive dimensions (radius, lengths, sizes, semi-axes), m.
inline constexpr double kMinDimension = 1e-4;
inline constexpr double kMaxDimension = 10.0;
/// Mesh scale to metres.
inline constexpr double kMinMeshScale = 1e-6;
inline constexpr double kMaxMeshScale = 1e6;
/// d_min: below the engine's 3 cm activation distance.
inline constexpr double kMaxMinDistance = 0.029;
/// Every duration (time limits), s: one day; larger values would overflow a clock's time point.
inline constexpr double kMaxDurationSeconds = 86400.0;

/// A duration in (0, kMaxDurationSeconds] s; InputError naming `field` otherwise.
double to_duration_seconds(double value, const std::string& field);

/// A pose X_AB; an unset orientation is the identity. Position finite within ±kMaxPosition;
/// quaternion finite with norm within 1e-3 of 1 (normalized here).
Eigen::Isometry3d to_isometry(const frogger::v1::Pose& pose, const std::string& field);
BasePose to_base_pose(const frogger::v1::Pose& pose, const std::string& field);
void fill_pose(const Eigen::Isometry3d& X_AB, frogger::v1::Pose* pose);
void fill_pose(const BasePose& base, frogger::v1::Pose* pose);

/// Validates the options and applies the documented defaults.
RefineSettings to_refine_settings(const frogger::v1::RefineOptions& options,
                                  const std::string& field);

/// A candidate for `robot`: q with exactly nq values, finite within ±kMaxCoordinate (a floating base's rotation vector
/// becomes the base orientation), or named joints (each a non-fixed joint, at most once; the
/// others nominal) with a base pose (required for a floating base, forbidden for a fixed one).
Configuration to_configuration(const RobotModel& robot, const frogger::v1::Candidate& candidate,
                               const std::string& field);

RobotSource to_robot_source(const frogger::v1::RegisterRobotRequest& request);
/// Mesh bytes (non-empty, scale in [kMinMeshScale, kMaxMeshScale]) or a primitive (dimensions in
/// [kMinDimension, kMaxDimension]).
ObjectSource to_object_source(const frogger::v1::RegisterObjectRequest& request);

void fill_robot_info(const CachedRobot& robot, frogger::v1::RobotInfo* info);
void fill_object_info(const CachedObject& object, frogger::v1::ObjectInfo* info);

}  // namespace frogger::server
