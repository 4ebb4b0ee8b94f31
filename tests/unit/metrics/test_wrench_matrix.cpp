// Friction pyramid, contact frame, grasp map and wrench matrix: values and every derivative
// against central finite differences, plus bad inputs.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>
#include <random>

#include "common/error.hpp"
#include "metrics/contact_chain_rule.hpp"
#include "metrics/contact_frame.hpp"
#include "metrics/friction_pyramid.hpp"
#include "metrics/grasp_map.hpp"
#include "metrics/wrench_matrix.hpp"
#include "metrics_test_support.hpp"

namespace frogger {
namespace {

using ::testing::HasSubstr;
using testing::random_unit;

// Central differences with step 1e-6 on functions with O(1..100) second derivatives: truncation
// ~1e-10, rounding ~1e-10. 1e-7 absolute leaves margin; the analytic and FD values are O(1).
constexpr double kStep = 1e-6;
constexpr double kFdTolerance = 1e-7;

TEST(FrictionPyramid, EdgesAreUnitAndOnTheCone) {
  const FrictionPyramid pyramid(0.7, 5);
  ASSERT_EQ(pyramid.edges_C().cols(), 5);
  for (int k = 0; k < 5; ++k) {
    const Eigen::Vector3d f = pyramid.edges_C().col(k);
    EXPECT_NEAR(f.norm(), 1.0, 1e-15);
    EXPECT_NEAR(f.head<2>().norm() / f.z(), 0.7, 1e-14);  // on the cone of half-angle atan(mu)
    EXPECT_NEAR(std::atan2(f.y(), f.x()),
                std::remainder(2.0 * std::numbers::pi * k / 5, 2.0 * std::numbers::pi), 1e-14);
  }
}

TEST(FrictionPyramid, RejectsBadParameters) {
  const auto message = [](double mu, int ns) {
    try {
      FrictionPyramid pyramid(mu, ns);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(message(0.0, 4), HasSubstr("'mu'"));
  EXPECT_THAT(message(-0.5, 4), HasSubstr("'mu'"));
  EXPECT_THAT(message(std::nan(""), 4), HasSubstr("'mu'"));
  EXPECT_THAT(message(INFINITY, 4), HasSubstr("'mu'"));
  EXPECT_THAT(message(0.5, 2), HasSubstr("'num_sides'"));
  EXPECT_THAT(message(0.5, -1), HasSubstr("'num_sides'"));
}

TEST(ContactFrame, IsARotationWithNormalAsZ) {
  std::mt19937 rng(1);
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Vector3d n = random_unit(rng);
    const Eigen::Matrix3d R = contact_frame(n);
    EXPECT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 1e-14);
    EXPECT_NEAR(R.determinant(), 1.0, 1e-14);
    EXPECT_LT((R.col(2) - n).norm(), 1e-15);
  }
}

TEST(ContactFrame, FallsBackNearTheReferenceDirection) {
  for (const double sign : {1.0, -1.0}) {
    const Eigen::Vector3d along = sign * kContactFrameReference.normalized();
    EXPECT_EQ(&contact_frame_reference(along), &kContactFrameFallbackReference);
    const Eigen::Matrix3d R = contact_frame(along);
    EXPECT_TRUE(R.allFinite());
    EXPECT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 1e-14);
    // Slightly off the reference, still within the parallel cone: still the fallback.
    const Eigen::Vector3d tilted = (along + 0.05 * along.unitOrthogonal()).normalized();
    EXPECT_EQ(&contact_frame_reference(tilted), &kContactFrameFallbackReference);
  }
  EXPECT_EQ(&contact_frame_reference(Eigen::Vector3d::UnitX()), &kContactFrameReference);
}

TEST(ContactFrame, DerivativeMatchesFiniteDifferences) {
  std::mt19937 rng(2);
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::Vector3d n = random_unit(rng);
    const auto dR = contact_frame_derivative(n);
    for (int a = 0; a < 3; ++a) {
      const Eigen::Vector3d e = kStep * Eigen::Vector3d::Unit(a);
      if (&contact_frame_reference(n + e) != &contact_frame_reference(n - e)) continue;
      const Eigen::Matrix3d fd = (contact_frame(n + e) - contact_frame(n - e)) / (2 * kStep);
      EXPECT_LT((fd - dR[static_cast<size_t>(a)]).cwiseAbs().maxCoeff(), kFdTolerance)
          << "trial " << trial << " a " << a;
    }
  }
}

