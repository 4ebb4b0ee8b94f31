#pragma once
// The two settings of the paper (method.md §1, §9) from a robot and an object:
//   floating hand:      the object at the world origin (X_WO = identity), no table;
//   fixed base (arm):   the object on the table plane z = 0, 0.7 m in front of the arm base
//                       (table_object_pose), with the table as an obstacle.

#include <memory>

#include <Eigen/Geometry>

#include "refine/refine_options.hpp"
#include "refine/refine_scene.hpp"
#include "sampler/heuristic_sampler.hpp"

namespace frogger::cli {

/// What a trial loop needs, shared by every thread.
struct GraspSetting {
  RefineScenePtr scene;
  std::shared_ptr<const HeuristicSampler> sampler;
  bool on_table = false;  ///< fixed-base robot: object on the table, table enabled
};

/// Object pose X_WO the setting uses for this robot (see the header comment).
Eigen::Isometry3d setting_object_pose(const RobotModel& robot, const ObjectModel& object);

/// Builds the scene (options.table forced on for a fixed base, off for a floating one) and the
/// matching heuristic sampler. InputError for bad options or an object that does not fit.
GraspSetting make_grasp_setting(RobotModelPtr robot, std::shared_ptr<const ObjectModel> object,
                                RefineOptions options);

}  // namespace frogger::cli
