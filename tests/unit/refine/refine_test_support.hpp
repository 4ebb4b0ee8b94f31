#pragma once
// Shared fixtures of the refine tests: scenes of the builtin robots around analytic objects and
// initial guesses from the heuristic sampler with the IK time cap off (so they are reproducible).

#include <memory>
#include <random>
#include <string>

#include <Eigen/Core>

#include "object/builtin_objects.hpp"
#include "object/object_model.hpp"
#include "refine/refine_scene.hpp"
#include "refine/trial_loop.hpp"
#include "robot/builtin_robots.hpp"
#include "sampler/heuristic_sampler.hpp"

namespace frogger::test {

/// Builtin robots are loaded once per process (immutable, shared).
inline RobotModelPtr robot_named(const std::string& name) {
  static const RobotModelPtr allegro = load_builtin_robot("allegro_rh");
  if (name == "allegro_rh") return allegro;
  static const RobotModelPtr barrett = load_builtin_robot("barrett_bh280");
  if (name == "barrett_bh280") return barrett;
  static const RobotModelPtr arm = load_builtin_robot("fr3_allegro_rh");
  return arm;
}

/// A scene: floating hands see the object at the world origin; with options.table the object
/// rests on z = 0 in front of the arm.
inline RefineScenePtr make_scene(const std::string& robot_name, const std::string& object_name,
                                 RefineOptions options = {}) {
  const RobotModelPtr robot = robot_named(robot_name);
  const auto object = load_builtin_object(object_name);
  const Eigen::Isometry3d X_WO =
      options.table ? table_object_pose(*object) : Eigen::Isometry3d::Identity();
  return RefineScene::create(robot, object, X_WO, options);
}

/// Sampler options whose results do not depend on machine speed.
inline SamplerOptions reproducible_sampler_options() {
  SamplerOptions options;
  options.ik.time_limit_s = std::numeric_limits<double>::infinity();
  return options;
}

}  // namespace frogger::test