TEST(GraspMap, ValuesAndContactDerivatives) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 30; ++trial) {
    const int nc = 1 + trial % 5;
    auto contacts = testing::random_sphere_contacts(rng, nc, 0.05, Eigen::Vector3d(0.1, 0.0, -0.2));
    GraspMapData data;
    compute_grasp_map(contacts.p, contacts.n, true, data);
    for (int i = 0; i < nc; ++i) {
      const Eigen::Matrix3d R = contact_frame(contacts.n.col(i));
      const Eigen::Vector3d p = contacts.p.col(i);
      for (int c = 0; c < 3; ++c) {
        EXPECT_LT((data.G.block<3, 1>(0, 3 * i + c) - R.col(c)).norm(), 1e-15);
        EXPECT_LT((data.G.block<3, 1>(3, 3 * i + c) - p.cross(R.col(c))).norm(), 1e-15);
      }
      for (int a = 0; a < 3; ++a) {
        for (const bool along_normal : {false, true}) {
          Eigen::Matrix3Xd p_plus = contacts.p, p_minus = contacts.p;
          Eigen::Matrix3Xd n_plus = contacts.n, n_minus = contacts.n;
          (along_normal ? n_plus : p_plus)(a, i) += kStep;
          (along_normal ? n_minus : p_minus)(a, i) -= kStep;
          GraspMapData plus, minus;
          compute_grasp_map(p_plus, n_plus, false, plus);
          compute_grasp_map(p_minus, n_minus, false, minus);
          const Matrix6X fd = (plus.G - minus.G) / (2 * kStep);
          const size_t k = static_cast<size_t>(3 * i + a);
          const Matrix63& analytic = along_normal ? data.dG_dn[k] : data.dG_dp[k];
          EXPECT_LT((fd.middleCols<3>(3 * i) - analytic).cwiseAbs().maxCoeff(), kFdTolerance);
          // Other contacts' blocks do not move.
          Matrix6X others = fd;
          others.middleCols<3>(3 * i).setZero();
          EXPECT_LT(others.cwiseAbs().maxCoeff(), 1e-9);
        }
      }
    }
  }
}

TEST(WrenchMatrix, ColumnsArePrimitiveWrenches) {
  std::mt19937 rng(4);
  const FrictionPyramid pyramid(0.5, 6);
  auto contacts = testing::random_sphere_contacts(rng, 3, 0.04, Eigen::Vector3d::Zero());
  WrenchMatrixData data;
  compute_wrench_matrix(pyramid, contacts.p, contacts.n, false, data);
  ASSERT_EQ(data.W.cols(), 18);
  for (int i = 0; i < 3; ++i) {
    const Eigen::Matrix3d R = contact_frame(contacts.n.col(i));
    for (int k = 0; k < 6; ++k) {
      const Eigen::Vector3d f = R * pyramid.edges_C().col(k);
      EXPECT_LT((data.W.col(6 * i + k).head<3>() - f).norm(), 1e-15);
      EXPECT_LT((data.W.col(6 * i + k).tail<3>() - contacts.p.col(i).cross(f)).norm(), 1e-15);
      // The inward normal component of every primitive force is 1/sqrt(1+mu^2).
      EXPECT_NEAR(f.dot(contacts.n.col(i)), 1.0 / std::sqrt(1.25), 1e-15);
    }
  }
}

