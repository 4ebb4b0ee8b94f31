#pragma once
// The FRoGGeR authors' own Table I trials (../shared/reference/paper_trials/<object>.json): for
// each method ("frogger", "wu") 20 refined grasps q* of fr3 + Allegro (23 values: the 7 arm joints,
// then index, middle, ring, thumb — the order of our fr3_allegro_rh coordinates), raw l*
// (m·l* = nc·ns·l*), the outcome of their Drake shaky pickup (null: no grasp found in time) and
// their settings (μ, l̄, d_min, d_pen, the object pose X_WO, bounding box, mass and inertia).
//
// Used by frogger-paper-trials (our validator and pickup on their grasps) and by the fingertip
// model's regression test. The files are reference data, never part of the project.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "object/object_model.hpp"
#include "refine/refine_options.hpp"
#include "refine/refine_scene.hpp"
#include "robot/robot_model.hpp"

namespace frogger::paper {

/// One of their 20 trials of one method.
struct PaperGrasp {
  int index = 0;
  Eigen::VectorXd q;  ///< their q*; empty when the trial found no grasp (recorded as nulls)
  /// Their trial found a feasible grasp in time (pick_success is not null).
  bool converged = false;
  std::optional<bool> their_pick_success;     ///< null when not converged
  std::optional<double> their_normalized_l;  ///< nc·ns·l*, null when not converged
  std::optional<double> their_surface_violation;  ///< surf_cons_vio: their max_i |s(p_i)| (m)
};

/// One method's trials and settings.
struct PaperMethod {
  std::string method;  ///< "frogger" or "wu"
  int num_contacts = 4;
  int pyramid_sides = 4;
  double friction_coefficient = 0.5;
  std::optional<double> min_normalized_min_weight;  ///< l_cutoff (FRoGGeR only)
  double min_distance = 1e-3;                       ///< d_min
  double fingertip_penetration = 3e-3;              ///< d_pen
  double fingertip_theta = 0.0;                     ///< th_t (rad)
  bool simplified = false;
  double surface_tolerance = 5e-4;
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  Eigen::Vector3d lower_O = Eigen::Vector3d::Zero();  ///< lb_O: their mesh's bounding box (m)
  Eigen::Vector3d upper_O = Eigen::Vector3d::Zero();
  double mass = 0.0;  ///< their object mass (kg)
  /// Their object inertia (kg m², about their mesh's centre of mass, object axes). Their Drake
  /// scene gave the object body this inertia with the centre of mass at the mesh origin.
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
  std::vector<PaperGrasp> grasps;
};

struct PaperTrials {
  std::string object;  ///< e.g. "003_cracker_box"
  std::vector<PaperMethod> methods;
};

/// Reads one paper_trials JSON file. Throws InputError naming the file and the field for
/// anything missing or malformed (a q* of the wrong size, a non-rigid X_WO, ...).
PaperTrials read_paper_trials(const std::string& path, int expected_nq = 23);

/// The mesh of a YCB object as the bench uses it: <ycb_dir>/<name>/<name>_clean.obj when present
/// (the authors' bounding boxes match the _clean meshes), else <name>.obj; empty when neither.
std::string object_mesh_path(const std::string& ycb_dir, const std::string& name);

/// Their object pose, lifted when our mesh of the object reaches below the table plane there
/// (their mesh and ours differ by ~0.1 mm for the objects without a _clean mesh); `lift_m`
/// receives the lift (≥ 0).
Eigen::Isometry3d paper_object_pose(const PaperMethod& method, const ObjectModel& object, double& lift_m);

/// Refine options of their setting: method, μ, l̄, d_min, d_pen, the table; our tolerances.
RefineOptions paper_refine_options(const PaperMethod& method);

/// The scene of our validator for their grasps (robot with a fixed base on the table).
RefineScenePtr paper_scene(RobotModelPtr robot, std::shared_ptr<const ObjectModel> object,
                           const PaperMethod& method, double& lift_m);

}  // namespace frogger::paper
