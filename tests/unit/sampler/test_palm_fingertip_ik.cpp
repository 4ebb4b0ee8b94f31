// Palm + fingertip IK: reaches targets produced by FK of a random configuration, respects
// limits and couplings; its residual Jacobian matches central differences.
#include "sampler/palm_fingertip_ik.hpp"

#include <limits>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "common/error.hpp"
#include "robot/base_pose.hpp"
#include "robot/kinematics.hpp"
#include "sampler/palm_frame.hpp"
#include "sampler/random_draws.hpp"
#include "sampler_test_robots.hpp"

namespace frogger {
namespace {

// A random configuration near the nominal one (joints ±0.4 rad around it, inside the limits,
// couplings satisfied), with a random floating-base pose.
Eigen::VectorXd random_configuration(const PalmFingertipIk& ik, KinematicsData& data,
                                     std::mt19937_64& rng) {
  const RobotModel& m = ik.robot();
  Eigen::VectorXd q = m.nominal_q();
  for (int c = m.num_base_coordinates(); c < m.nq(); ++c) q[c] += 0.8 * (uniform01(rng) - 0.5);
  ik.project_onto_limits_and_couplings(q);
  if (m.has_floating_base()) {
    BasePose base;
    base.p_WB = Eigen::Vector3d(uniform01(rng), uniform01(rng), uniform01(rng)) - Eigen::Vector3d::Constant(0.5);
    base.q_WB = Eigen::Quaterniond(uniform01(rng) - 0.5, uniform01(rng) - 0.5, uniform01(rng) - 0.5,
                                   uniform01(rng) - 0.5).normalized();
    set_base_pose(m, data, base, q);
  }
  return q;
}

IkTargets targets_at(const RobotModel& m, KinematicsData& data, const Eigen::VectorXd& q) {
  forward_kinematics(m, data, q);
  IkTargets targets;
  targets.X_WP = palm_pose_in_world(m, data);
  for (const Fingertip& tip : m.fingertips()) {
    targets.p_W_fingertips.push_back(point_position(data, tip.link, tip.p_LC));
  }
  return targets;
}

class IkOnRobot : public ::testing::TestWithParam<std::string> {};

TEST_P(IkOnRobot, ReachesTargetsFromForwardKinematicsOfRandomConfigurations) {
  FROGGER_LOAD_ROBOT(robot, GetParam());
  IkOptions options;
  options.max_iterations = 300;
  options.time_limit_s = std::numeric_limits<double>::infinity();
  options.tolerance = 1e-9;
  const PalmFingertipIk ik(robot, options);
  IkWorkspace ws(*robot);
  std::mt19937_64 rng(31);
  int converged = 0;
  constexpr int trials = 10;
  for (int trial = 0; trial < trials; ++trial) {
    const Eigen::VectorXd q_star = random_configuration(ik, ws.kinematics, rng);
    const IkTargets targets = targets_at(*robot, ws.kinematics, q_star);
    // Start from the nominal joints, with the target's base (IK never moves the base).
    Eigen::VectorXd q = robot->nominal_q();
    q.head(robot->num_base_coordinates()) = q_star.head(robot->num_base_coordinates());
    const IkReport report = ik.solve(targets, ws, q);
    EXPECT_FALSE(report.hit_time_limit);
    EXPECT_EQ(q.head(robot->num_base_coordinates()), q_star.head(robot->num_base_coordinates()));
    EXPECT_TRUE((q.array() >= robot->q_lower().array() - 1e-12).all());
    EXPECT_TRUE((q.array() <= robot->q_upper().array() + 1e-12).all());
    if (robot->coupling_A().rows() > 0) {
      EXPECT_LT((robot->coupling_A() * q + robot->coupling_b()).cwiseAbs().maxCoeff(), 1e-12);
    }
    if (report.max_fingertip_error < 1e-4 && report.palm_position_error < 1e-4 &&
        report.palm_angle_error < 1e-3) {
      ++converged;
    } else {
      ADD_FAILURE() << GetParam() << " trial " << trial << ": fingertip error "
                    << report.max_fingertip_error << " m, palm " << report.palm_position_error
                    << " m / " << report.palm_angle_error << " rad after " << report.iterations
                    << " iterations";
    }
  }
  EXPECT_EQ(converged, trials);
}

TEST_P(IkOnRobot, ResidualJacobianMatchesCentralDifferences) {
  FROGGER_LOAD_ROBOT(robot, GetParam());
  const PalmFingertipIk ik(robot, IkOptions{});
  IkWorkspace ws(*robot);
  std::mt19937_64 rng(5);
  const Eigen::VectorXd q0 = random_configuration(ik, ws.kinematics, rng);
  // Targets elsewhere so that no residual row is identically zero.
  IkTargets targets = targets_at(*robot, ws.kinematics, random_configuration(ik, ws.kinematics, rng));
  ws.kinematics.R_ref = Eigen::Matrix3d::Identity();
  Eigen::VectorXd q = q0;
  if (robot->has_floating_base()) q.segment<3>(3) = Eigen::Vector3d(0.2, -0.1, 0.3);

  ik.residual_and_jacobian(targets, ws, q);
  const Eigen::MatrixXd J = ws.J_z;
  Eigen::VectorXd z(ik.num_free_coordinates());
  for (int k = 0; k < z.size(); ++k) z[k] = q[ik.free_coordinates()[static_cast<size_t>(k)]];
  constexpr double h = 1e-6;
  for (int k = 0; k < z.size(); ++k) {
    Eigen::VectorXd z_plus = z, z_minus = z;
    z_plus[k] += h;
    z_minus[k] -= h;
    Eigen::VectorXd q_plus = q, q_minus = q;
    ik.set_joints_from_free_coordinates(z_plus, q_plus);
    ik.set_joints_from_free_coordinates(z_minus, q_minus);
    ik.residual_and_jacobian(targets, ws, q_plus);
    const Eigen::VectorXd r_plus = ws.residual;
    ik.residual_and_jacobian(targets, ws, q_minus);
    const Eigen::VectorXd r_minus = ws.residual;
    const Eigen::VectorXd fd = (r_plus - r_minus) / (2.0 * h);
    EXPECT_LT((fd - J.col(k)).cwiseAbs().maxCoeff(), 1e-7) << GetParam() << " free coordinate " << k;
  }
}

INSTANTIATE_TEST_SUITE_P(BuiltinRobots, IkOnRobot,
                         ::testing::Values("allegro_rh", "fr3_allegro_rh", "barrett_bh280"));

TEST(PalmFingertipIk, CouplingsAreEliminated) {
  FROGGER_LOAD_ROBOT(robot, "barrett_bh280");
  const PalmFingertipIk ik(robot, IkOptions{});
  EXPECT_EQ(ik.num_free_coordinates(),
            robot->nq() - robot->num_base_coordinates() - static_cast<int>(robot->couplings().size()));
  Eigen::VectorXd q = robot->nominal_q();
  q.tail(q.size() - robot->num_base_coordinates()).setConstant(5.0);  // beyond every limit
  ik.project_onto_limits_and_couplings(q);
  EXPECT_LT((robot->coupling_A() * q + robot->coupling_b()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_TRUE((q.array() <= robot->q_upper().array() + 1e-12).all());
}

TEST(PalmFingertipIk, RejectsBadInputs) {
  FROGGER_LOAD_ROBOT(robot, "allegro_rh");
  EXPECT_THROW(PalmFingertipIk(nullptr, IkOptions{}), InputError);
  IkOptions bad;
  bad.max_iterations = 0;
  EXPECT_THROW(PalmFingertipIk(robot, bad), InputError);
  bad = IkOptions{};
  bad.time_limit_s = 0.0;
  EXPECT_THROW(PalmFingertipIk(robot, bad), InputError);
  bad = IkOptions{};
  bad.fingertip_weight = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(PalmFingertipIk(robot, bad), InputError);

  const PalmFingertipIk ik(robot, IkOptions{});
  IkWorkspace ws(*robot);
  Eigen::VectorXd q = robot->nominal_q();
  IkTargets targets;
  targets.p_W_fingertips.assign(robot->fingertips().size() - 1, Eigen::Vector3d::Zero());
  EXPECT_THROW(ik.solve(targets, ws, q), InputError);  // one target short
  targets.p_W_fingertips.assign(robot->fingertips().size(), Eigen::Vector3d::Zero());
  targets.p_W_fingertips[0].x() = std::numeric_limits<double>::infinity();
  EXPECT_THROW(ik.solve(targets, ws, q), InputError);
  targets.p_W_fingertips[0].x() = 0.0;
  Eigen::VectorXd short_q = Eigen::VectorXd::Zero(robot->nq() - 1);
  EXPECT_THROW(ik.solve(targets, ws, short_q), InputError);
}

}  // namespace
}  // namespace frogger
