#pragma once
// The hand base's commanded trajectory in the shaky pickup, as an offset from its pose at rest
// (SimOptions, README "Physics check"): the lift profile plus the shake, a function of the time
// since the lift began (t < 0: the still period before it).
//
// - Direct (base_trajectory_knots = 0, the default): evaluated at every step, the lift a smooth
//   step (or linear, `linear_lift`), the shake faded in and out over shake_fade_s.
// - Knots (base_trajectory_knots = N ≥ 2, the paper's 101): the direct trajectory sampled at N
//   evenly spaced times from the start of the still period (t = −(gravity_ramp_s +
//   rest_time_s), the paper's t = 0) to the lift's end, interpolated by the cubic spline with
//   continuous second derivatives and zero velocity at both ends (as Drake's
//   PiecewisePose::MakeCubicLinearWithEndLinearVelocity does for the position), held at its end
//   value after. A shake that starts between knots then starts with a step spread over one knot
//   interval (the paper's ~4 mm in 25 ms).
//
// BaseSpeedLimiter: the commanded offset follows the trajectory at most `limit` m/s along each
// axis, the step scaled as a whole (direction kept), as the paper's differential IK with its
// end-effector velocity bounds of ±0.1 m/s. Rotation offsets are not limited (the paper's
// trajectory has none).

#include <array>
#include <vector>

#include <Eigen/Core>

#include "sim/sim_options.hpp"

namespace frogger {

/// 0 → 1 on [0, 1] with zero slope at both ends (0.5 − 0.5 cos πτ); 0 before, 1 after.
double smooth_step(double tau);

struct BaseOffset {
  Eigen::Vector3d dp = Eigen::Vector3d::Zero();      ///< translation (m), world frame
  Eigen::Vector3d dtheta = Eigen::Vector3d::Zero();  ///< rotation vector (rad) about the palm
};

class BaseTrajectory {
 public:
  /// `phases`: the shake's phases, x, y, z translation then x, y, z rotation (rad); replaced
  /// by the paper's when options.shake_phases_from_time. InputError for invalid options.
  BaseTrajectory(const SimOptions& options, const std::array<double, 6>& phases);

  /// The offset at `t` seconds after the lift began.
  BaseOffset at(double t) const;

  /// The trajectory without the knots (the direct form at t).
  BaseOffset direct(double t) const;

  /// Whether the shake is on at t (the phase name's "+shake").
  bool shake_on(double t) const;

  /// Knot times (empty in the direct form).
  const std::vector<double>& knot_times() const { return knot_t_; }

 private:
  // The direct form; `closed`: the shake also at its start and end time (knot sampling).
  BaseOffset evaluate(double t, bool closed) const;

  SimOptions o_;
  std::array<double, 6> phases_{};
  double t_first_ = 0.0, h_ = 0.0;
  std::vector<double> knot_t_;
  std::vector<Eigen::Matrix<double, 6, 1>> y_, m_;  // knot values and spline second derivatives
};

class BaseSpeedLimiter {
 public:
  /// limit ≤ 0: no limit (follows the target exactly).
  BaseSpeedLimiter(double limit_m_s, double dt);
  /// Moves toward `target` by at most limit·dt along each axis; returns the new command.
  const Eigen::Vector3d& step(const Eigen::Vector3d& target);
  const Eigen::Vector3d& command() const { return command_; }

 private:
  double max_step_ = 0.0;
  Eigen::Vector3d command_ = Eigen::Vector3d::Zero();
};

/// The arm's tracking as a second-order lag: the base's offset x follows the command c along
/// each axis as x'' = ω² (c − x) − 2 ζ ω x' (semi-implicit Euler, one step per simulator step),
/// ω = 2π frequency. A lightly damped one (ζ ≪ 1) rings after every kink of the command, as the
/// paper's arm does under its joint PD (K_p = 500 N m/rad, K_d = 0.01 or 0.001 N m s/rad: the
/// arm's own modes are barely damped). frequency ≤ 0: off (x = c).
class BaseTrackingFilter {
 public:
  BaseTrackingFilter(double frequency_hz, double damping_ratio, double dt);
  const Eigen::Vector3d& step(const Eigen::Vector3d& command);
  const Eigen::Vector3d& position() const { return x_; }

 private:
  double omega_ = 0.0, zeta_ = 0.0, dt_ = 0.0;
  Eigen::Vector3d x_ = Eigen::Vector3d::Zero(), v_ = Eigen::Vector3d::Zero();
};

}  // namespace frogger
