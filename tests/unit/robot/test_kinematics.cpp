// Point Jacobians against central finite differences of forward kinematics, and the base pose
// conversions.

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include <gtest/gtest.h>

#include "common/error.hpp"
#include "robot/base_pose.hpp"
#include "robot/kinematics.hpp"
#include "robot/so3.hpp"
#include "robot_test_support.hpp"

namespace frogger {
namespace {

constexpr int kConfigurationsPerRobot = 1000;

TEST(So3, ExpMatchesEigenAngleAxis) {
  // Independent oracle: Eigen's angle-axis rotation (quaternion route), over all angles up to
  // and past π, and a tiny angle where the Taylor branch is taken.
  std::mt19937 rng(5);
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> angle(0.0, 2.0 * M_PI);
  for (int trial = 0; trial < 1000; ++trial) {
    const Eigen::Vector3d axis = Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
    const double theta = trial == 0 ? 1e-9 : angle(rng);
    const Eigen::Matrix3d expected = Eigen::AngleAxisd(theta, axis).toRotationMatrix();
    EXPECT_LT((so3_exp(theta * axis) - expected).norm(), 1e-14) << "theta " << theta;
  }
}

TEST(So3, ExpRotatesCounterClockwiseAboutItsAxis) {
  // Hand-computed: a quarter turn about +z takes x to y (R, not Rᵀ, which would take x to −y);
  // a quarter turn about +x takes y to z.
  const Eigen::Matrix3d Rz = so3_exp(Eigen::Vector3d(0, 0, M_PI / 2));
  EXPECT_LT((Rz * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(), 1e-15);
  EXPECT_LT((Rz * Eigen::Vector3d::UnitY() + Eigen::Vector3d::UnitX()).norm(), 1e-15);
  const Eigen::Matrix3d Rx = so3_exp(Eigen::Vector3d(M_PI / 2, 0, 0));
  EXPECT_LT((Rx * Eigen::Vector3d::UnitY() - Eigen::Vector3d::UnitZ()).norm(), 1e-15);
  EXPECT_EQ(so3_exp(Eigen::Vector3d::Zero()), Eigen::Matrix3d::Identity());
}

TEST(TestRobots, CoverEveryBuiltinRobot) {
  // The FD and KDL tests loop over all_test_robots(): it must hold the committed robots.
  std::vector<std::string> labels;
  for (const test::RobotUnderTest& robot : test::all_test_robots()) labels.push_back(robot.label);
  for (const char* name : {"allegro_rh", "barrett_bh280", "fr3_allegro_rh"}) {
    EXPECT_NE(std::find(labels.begin(), labels.end(), name), labels.end()) << name;
  }
}

TEST(So3, LeftJacobianMatchesFiniteDifferencesOfExp) {
  // exp([ω + h e_k]×) exp([ω]×)ᵀ ≈ exp([h J_l e_k]×), so its skew part / h is column k of J_l.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::Vector3d omega(u(rng), u(rng), u(rng));
    const Eigen::Matrix3d J = so3_left_jacobian(omega);
    const double h = 1e-6;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d e = Eigen::Vector3d::Unit(k) * h;
      const Eigen::Matrix3d D =
          (so3_exp(omega + e) - so3_exp(omega - e)) / (2 * h) * so3_exp(omega).transpose();
      const Eigen::Vector3d column(D(2, 1), D(0, 2), D(1, 0));
      EXPECT_LT((column - J.col(k)).norm(), 1e-8);
    }
  }
  EXPECT_LT((so3_left_jacobian(Eigen::Vector3d(1e-9, 0, 0)) - Eigen::Matrix3d::Identity()).norm(),
            1e-8);
}

TEST(Kinematics, PointJacobiansMatchCentralFiniteDifferences) {
  std::mt19937 rng(20230611);
  std::uniform_real_distribution<double> offset(-0.05, 0.05);
  for (const test::RobotUnderTest& robot : test::all_test_robots()) {
    SCOPED_TRACE(robot.label);
    const RobotModel& model = *robot.model;
    KinematicsData data(model);
    KinematicsData probe(model);
    // Points per link: its origin, two arbitrary points, and every fingertip contact point on it.
    std::vector<std::vector<Eigen::Vector3d>> points(model.links().size());
    for (size_t l = 0; l < points.size(); ++l) {
      points[l] = {Eigen::Vector3d::Zero(), {offset(rng), offset(rng), offset(rng)},
                   {offset(rng), offset(rng), offset(rng)}};
    }
    for (const Fingertip& tip : model.fingertips()) {
      points[static_cast<size_t>(tip.link)].push_back(tip.p_LC);
    }
    std::vector<std::pair<int, Eigen::Vector3d>> all_points;
    for (size_t l = 0; l < points.size(); ++l) {
      for (const Eigen::Vector3d& p : points[l]) all_points.emplace_back(static_cast<int>(l), p);
    }
    // One column of each point's Jacobian per pair of perturbed FK evaluations.
    std::vector<Eigen::Matrix3Xd> J(all_points.size(), Eigen::Matrix3Xd(3, model.nq()));
    double worst = 0.0;
    const double h = 1e-6;
    for (int trial = 0; trial < kConfigurationsPerRobot; ++trial) {
      const Eigen::VectorXd q = test::random_configuration(model, rng);
      data.R_ref = test::random_rotation(rng);
      probe.R_ref = data.R_ref;
      forward_kinematics(model, data, q);
      for (size_t i = 0; i < all_points.size(); ++i) {
        point_jacobian(model, data, all_points[i].first, all_points[i].second, J[i]);
      }
      for (int k = 0; k < model.nq(); ++k) {
        Eigen::VectorXd q_plus = q;
        Eigen::VectorXd q_minus = q;
        q_plus[k] += h;
        q_minus[k] -= h;
        forward_kinematics(model, probe, q_plus);
        std::vector<Eigen::Vector3d> plus;
        for (const auto& [link, p_LP] : all_points) plus.push_back(point_position(probe, link, p_LP));
        forward_kinematics(model, probe, q_minus);
        for (size_t i = 0; i < all_points.size(); ++i) {
          const auto& [link, p_LP] = all_points[i];
          const Eigen::Vector3d column = (plus[i] - point_position(probe, link, p_LP)) / (2 * h);
          worst = std::max(worst, (J[i].col(k) - column).cwiseAbs().maxCoeff());
        }
      }
    }
    EXPECT_LE(worst, 1e-6) << "worst |J - J_fd| " << worst;
  }
}

TEST(Kinematics, LinkRotationsStayOrthonormal) {
  std::mt19937 rng(5);
  for (const test::RobotUnderTest& robot : test::all_test_robots()) {
    SCOPED_TRACE(robot.label);
    KinematicsData data(*robot.model);
    for (int trial = 0; trial < 100; ++trial) {
      forward_kinematics(*robot.model, data, test::random_configuration(*robot.model, rng));
      for (const Eigen::Matrix3d& R : data.R_WL) {
        EXPECT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 1e-12);
        EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
      }
    }
  }
}

