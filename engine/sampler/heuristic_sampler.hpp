#pragma once
// Heuristic initial guesses for grasp refinement (method.md §8, the FRoGGeR paper's App. C):
// a palm pose aligned with the object's oriented box, fingertip targets around the box, and a
// short IK solve toward them. Candidates are infeasible on purpose (no contact, collision or
// metric terms): the refinement takes them from there.
//
// Frames: W world, O object (X_WO given), P palm (axes [n d s], see palm_axes.hpp), B robot
// base. Floating hand: the base is placed exactly from the palm target, IK moves the fingers.
// Fixed base (arm): IK moves arm and fingers to the palm pose and fingertip targets.

#include <memory>
#include <random>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "object/object_model.hpp"
#include "robot/base_pose.hpp"
#include "robot/robot_model.hpp"
#include "sampler/hand_layout.hpp"
#include "sampler/palm_axes.hpp"
#include "sampler/palm_fingertip_ik.hpp"
#include "sampler/sampler_options.hpp"

namespace frogger {

/// Mutable buffers of sampling; one per thread, for one robot.
struct SamplerWorkspace {
  explicit SamplerWorkspace(const RobotModel& model) : ik(model) {}
  /// After sample(): ik.kinematics.R_ref is the returned base rotation and ik.kinematics holds
  /// the forward kinematics of the returned q.
  IkWorkspace ik;
  IkTargets targets;
};

/// One initial guess.
struct InitialGuess {
  /// q0 in canonical order. Floating base: q[0:3] = p_WB, q[3:6] = 0, i.e. the rotation vector
  /// is relative to R_ref = R(base.q_WB). A caller with its own KinematicsData makes it
  /// consistent with set_base_pose(model, data, guess.base, q) (or data.R_ref =
  /// guess.base.q_WB.toRotationMatrix()); configuration_to_q/q_to_configuration convert too.
  Eigen::VectorXd q;
  BasePose base;  ///< floating base pose X_WB; identity for a fixed base
  Eigen::Isometry3d X_WP_target = Eigen::Isometry3d::Identity();  ///< palm target
  std::vector<Eigen::Vector3d> p_W_fingertip_targets;            ///< in fingertips() order
  PalmAxes palm_axes;     ///< the box-axis choices behind X_WP_target
  int axis_attempts = 0;  ///< axis draws used (> max_axis_attempts: top-down fallback)
  IkReport ik;            ///< how close the IK came
};

class HeuristicSampler {
 public:
  /// Validates everything up front: non-null models, a finite rigid X_WO, options in range,
  /// at least two fingertips, and with a table an object that does not reach below it.
  /// Throws InputError naming the field and the reason.
  HeuristicSampler(RobotModelPtr robot, std::shared_ptr<const ObjectModel> object,
                   const Eigen::Isometry3d& X_WO, const SamplerOptions& options = {});

  /// Draws one initial guess. Deterministic for a given RNG state as long as the IK time cap
  /// (options.ik.time_limit_s) does not bind; uses only `rng` and `workspace` (thread-safe for
  /// distinct workspaces). InputError if `workspace` was built for another robot.
  InitialGuess sample(std::mt19937_64& rng, SamplerWorkspace& workspace) const;

  const RobotModel& robot() const { return *robot_; }
  const HandLayout& hand_layout() const { return layout_; }
  const SamplerOptions& options() const { return options_; }
  /// Object top above the table (m); NaN without a table.
  double object_height() const { return object_height_; }
  /// Palm origin to box surface distance in use (m).
  double palm_distance() const { return palm_distance_; }
  /// Whether only approaches from above are accepted (short object on a table).
  bool requires_top_approach() const { return requires_top_approach_; }

 private:
  bool acceptable(const Eigen::Isometry3d& X_WP) const;
  Eigen::Isometry3d place_palm(const Eigen::Matrix3d& R_WP) const;
  PalmAxes top_down_axes(const PalmAxes& drawn) const;
  void fingertip_targets(const Eigen::Isometry3d& X_WP,
                         std::vector<Eigen::Vector3d>& targets) const;

  RobotModelPtr robot_;
  std::shared_ptr<const ObjectModel> object_;
  SamplerOptions options_;
  PalmFingertipIk ik_;
  HandLayout layout_;
  Eigen::Vector3d p_W_box_center_;
  Eigen::Matrix3d R_W_box_;
  Eigen::Vector3d box_half_extents_;
  double object_height_;
  double palm_distance_;
  bool requires_top_approach_ = false;
};

}  // namespace frogger
