#pragma once
// Inverse kinematics for the initial-guess sampler (method.md §8, step 5): drive the palm frame
// to a target pose and each fingertip contact point to a target position, nothing else (no
// collision or surface terms: the refinement fixes those).
//
// Damped least squares (Levenberg–Marquardt) over the robot's joint coordinates, never the
// floating base (a floating hand's base is placed from the palm target by the caller). Coupled
// joints (A q + b = 0 from <mimic>) are eliminated: the solver moves only leaders and
// uncoupled joints and recomputes followers, so every iterate satisfies the coupling exactly.
// Joint limits are bounds (projection plus an active set for coordinates pushed against them).

#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "robot/kinematics_data.hpp"
#include "robot/robot_model.hpp"

namespace frogger {

struct IkOptions {
  int max_iterations = 100;  ///< accepted LM steps at most of the final (full) stage
  /// Accepted steps at most of each run of a first stage that drives the palm alone
  /// (fingertip weight 0), before the final stage weights everything. 0 skips it.
  int palm_first_iterations = 100;
  /// When the palm stage ends farther than palm_restart_threshold (weighted residual norm, m)
  /// from its target, it is rerun up to this many times from random values of the joints that
  /// move the palm (an arm's joints; fingers untouched), keeping the best. Seeded with
  /// restart_seed at every solve, so a solve is a pure function of its inputs.
  int palm_restarts = 4;
  double palm_restart_threshold = 1e-3;
  unsigned long long restart_seed = 0x5eed;
  /// Wall-clock cap (s) on one solve; +∞ disables it. Only the iteration cap is deterministic:
  /// results are reproducible as long as the cap on time does not bind.
  double time_limit_s = 0.1;
  double palm_position_weight = 3.0;  ///< residual weight of the palm origin error (m)
  /// Weight of the palm axis errors R_WP·e − R*·e (unit vectors, ≈ rad for small errors): at
  /// 0.5, 1 rad of palm error costs as much as 0.5 m of fingertip error.
  double palm_axis_weight = 0.5;
  double fingertip_weight = 1.0;  ///< residual weight of each fingertip position error (m)
  /// Stop once every weighted residual component is below this (m).
  double tolerance = 1e-6;
};

/// What to reach: the palm frame P (axes [n d s], see palm_axes.hpp) and one position per
/// RobotModel::fingertips() entry, in the world frame.
struct IkTargets {
  Eigen::Isometry3d X_WP = Eigen::Isometry3d::Identity();
  std::vector<Eigen::Vector3d> p_W_fingertips;
};

struct IkReport {
  int iterations = 0;  ///< accepted LM steps, all stages and restarts
  bool hit_time_limit = false;
  double palm_position_error = 0.0;  ///< m
  double palm_angle_error = 0.0;     ///< rad, geodesic
  double max_fingertip_error = 0.0;  ///< m
};

/// Mutable buffers of one IK solve; one per thread, sized for one robot.
struct IkWorkspace {
  explicit IkWorkspace(const RobotModel& model);

  KinematicsData kinematics;  ///< its R_ref is used as given (set the base before solving)
  Eigen::Matrix3Xd J_point;
  Eigen::MatrixXd J_q, J_z;  ///< residual Jacobian w.r.t. q and w.r.t. the free coordinates
  Eigen::VectorXd residual, residual_trial;
  Eigen::VectorXd z, z_trial, step, gradient;
  Eigen::VectorXd q_trial;
  Eigen::Array<bool, Eigen::Dynamic, 1> held;  ///< free coordinates held on a limit this step
  Eigen::MatrixXd normal_matrix, damped_matrix;
  Eigen::LDLT<Eigen::MatrixXd> factorization;
};

class PalmFingertipIk {
 public:
  /// Throws InputError for a null robot, a robot without fingertips or invalid options.
  PalmFingertipIk(RobotModelPtr robot, const IkOptions& options);

  /// Improves q (size nq) in place toward `targets`, starting from q's joint coordinates
  /// (clamped into the limits, followers recomputed). Base coordinates are left unchanged.
  /// InputError for wrong sizes or non-finite targets.
  IkReport solve(const IkTargets& targets, IkWorkspace& workspace,
                 Eigen::Ref<Eigen::VectorXd> q) const;

  /// Clamps the independent joint coordinates of q into their limits and recomputes every
  /// coupled follower from its leader, so that A q + b = 0 holds.
  void project_onto_limits_and_couplings(Eigen::Ref<Eigen::VectorXd> q) const;

  /// The weighted residual r(q) the solver minimizes (½‖r‖²) into ws.residual and its
  /// Jacobian ∂r/∂z with respect to the free coordinates into ws.J_z. Rows: palm origin (3),
  /// palm normal axis (3), palm finger-direction axis (3), then 3 per fingertip. Returns ½‖r‖².
  double residual_and_jacobian(const IkTargets& targets, IkWorkspace& ws,
                               const Eigen::Ref<const Eigen::VectorXd>& q) const;

  /// Sets every joint coordinate of q from the free coordinates z (followers through their
  /// couplings); base coordinates are left unchanged.
  void set_joints_from_free_coordinates(const Eigen::VectorXd& z,
                                        Eigen::Ref<Eigen::VectorXd> q) const {
    expand(z, q);
  }

  /// q index of each free coordinate: the joint coordinates that are not mimic followers.
  const std::vector<int>& free_coordinates() const { return free_coordinates_; }
  int num_free_coordinates() const { return static_cast<int>(free_coordinates_.size()); }
  const RobotModel& robot() const { return *robot_; }
  const IkOptions& options() const { return options_; }

 private:
  void expand(const Eigen::VectorXd& z, Eigen::Ref<Eigen::VectorXd> q) const;
  double evaluate_residual(const IkTargets& targets, IkWorkspace& ws,
                           const Eigen::Ref<const Eigen::VectorXd>& q, double fingertip_weight,
                           Eigen::VectorXd& residual) const;
  void evaluate_jacobian(IkWorkspace& ws, double fingertip_weight) const;

  RobotModelPtr robot_;
  IkOptions options_;
  Eigen::Isometry3d X_LP_;
  std::vector<int> free_coordinates_;  ///< q index of each free coordinate z_k
  std::vector<int> palm_joints_;       ///< free coordinates that move the palm link
  /// For every joint coordinate c: q_c = coordinate_factor_[c] · z[coordinate_source_[c]] +
  /// coordinate_offset_[c]; source −1 for base coordinates.
  std::vector<int> coordinate_source_;
  std::vector<double> coordinate_factor_, coordinate_offset_;
  Eigen::VectorXd z_lower_, z_upper_;
};

}  // namespace frogger