TEST(WrenchMatrix, BlockDerivativesMatchFiniteDifferences) {
  std::mt19937 rng(5);
  const FrictionPyramid pyramid(0.8, 4);
  for (int trial = 0; trial < 20; ++trial) {
    auto contacts = testing::random_sphere_contacts(rng, 4, 0.05, Eigen::Vector3d(0.0, 0.1, 0.0));
    WrenchMatrixData data;
    compute_wrench_matrix(pyramid, contacts.p, contacts.n, true, data);
    std::array<Matrix6X, 3> dp, dn;
    for (int i = 0; i < 4; ++i) {
      wrench_block_derivatives(pyramid, data, i, dp, dn);
      for (int a = 0; a < 3; ++a) {
        for (const bool along_normal : {false, true}) {
          Eigen::Matrix3Xd p_plus = contacts.p, p_minus = contacts.p;
          Eigen::Matrix3Xd n_plus = contacts.n, n_minus = contacts.n;
          (along_normal ? n_plus : p_plus)(a, i) += kStep;
          (along_normal ? n_minus : p_minus)(a, i) -= kStep;
          WrenchMatrixData plus, minus;
          compute_wrench_matrix(pyramid, p_plus, n_plus, false, plus);
          compute_wrench_matrix(pyramid, p_minus, n_minus, false, minus);
          const Matrix6X fd = ((plus.W - minus.W) / (2 * kStep)).middleCols(4 * i, 4);
          const Matrix6X& analytic =
              along_normal ? dn[static_cast<size_t>(a)] : dp[static_cast<size_t>(a)];
          EXPECT_LT((fd - analytic).cwiseAbs().maxCoeff(), kFdTolerance);
        }
      }
    }
  }
}

// d vec(W)/dq and d vec(G)/dq through the sphere map (n = 22, like a floating Allegro hand).
TEST(WrenchMatrix, ConfigurationJacobianMatchesFiniteDifferences) {
  std::mt19937 rng(6);
  const FrictionPyramid pyramid(0.7, 4);
  for (int trial = 0; trial < 10; ++trial) {
    const auto map = testing::SphereContactMap::random(rng, 4, 22, 0.05);
    Eigen::VectorXd q = Eigen::VectorXd::Random(22);
    Eigen::Matrix3Xd p, n;
    ContactKinematics kin;
    map.evaluate(q, p, n, &kin);
    WrenchMatrixData data;
    compute_wrench_matrix(pyramid, p, n, true, data);
    Eigen::MatrixXd dW_dq, dG_dq;
    wrench_matrix_jacobian_q(pyramid, data, kin, dW_dq);
    grasp_map_jacobian_q(data.grasp, kin, dG_dq);
    ASSERT_EQ(dW_dq.rows(), 6 * 16);
    ASSERT_EQ(dG_dq.rows(), 18 * 4);
    for (int b = 0; b < 22; ++b) {
      Eigen::VectorXd q_plus = q, q_minus = q;
      q_plus[b] += kStep;
      q_minus[b] -= kStep;
      WrenchMatrixData plus, minus;
      map.evaluate(q_plus, p, n);
      compute_wrench_matrix(pyramid, p, n, false, plus);
      map.evaluate(q_minus, p, n);
      compute_wrench_matrix(pyramid, p, n, false, minus);
      const Matrix6X fd_W = (plus.W - minus.W) / (2 * kStep);
      const Matrix6X fd_G = (plus.grasp.G - minus.grasp.G) / (2 * kStep);
      const Eigen::VectorXd fd_vec_W = Eigen::Map<const Eigen::VectorXd>(fd_W.data(), fd_W.size());
      const Eigen::VectorXd fd_vec_G = Eigen::Map<const Eigen::VectorXd>(fd_G.data(), fd_G.size());
      EXPECT_LT((fd_vec_W - dW_dq.col(b)).cwiseAbs().maxCoeff(), kFdTolerance) << "q" << b;
      EXPECT_LT((fd_vec_G - dG_dq.col(b)).cwiseAbs().maxCoeff(), kFdTolerance) << "q" << b;
    }
  }
}

