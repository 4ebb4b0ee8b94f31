#pragma once
// What a simulated grasp scene is made of: the robot at a grasp configuration, the object at
// its pose with its collision geometry, an optional table, and the simulation options.
//
// How the robot enters MuJoCo (mjcf_writer.hpp): one body per link; the joints that move the
// palm (an arm's joints) are frozen at q — the arm is a rigid carrier, so floating hands and
// arm-mounted hands are tested the same way — and the root link sits on a free joint welded
// to a kinematic (mocap) target. Every other joint is a position servo.

#include <memory>
#include <optional>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "object/object_model.hpp"
#include "robot/robot_model.hpp"
#include "sim/object_collision.hpp"
#include "sim/sim_options.hpp"

namespace frogger {

/// The object's mass properties as a simulation is to use them, in place of its mesh's at
/// SimOptions::object_density (a replay of another simulator's object: the paper's Drake
/// scene put the centre of mass at the mesh origin).
struct ObjectInertial {
  double mass = 0.0;                                    ///< kg, > 0
  Eigen::Vector3d p_OCm = Eigen::Vector3d::Zero();      ///< centre of mass in the object frame
  Eigen::Matrix3d I_Cm = Eigen::Matrix3d::Zero();       ///< about the centre of mass, object axes
};

struct SimSceneSpec {
  RobotModelPtr robot;
  std::shared_ptr<const ObjectModel> object;
  ObjectCollisionGeometry object_geometry;
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  /// Grasp configuration q* (nq, canonical order) and its base chart (see RefineResult).
  Eigen::VectorXd q;
  Eigen::Matrix3d R_ref = Eigen::Matrix3d::Identity();
  /// The plane z = 0 supports the object (arm setting); the robot does not collide with it.
  bool table = false;
  /// Overrides the mass properties from the mesh (and SimOptions::object_density) when set.
  std::optional<ObjectInertial> object_inertial;
  SimOptions options;
  /// Size of the offscreen framebuffer a renderer may use (pixels).
  int offscreen_width = 640;
  int offscreen_height = 480;
};

/// Throws InputError naming the field unless the spec is complete and consistent.
void validate_sim_scene_spec(const SimSceneSpec& spec);

/// Non-fixed joints that move the palm link (an arm's joints), as joint indices: frozen at q.
std::vector<int> carrier_joints(const RobotModel& robot);

/// True for coordinates driven by a position servo (non-base, non-carrier joints).
std::vector<bool> servo_coordinates(const RobotModel& robot);

}  // namespace frogger
