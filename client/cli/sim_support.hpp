#pragma once
// What `frogger simulate`, `frogger render` and frogger-bench share for the physics check:
// the object's collision geometry from its spec, simulation of one refined grasp, JSON of
// the outcome, and the grasps saved by `frogger refine --json`.

#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "grasp_file.hpp"
#include "object/object_model.hpp"
#include "robot/robot_model.hpp"
#include "sim/grasp_simulation.hpp"

namespace frogger::cli {

/// Collision geometry of an object given by `spec` (see object_spec.hpp): a non-convex builtin
/// mesh uses its exact convex pieces, a mesh file with a collisions/ directory beside it uses
/// those (lengths × scale); everything else as object_collision_geometry() decides.
ObjectCollisionGeometry sim_object_geometry(const std::string& spec, const ObjectModel& object, double scale);

/// The scene of one grasp: the robot at q (chart R_ref; the scene holds it in the API's
/// canonical form, as the server does), the object at X_WO, the table for a fixed-base robot.
SimSceneSpec grasp_scene_spec(RobotModelPtr robot, std::shared_ptr<const ObjectModel> object,
                              ObjectCollisionGeometry geometry, const Eigen::Isometry3d& X_WO,
                              const Eigen::VectorXd& q, const Eigen::Matrix3d& R_ref, const SimOptions& options);

/// {"shaky_pickup": {success, max_translation_m, max_rotation_rad, failed_phase,
/// failure_time_s}, "gravity": {success, successes, episodes: [{direction, success,
/// max_drift_m}]}, fingertips_in_contact, squeeze_drift_m, warnings, simulated_time_s,
/// wall_time_s}.
nlohmann::json simulation_json(const GraspSimulationResult& result);

/// The options that define the protocol, for reports.
nlohmann::json sim_options_json(const SimOptions& options);

/// `--sim-option NAME=VALUE` of the benchmarks: sets one numeric or boolean SimOptions field by
/// its C++ name (the names of sim_options_json), for ablations without a flag per option. An
/// unknown name (the message lists the known ones) or a malformed value is an InputError naming
/// `flag`; the ranges are validate_sim_options' to check.
void apply_sim_option(SimOptions& options, const std::string& assignment, const std::string& flag = "--sim-option");

/// What `frogger refine --json` wrote: the robot (builtin name or hand spec path as recorded,
/// or `robot_override` when given), the object rebuilt from its spec and scale, X_WO, trials.
struct SavedResults {
  std::string robot_spec;  ///< as recorded (or the override)
  RobotModelPtr robot;
  std::string object_spec;
  double scale = 1.0;
  std::shared_ptr<const ObjectModel> object;
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  std::vector<SavedGrasp> grasps;
};

/// InputError naming the file and the field for anything missing or malformed.
SavedResults load_saved_results(const std::string& path, const std::string& robot_override = "");

}  // namespace frogger::cli