// The chain rule of a scalar (here an arbitrary linear functional of W) agrees with dvecW/dq.
TEST(ContactChainRule, ScalarGradientAgreesWithJacobian) {
  std::mt19937 rng(7);
  const FrictionPyramid pyramid(0.6, 5);
  const auto map = testing::SphereContactMap::random(rng, 3, 9, 0.03);
  const Eigen::VectorXd q = Eigen::VectorXd::Random(9);
  Eigen::Matrix3Xd p, n;
  ContactKinematics kin;
  map.evaluate(q, p, n, &kin);
  WrenchMatrixData data;
  compute_wrench_matrix(pyramid, p, n, true, data);
  const Matrix6X weights = Matrix6X::Random(6, 15);
  Matrix6X scratch;
  ContactGradient gradient;
  chain_wrench_gradient(pyramid, data.grasp, weights, &kin, scratch, gradient);
  Eigen::MatrixXd dW_dq;
  wrench_matrix_jacobian_q(pyramid, data, kin, dW_dq);
  const Eigen::VectorXd expected =
      dW_dq.transpose() * Eigen::Map<const Eigen::VectorXd>(weights.data(), weights.size());
  EXPECT_LT((gradient.dh_dq - expected).cwiseAbs().maxCoeff(), 1e-12);
  // Without kinematics only the contact gradients are produced.
  chain_wrench_gradient(pyramid, data.grasp, weights, nullptr, scratch, gradient);
  EXPECT_EQ(gradient.dh_dq.size(), 0);
  EXPECT_EQ(gradient.dh_dp.cols(), 3);
}

TEST(WrenchMatrix, RejectsBadInputs) {
  const FrictionPyramid pyramid(0.5, 4);
  WrenchMatrixData data;
  Eigen::Matrix3Xd p = Eigen::Matrix3Xd::Zero(3, 2);
  Eigen::Matrix3Xd n(3, 2);
  n << 1, 0, 0, 1, 0, 0;
  const auto message = [&](const Eigen::Matrix3Xd& pp, const Eigen::Matrix3Xd& nn) {
    try {
      compute_wrench_matrix(pyramid, pp, nn, true, data);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message(p, n), "no error");
  Eigen::Matrix3Xd bad_n = n;
  bad_n(0, 1) = 2.0;
  EXPECT_THAT(message(p, bad_n), HasSubstr("'n_OC' contact 1 is not a unit vector"));
  bad_n(0, 1) = std::nan("");
  EXPECT_THAT(message(p, bad_n), HasSubstr("'n_OC' contact 1 is not finite"));
  Eigen::Matrix3Xd bad_p = p;
  bad_p(2, 0) = INFINITY;
  EXPECT_THAT(message(bad_p, n), HasSubstr("'p_OC' contact 0 is not finite"));
  EXPECT_THAT(message(Eigen::Matrix3Xd::Zero(3, 3), n), HasSubstr("'n_OC' has 2 columns"));
  EXPECT_THAT(message(Eigen::Matrix3Xd(3, 0), Eigen::Matrix3Xd(3, 0)), HasSubstr("'p_OC'"));

  compute_wrench_matrix(pyramid, p, n, true, data);
  ContactKinematics kin{Eigen::Matrix3Xd::Zero(3, 6), Eigen::MatrixXd::Zero(5, 7)};
  Eigen::MatrixXd dW_dq;
  try {
    wrench_matrix_jacobian_q(pyramid, data, kin, dW_dq);
    ADD_FAILURE() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("'J' must have 6 rows"));
  }
  kin.J = Eigen::MatrixXd::Zero(6, 7);
  kin.dn_dp = Eigen::Matrix3Xd::Zero(3, 3);
  EXPECT_THROW(wrench_matrix_jacobian_q(pyramid, data, kin, dW_dq), InputError);
  compute_wrench_matrix(pyramid, p, n, false, data);
  kin.dn_dp = Eigen::Matrix3Xd::Zero(3, 6);
  EXPECT_THROW(wrench_matrix_jacobian_q(pyramid, data, kin, dW_dq), InputError);
}

}  // namespace
}  // namespace frogger
