#include "sim/base_trajectory.hpp"

#include <algorithm>
#include <cmath>

#include "common/error.hpp"

namespace frogger {
namespace {

constexpr double kPi = 3.14159265358979323846;
// Knot times are sums of rounded steps: a knot meant to fall on the shake's start or end
// counts as on it within this (s).
constexpr double kKnotTimeTolerance = 1e-9;

using Vector6d = Eigen::Matrix<double, 6, 1>;

Vector6d stacked(const BaseOffset& b) {
  Vector6d v;
  v << b.dp, b.dtheta;
  return v;
}

}  // namespace

double smooth_step(double tau) {
  if (tau <= 0.0) return 0.0;
  if (tau >= 1.0) return 1.0;
  return 0.5 - 0.5 * std::cos(kPi * tau);
}

BaseTrajectory::BaseTrajectory(const SimOptions& options, const std::array<double, 6>& phases)
    : o_(options), phases_(phases) {
  validate_sim_options(o_);
  const double t_still = o_.gravity_ramp_s + o_.rest_time_s;  // the paper's t = 0 is −t_still
  if (o_.shake_phases_from_time) {
    // The paper's shake: x = A sin(ω_x t), y = A cos(ω_y t), z = A cos(ω_z t), t from the start
    // of the still period; ours is A sin(ω (t_lift − shake_start) + φ).
    const double t0 = t_still + o_.shake_start_s;
    for (size_t k = 0; k < 3; ++k) {
      const double w = 2.0 * kPi * o_.shake_frequencies_hz[k];
      phases_[k] = w * t0 + (k == 0 ? 0.0 : 0.5 * kPi);
      phases_[k + 3] = phases_[k];
    }
  }
  const int n = o_.base_trajectory_knots;
  if (n < 2) return;
  t_first_ = -t_still;
  h_ = (o_.lift_time_s + t_still) / (n - 1);
  knot_t_.resize(static_cast<size_t>(n));
  y_.resize(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    const double t = i == n - 1 ? o_.lift_time_s : t_first_ + i * h_;
    knot_t_[static_cast<size_t>(i)] = t;
    // A knot on the shake's start or end takes the shake (as the paper's t >= t_lift + 0.25).
    const BaseOffset b = evaluate(t, true);
    y_[static_cast<size_t>(i)] = stacked(b);
  }
  // Clamped cubic spline (zero end velocities): the second derivatives M_i solve the
  // tridiagonal system (Thomas algorithm; diagonally dominant, so stable):
  //   2 M_0 + M_1 = 6 (y_1 − y_0) / h²,
  //   M_{i−1} + 4 M_i + M_{i+1} = 6 (y_{i+1} − 2 y_i + y_{i−1}) / h²,
  //   M_{n−2} + 2 M_{n−1} = −6 (y_{n−1} − y_{n−2}) / h².
  std::vector<double> diag(static_cast<size_t>(n)), upper(static_cast<size_t>(n), 1.0);
  std::vector<Vector6d> rhs(static_cast<size_t>(n));
  const double s = 6.0 / (h_ * h_);
  for (int i = 0; i < n; ++i) {
    const auto u = static_cast<size_t>(i);
    if (i == 0) {
      diag[u] = 2.0;
      rhs[u] = s * (y_[1] - y_[0]);
    } else if (i == n - 1) {
      diag[u] = 2.0;
      rhs[u] = -s * (y_[u] - y_[u - 1]);
    } else {
      diag[u] = 4.0;
      rhs[u] = s * (y_[u + 1] - 2.0 * y_[u] + y_[u - 1]);
    }
  }
  // Forward sweep (sub-diagonal entries are all 1), then back substitution.
  for (size_t i = 1; i < static_cast<size_t>(n); ++i) {
    const double w = 1.0 / diag[i - 1];
    diag[i] -= w * upper[i - 1];
    rhs[i] -= w * rhs[i - 1];
  }
  m_.resize(static_cast<size_t>(n));
  m_[static_cast<size_t>(n - 1)] = rhs[static_cast<size_t>(n - 1)] / diag[static_cast<size_t>(n - 1)];
  for (int i = n - 2; i >= 0; --i) {
    const auto u = static_cast<size_t>(i);
    m_[u] = (rhs[u] - upper[u] * m_[u + 1]) / diag[u];
  }
}

bool BaseTrajectory::shake_on(double t) const {
  return o_.shake_time_s > 0.0 && t >= o_.shake_start_s && t < o_.shake_start_s + o_.shake_time_s;
}

BaseOffset BaseTrajectory::direct(double t) const { return evaluate(t, false); }

BaseOffset BaseTrajectory::evaluate(double t, bool closed) const {
  BaseOffset b;
  const double tau = t / o_.lift_time_s;
  const double profile = o_.linear_lift ? std::clamp(tau, 0.0, 1.0) : smooth_step(tau);
  b.dp.z() = o_.lift_height_m * profile;
  const double shake_end = o_.shake_start_s + o_.shake_time_s;
  const bool on = closed ? o_.shake_time_s > 0.0 && t >= o_.shake_start_s - kKnotTimeTolerance &&
                               t <= shake_end + kKnotTimeTolerance
                         : shake_on(t);
  if (!on) return b;
  const double ts = t - o_.shake_start_s;
  const double fade =
      o_.shake_fade_s > 0.0 ? smooth_step(ts / o_.shake_fade_s) * smooth_step((shake_end - t) / o_.shake_fade_s) : 1.0;
  for (size_t k = 0; k < 3; ++k) {
    const double w = 2.0 * kPi * o_.shake_frequencies_hz[k];
    const auto e = static_cast<Eigen::Index>(k);
    b.dp[e] += fade * o_.shake_translation_m * std::sin(w * ts + phases_[k]);
    b.dtheta[e] = fade * o_.shake_rotation_rad * std::sin(w * ts + phases_[k + 3]);
  }
  return b;
}

BaseOffset BaseTrajectory::at(double t) const {
  if (knot_t_.empty()) return direct(t);
  const size_t n = knot_t_.size();
  Vector6d v;
  if (t <= knot_t_.front()) {
    v = y_.front();
  } else if (t >= knot_t_.back()) {
    v = y_.back();
  } else {
    const auto i = std::min(static_cast<size_t>((t - t_first_) / h_), n - 2);
    const double a = (knot_t_[i + 1] - t) / h_, b = 1.0 - a;
    v = a * y_[i] + b * y_[i + 1] + ((a * a * a - a) * m_[i] + (b * b * b - b) * m_[i + 1]) * (h_ * h_ / 6.0);
  }
  BaseOffset out;
  out.dp = v.head<3>();
  out.dtheta = v.tail<3>();
  return out;
}

BaseSpeedLimiter::BaseSpeedLimiter(double limit_m_s, double dt) : max_step_(limit_m_s > 0.0 ? limit_m_s * dt : 0.0) {
  require(std::isfinite(limit_m_s) && std::isfinite(dt) && dt > 0.0,
          "BaseSpeedLimiter: the limit and the time step must be finite, the step > 0");
}

const Eigen::Vector3d& BaseSpeedLimiter::step(const Eigen::Vector3d& target) {
  const Eigen::Vector3d delta = target - command_;
  const double ratio = max_step_ > 0.0 ? delta.cwiseAbs().maxCoeff() / max_step_ : 0.0;
  if (ratio > 1.0) {
    command_ += delta / ratio;
  } else {
    command_ = target;  // within one step's reach (or no limit): exactly on it
  }
  return command_;
}

BaseTrackingFilter::BaseTrackingFilter(double frequency_hz, double damping_ratio, double dt)
    : omega_(frequency_hz > 0.0 ? 2.0 * kPi * frequency_hz : 0.0), zeta_(damping_ratio), dt_(dt) {
  require(std::isfinite(frequency_hz) && std::isfinite(damping_ratio) && damping_ratio >= 0.0 && std::isfinite(dt) &&
              dt > 0.0,
          "BaseTrackingFilter: the frequency, damping ratio (>= 0) and time step (> 0) must be finite");
}

const Eigen::Vector3d& BaseTrackingFilter::step(const Eigen::Vector3d& command) {
  if (omega_ <= 0.0) {
    x_ = command;
    return x_;
  }
  const Eigen::Vector3d a = omega_ * omega_ * (command - x_) - 2.0 * zeta_ * omega_ * v_;
  v_ += dt_ * a;
  x_ += dt_ * v_;
  return x_;
}

}  // namespace frogger
