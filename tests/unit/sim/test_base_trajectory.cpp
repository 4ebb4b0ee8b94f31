// The shaky pickup's base trajectory (engine/sim/base_trajectory.hpp): the knots' cubic spline
// against an independent dense solve of the same interpolation conditions, the paper's shake
// phases against the paper's own formula, the speed limit's per-axis bound and direction, the
// tracking lag's step response against the analytic one, and the options' validation.
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "common/error.hpp"
#include "sim/base_trajectory.hpp"
#include "sim/sim_options.hpp"

namespace frogger {
namespace {

constexpr double kPi = 3.14159265358979323846;

// The paper's trajectory settings: 101 knots, linear lift, its phases, no fade.
SimOptions paper_trajectory() {
  SimOptions o;
  o.base_trajectory_knots = 101;
  o.linear_lift = true;
  o.shake_phases_from_time = true;
  o.shake_fade_s = 0.0;
  return o;
}

// Oracle: the piecewise cubic through (t_i, y_i) with C1 and C2 continuity at the interior
// knots and zero slope at both ends, from the dense 4(n−1) × 4(n−1) system of its
// coefficients (local form c0 + c1 s + c2 s² + c3 s³, s = t − t_i), solved by LU.
double dense_spline(const std::vector<double>& t, const std::vector<double>& y, double at) {
  const int n = static_cast<int>(t.size()), m = 4 * (n - 1);
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(m, m);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(m);
  int row = 0;
  for (int i = 0; i + 1 < n; ++i) {
    const double h = t[static_cast<size_t>(i + 1)] - t[static_cast<size_t>(i)];
    const int c = 4 * i;
    A(row, c) = 1.0, b[row++] = y[static_cast<size_t>(i)];  // value at the left knot
    A(row, c) = 1.0, A(row, c + 1) = h, A(row, c + 2) = h * h, A(row, c + 3) = h * h * h;
    b[row++] = y[static_cast<size_t>(i + 1)];  // value at the right knot
    if (i + 2 < n) {
      // slope and curvature continuous into the next piece
      A(row, c + 1) = 1.0, A(row, c + 2) = 2.0 * h, A(row, c + 3) = 3.0 * h * h, A(row, c + 5) = -1.0, ++row;
      A(row, c + 2) = 2.0, A(row, c + 3) = 6.0 * h, A(row, c + 6) = -2.0, ++row;
    }
  }
  A(row, 1) = 1.0, ++row;  // zero slope at the start
  const double h_last = t.back() - t[static_cast<size_t>(n - 2)];
  const int c_last = 4 * (n - 2);
  A(row, c_last + 1) = 1.0, A(row, c_last + 2) = 2.0 * h_last, A(row, c_last + 3) = 3.0 * h_last * h_last, ++row;
  EXPECT_EQ(row, m);
  const Eigen::VectorXd coefficients = A.partialPivLu().solve(b);
  int i = 0;
  while (i + 2 < n && at > t[static_cast<size_t>(i + 1)]) ++i;
  const double s = at - t[static_cast<size_t>(i)];
  const int c = 4 * i;
  return coefficients[c] + s * (coefficients[c + 1] + s * (coefficients[c + 2] + s * coefficients[c + 3]));
}

TEST(BaseTrajectory, DirectFormIsTheDefaultProtocol) {
  const SimOptions o;  // defaults: smooth lift, faded shake, no knots
  const std::array<double, 6> phases{0.1, 0.2, 0.3, 0.4, 0.5, 0.6};
  const BaseTrajectory trajectory(o, phases);
  EXPECT_TRUE(trajectory.knot_times().empty());
  EXPECT_EQ(trajectory.at(-0.1).dp, Eigen::Vector3d::Zero());
  // Before the shake: the smooth step alone.
  EXPECT_NEAR(trajectory.at(0.1).dp.z(), o.lift_height_m * (0.5 - 0.5 * std::cos(kPi * 0.1 / o.lift_time_s)), 1e-15);
  EXPECT_EQ(trajectory.at(0.1).dp.x(), 0.0);
  EXPECT_FALSE(trajectory.shake_on(o.shake_start_s - 1e-6));
  EXPECT_TRUE(trajectory.shake_on(o.shake_start_s));
  EXPECT_FALSE(trajectory.shake_on(o.shake_start_s + o.shake_time_s));
  // Off the lift axis only the shake: A sin(ω (t − t_s) + φ), faded in over shake_fade_s.
  const double t = o.shake_start_s + 0.5;
  const double w = 2.0 * kPi * o.shake_frequencies_hz[0];
  EXPECT_NEAR(trajectory.at(t).dp.x(), o.shake_translation_m * std::sin(w * 0.5 + phases[0]), 1e-15);
  EXPECT_EQ(trajectory.at(o.lift_time_s + 0.3).dp, Eigen::Vector3d(0.0, 0.0, o.lift_height_m));
}

TEST(BaseTrajectory, KnotSplineMatchesADenseSolve) {
  SimOptions o = paper_trajectory();
  o.base_trajectory_knots = 13;  // coarse: the spline's own shape is visible between knots
  const BaseTrajectory trajectory(o, {});
  const std::vector<double>& t = trajectory.knot_times();
  ASSERT_EQ(t.size(), 13u);
  EXPECT_DOUBLE_EQ(t.front(), -(o.gravity_ramp_s + o.rest_time_s));
  EXPECT_DOUBLE_EQ(t.back(), o.lift_time_s);
  for (int axis = 0; axis < 3; ++axis) {
    SCOPED_TRACE(axis);
    std::vector<double> y;
    for (double tk : t) y.push_back(trajectory.at(tk).dp[axis]);
    for (double s = t.front(); s <= t.back(); s += 0.0137) {
      EXPECT_NEAR(trajectory.at(s).dp[axis], dense_spline(t, y, s), 1e-12) << "t = " << s;
    }
  }
  // Knot values: the direct trajectory there (lift linear; the shake's formula) and held after.
  const double t_mid = t[8];
  ASSERT_TRUE(trajectory.shake_on(t_mid));
  EXPECT_NEAR(trajectory.at(t_mid).dp.z(), trajectory.direct(t_mid).dp.z(), 1e-12);
  EXPECT_EQ(trajectory.at(t.back() + 0.4).dp, trajectory.at(t.back()).dp);
  // Zero velocity at both ends (one-sided differences of a cubic: O(δ)).
  const double d = 1e-7;
  EXPECT_NEAR((trajectory.at(t.front() + d).dp - trajectory.at(t.front()).dp).norm() / d, 0.0, 1e-4);
  EXPECT_NEAR((trajectory.at(t.back()).dp - trajectory.at(t.back() - d).dp).norm() / d, 0.0, 1e-4);
}

TEST(BaseTrajectory, PaperShakeStartsWithAStepAtItsFirstKnot) {
  const SimOptions o = paper_trajectory();
  const BaseTrajectory trajectory(o, {9.0, 9.0, 9.0, 9.0, 9.0, 9.0});  // phases replaced by the paper's
  // Their code: from t = t_lift + 0.25 = 0.75 s (t = 0 at the start of the 0.5 s still period)
  // x += 0.003 sin(5 t), y += 0.003 cos(4 t), z += 0.003 cos(3 t); the lift 0.1 m/s.
  const double t_paper = 0.75, t_lift = t_paper - 0.5;
  const BaseOffset b = trajectory.at(t_lift);
  EXPECT_NEAR(b.dp.x(), 0.003 * std::sin(5.0 * t_paper), 1e-12);
  EXPECT_NEAR(b.dp.y(), 0.003 * std::cos(4.0 * t_paper), 1e-12);
  EXPECT_NEAR(b.dp.z(), 0.2 * t_lift / 2.0 + 0.003 * std::cos(3.0 * t_paper), 1e-12);
  // The previous knot (25 ms earlier) has no shake: a ~4 mm step between them.
  const BaseOffset before = trajectory.at(t_lift - 0.025);
  EXPECT_NEAR(before.dp.x(), 0.0, 1e-12);
  const double step = (b.dp - before.dp - Eigen::Vector3d(0.0, 0.0, 0.2 * 0.025 / 2.0)).norm();
  EXPECT_NEAR(step, 3.9e-3, 0.1e-3);
  // The seed's phases are ignored: the same trajectory from other phases.
  const BaseTrajectory other(o, {0.0, 1.0, 2.0, 3.0, 4.0, 5.0});
  EXPECT_EQ(other.at(1.234).dp, trajectory.at(1.234).dp);
}

TEST(BaseSpeedLimiter, BoundsEachAxisAndKeepsTheDirection) {
  const double v = 0.1, dt = 0.002;
  BaseSpeedLimiter limiter(v, dt);
  const Eigen::Vector3d target(0.0041, -0.001, 0.002);
  Eigen::Vector3d previous = limiter.command();
  int steps = 0;
  while ((limiter.command() - target).norm() > 0.0 && steps < 1000) {
    const Eigen::Vector3d command = limiter.step(target);
    const Eigen::Vector3d delta = command - previous;
    EXPECT_LE(delta.cwiseAbs().maxCoeff(), v * dt * (1.0 + 1e-12));
    EXPECT_NEAR(delta.normalized().dot((target - previous).normalized()), 1.0, 1e-12);  // straight at it
    previous = command;
    ++steps;
  }
  EXPECT_EQ(steps, 21);  // the largest axis sets the pace: 4.1 mm at 0.2 mm per step
  EXPECT_EQ(limiter.command(), target);
  BaseSpeedLimiter off(0.0, dt);
  EXPECT_EQ(off.step(target), target);
}

TEST(BaseTrackingFilter, RingsAsASecondOrderLag) {
  // Step response of x'' = ω² (c − x) − 2ζω x': first overshoot exp(−πζ/√(1−ζ²)) at the half
  // damped period π/(ω√(1−ζ²)) (the analytic solution; the step's Euler error is O(ω dt)).
  const double f = 10.0, zeta = 0.1, dt = 1e-5;
  BaseTrackingFilter filter(f, zeta, dt);
  const Eigen::Vector3d command(0.0, 0.004, -0.002);
  double peak = 0.0, t_peak = 0.0;
  for (int k = 1; k * dt < 0.2; ++k) {
    const double y = filter.step(command).y();
    if (y > peak) peak = y, t_peak = k * dt;
  }
  const double omega = 2.0 * kPi * f, damped = std::sqrt(1.0 - zeta * zeta);
  EXPECT_NEAR(peak / 0.004, 1.0 + std::exp(-kPi * zeta / damped), 1e-3);
  EXPECT_NEAR(t_peak, kPi / (omega * damped), 1e-4);
  EXPECT_NEAR(filter.position().z() / -0.002, filter.position().y() / 0.004, 1e-9);  // each axis the same lag
  EXPECT_EQ(filter.position().x(), 0.0);
  BaseTrackingFilter off(0.0, zeta, dt);
  EXPECT_EQ(off.step(command), command);
}

TEST(BaseTrajectory, OptionsAreValidated) {
  const auto rejects = [](SimOptions o, const std::string& field) {
    try {
      validate_sim_options(o);
      ADD_FAILURE() << "accepted bad " << field;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("SimOptions." + field), std::string::npos) << e.what();
    }
  };
  SimOptions o;
  o.base_trajectory_knots = 1;
  rejects(o, "base_trajectory_knots");
  o.base_trajectory_knots = -3;
  rejects(o, "base_trajectory_knots");
  o = SimOptions{};
  o.base_speed_limit_m_s = -0.1;
  rejects(o, "base_speed_limit_m_s");
  o.base_speed_limit_m_s = std::nan("");
  rejects(o, "base_speed_limit_m_s");
  o = SimOptions{};
  o.paper_start = true;
  o.pickup_controller = PickupController::kServoSqueeze;
  rejects(o, "paper_start");
  o = SimOptions{};
  o.base_tracking_frequency_hz = 100.0;  // ω dt = 1.26 at 2 ms: not resolved
  rejects(o, "base_tracking_frequency_hz");
  o.base_tracking_frequency_hz = 10.0;
  o.base_tracking_damping_ratio = -0.1;
  rejects(o, "base_tracking_damping_ratio");
  EXPECT_NO_THROW(validate_sim_options(paper_trajectory()));
  EXPECT_THROW(BaseSpeedLimiter(0.1, 0.0), InputError);
}

}  // namespace
}  // namespace frogger