TEST(Kinematics, FloatingBaseMovesEveryLinkRigidly) {
  const auto robot = test::load_test_robot("chain.urdf", "chain_floating.hand.json");
  const RobotModel& model = *robot.model;
  std::mt19937 rng(11);
  KinematicsData at_identity(model);
  KinematicsData moved(model);
  Eigen::VectorXd q = test::random_configuration(model, rng);
  q.head<6>().setZero();
  forward_kinematics(model, at_identity, q);
  const BasePose base{Eigen::Vector3d(0.3, -0.2, 0.9),
                      Eigen::Quaterniond(test::random_rotation(rng))};
  set_base_pose(model, moved, base, q);
  forward_kinematics(model, moved, q);
  const Eigen::Matrix3d R = base.q_WB.toRotationMatrix();
  for (size_t l = 0; l < model.links().size(); ++l) {
    EXPECT_LT((moved.p_WL[l] - (R * at_identity.p_WL[l] + base.p_WB)).norm(), 1e-14);
    EXPECT_LT((moved.R_WL[l] - R * at_identity.R_WL[l]).norm(), 1e-14);
  }
}

TEST(BasePose, RoundTripThroughQ) {
  const auto robot = test::load_test_robot("chain.urdf", "chain_floating.hand.json");
  const RobotModel& model = *robot.model;
  std::mt19937 rng(13);
  KinematicsData data(model);
  for (int trial = 0; trial < 100; ++trial) {
    Configuration configuration;
    configuration.base.p_WB = Eigen::Vector3d::Random();
    configuration.base.q_WB = Eigen::Quaterniond(test::random_rotation(rng));
    configuration.joint_positions = test::random_configuration(model, rng).tail(model.nq() - 6);
    Eigen::VectorXd q = configuration_to_q(model, data, configuration);
    EXPECT_EQ(q.segment<3>(3), Eigen::Vector3d::Zero());
    const Configuration back = q_to_configuration(model, data, q);
    EXPECT_LT((back.base.p_WB - configuration.base.p_WB).norm(), 1e-15);
    EXPECT_NEAR(std::abs(back.base.q_WB.dot(configuration.base.q_WB)), 1.0, 1e-14);
    EXPECT_EQ(back.joint_positions, configuration.joint_positions);

    // A non-zero ω: the reported pose is exp([ω]×) R_ref, and rebasing keeps the pose.
    q.segment<3>(3) = Eigen::Vector3d(0.3, -0.5, 0.2);
    const BasePose turned = base_pose(model, data, q);
    const Eigen::Matrix3d expected = so3_exp(q.segment<3>(3)) * data.R_ref;
    EXPECT_LT((turned.q_WB.toRotationMatrix() - expected).norm(), 1e-14);
    rebase_reference(model, data, q);
    EXPECT_EQ(q.segment<3>(3), Eigen::Vector3d::Zero());
    EXPECT_LT((data.R_ref - expected).norm(), 1e-14);
  }
}

TEST(BasePose, RejectsBadInput) {
  const auto floating = test::load_test_robot("chain.urdf", "chain_floating.hand.json");
  const auto fixed = test::load_test_robot("chain.urdf", "chain_fixed.hand.json");
  KinematicsData data(*floating.model);
  Eigen::VectorXd q = floating.model->nominal_q();
  BasePose zero;
  zero.q_WB.coeffs().setZero();
  EXPECT_THROW(set_base_pose(*floating.model, data, zero, q), InputError);
  KinematicsData fixed_data(*fixed.model);
  Eigen::VectorXd q_fixed = fixed.model->nominal_q();
  EXPECT_THROW(set_base_pose(*fixed.model, fixed_data, BasePose{}, q_fixed), InputError);
  EXPECT_THROW(forward_kinematics(*floating.model, data, Eigen::VectorXd::Zero(3)), InputError);
  Eigen::Matrix3Xd wrong(3, 2);
  forward_kinematics(*floating.model, data, q);
  EXPECT_THROW(point_jacobian(*floating.model, data, 0, Eigen::Vector3d::Zero(), wrong), InputError);
}

}  // namespace
}  // namespace frogger
